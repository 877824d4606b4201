#include "bevplan/point_motion.hpp"

#include <algorithm>
#include <cmath>

namespace bevplan {

namespace {

/// Cells a square is grown by on every side, so that a motion that touches one in exact
/// arithmetic (along its edge, or through its corner) touches it in floating point too.
constexpr double kTouch = 1e-9;

/// Whether an obstacle of column `col` has its grown span [j - kTouch, j + 1 + kTouch] (cell
/// units) meet [lo, hi].
bool column_touches_obstacle(const GridView& grid, int col, double lo, double hi) {
  const int first = static_cast<int>(std::ceil(lo - kTouch)) - 1;
  const int last = static_cast<int>(std::floor(hi + kTouch));
  for (int row = std::max(first, 0); row <= std::min(last, grid.rows() - 1); ++row)
    if (grid.occupied(row, col)) return true;
  return false;
}

}  // namespace

bool point_motion_collides(const GridView& grid, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  // Cell units with the squares' corners on the integers: cell (row, col) spans
  // [col, col + 1] x [row, row + 1].
  const Eigen::Vector2d p = a / grid.resolution() + Eigen::Vector2d::Constant(0.5);
  const Eigen::Vector2d q = b / grid.resolution() + Eigen::Vector2d::Constant(0.5);
  // The map is convex: a motion leaves it exactly when an end does, or touches its edge there
  // (outside the map counts as obstacle). Written so that NaN fails too.
  const auto on_map = [&](const Eigen::Vector2d& e) {
    return e.x() > kTouch && e.y() > kTouch && e.x() < grid.cols() - kTouch &&
           e.y() < grid.rows() - kTouch;
  };
  if (!on_map(p) || !on_map(q)) return true;
  const double u_lo = std::min(p.x(), q.x()), u_hi = std::max(p.x(), q.x());
  const double v_lo = std::min(p.y(), q.y()), v_hi = std::max(p.y(), q.y());
  const double du = q.x() - p.x();
  // Column by column, the rows the motion spans while it crosses that column.
  const int first = static_cast<int>(std::ceil(u_lo - kTouch)) - 1;
  const int last = static_cast<int>(std::floor(u_hi + kTouch));
  for (int col = std::max(first, 0); col <= std::min(last, grid.cols() - 1); ++col) {
    double lo = v_lo, hi = v_hi;
    if (du != 0.0) {
      const double slope = (q.y() - p.y()) / du;
      const double enter = std::max(u_lo, col - kTouch);
      const double leave = std::min(u_hi, col + 1 + kTouch);
      const double va = p.y() + (enter - p.x()) * slope, vb = p.y() + (leave - p.x()) * slope;
      lo = std::max(v_lo, std::min(va, vb));
      hi = std::min(v_hi, std::max(va, vb));
    }
    if (column_touches_obstacle(grid, col, lo, hi)) return true;
  }
  return false;
}

}  // namespace bevplan
