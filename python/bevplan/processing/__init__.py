"""What turns a search's path into the trajectory handed to the vehicle: the B-spline (and its
verified form for the kinematic profile), arcs, the speed profile, and the pipeline that runs
them after a search."""
