#pragma once
// The grid profiles' trajectory in free space: the paper plans for a point, so a trajectory is
// free when the point's straight motion between consecutive samples stays off every obstacle
// cell, not only its samples.
#include <Eigen/Core>

#include "bevplan/grid_view.hpp"

namespace bevplan {

/// Does the straight motion from `a` to `b` (grid-frame metres: x = col * r, y = row * r) touch
/// an obstacle cell or leave the map? Cell (row, col) is the closed square of side r round its
/// centre: a motion along an obstacle cell's edge touches it, and a diagonal step between cell
/// centres touches the two cells beside the corner it passes, which the grid profiles' moves
/// (never cutting a corner) keep free. `a == b` asks about the point alone; a point that is
/// not finite collides.
bool point_motion_collides(const GridView& grid, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b);

}  // namespace bevplan
