"""Independent implementations the tests hold the package to: brute-force footprints and
clearances, a plain A* and the paper's cost, curvature and timing checks."""
