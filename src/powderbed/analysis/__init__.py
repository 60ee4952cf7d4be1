"""Bed quality: Voronoi solid fraction and surface roughness (Section 2.2, Eq. 11)."""
