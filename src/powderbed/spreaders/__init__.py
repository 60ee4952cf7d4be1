"""Spreaders: the super-ellipse blade (Eq. 6) and the counter-rotating roller,
each a `powderbed.dem.spreading.Spreader`."""
