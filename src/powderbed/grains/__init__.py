"""Particle shapes: rod templates (and, later, grains from SEM images)."""
