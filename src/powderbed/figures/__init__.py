"""One function a figure; each reads tables only."""
