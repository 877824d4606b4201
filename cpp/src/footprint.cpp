#include "bevplan/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bevplan {

namespace {
constexpr double kHalfDiagonal = 0.70710678118654757;  // cell centre to corner, in cells
constexpr double kBoundaryEps = 1e-9;                  // points on the boundary are inside
constexpr double kOutlineSpacing = 0.5;                // metres between clearance samples
constexpr int kDiscs = 5;                              // discs covering the body for the shortcut
}  // namespace

FootprintChecker::FootprintChecker(const GridView& grid, const SafetyField& field,
                                   const VehicleConfig& vehicle, double margin)
    : grid_(&grid), field_(&field), vehicle_(vehicle), margin_(margin) {
  const double r = grid.resolution();
  half_length_cells_ = (vehicle.length / 2 + margin) / r;
  half_width_cells_ = (vehicle.width / 2 + margin) / r;
  centre_offset_ = vehicle.length / 2 - vehicle.rear_overhang;

  const int rows = grid.rows(), cols = grid.cols();
  row_prefix_.assign(static_cast<std::size_t>(rows) * (cols + 1), 0);
  for (int row = 0; row < rows; ++row) {
    std::int32_t* prefix = &row_prefix_[static_cast<std::size_t>(row) * (cols + 1)];
    for (int col = 0; col < cols; ++col) prefix[col + 1] = prefix[col] + (grid.occupied(row, col) ? 1 : 0);
  }

  // Outline of the body (not grown), in the vehicle frame, about kOutlineSpacing apart.
  const double x0 = -vehicle.rear_overhang, x1 = vehicle.length - vehicle.rear_overhang;
  const double y0 = -vehicle.width / 2, y1 = vehicle.width / 2;
  const double corners[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int side = 0; side < 4; ++side) {
    const double dx = corners[side + 1][0] - corners[side][0];
    const double dy = corners[side + 1][1] - corners[side][1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / kOutlineSpacing)));
    for (int i = 0; i < n; ++i) {
      outline_x_.push_back(corners[side][0] + dx * i / n);
      outline_y_.push_back(corners[side][1] + dy * i / n);
    }
  }
}

void FootprintChecker::centre_cells(const Pose& pose, double& col, double& row) const {
  const double r = grid_->resolution();
  col = (pose.x + centre_offset_ * std::cos(pose.yaw)) / r;
  row = (pose.y + centre_offset_ * std::sin(pose.yaw)) / r;
}

bool FootprintChecker::collides(const Pose& pose) const {
  // The grown rectangle is covered by kDiscs discs along its axis: when no obstacle centre lies
  // in any of them (EDT at the nearest cell, less half a cell diagonal) the pose is free; an
  // obstacle in a disc round an axis point that fits inside the body is a collision. Otherwise: the exact test.
  double cx, cy;
  centre_cells(pose, cx, cy);
  const double ux = std::cos(pose.yaw), uy = std::sin(pose.yaw);
  const double piece = half_length_cells_ / kDiscs;
  const double disc = std::hypot(piece, half_width_cells_);
  bool all_clear = true;
  for (int i = 0; i < kDiscs; ++i) {
    const double along = -half_length_cells_ + piece * (2 * i + 1);
    const double px = cx + ux * along, py = cy + uy * along;
    const int nc = static_cast<int>(std::lround(px)), nr = static_cast<int>(std::lround(py));
    if (!grid_->contains(nr, nc)) return true;  // the body's axis leaves the map
    const double d = field_->distance_at(nr, nc);  // cells; +inf on an obstacle-free map
    // The largest disc round this axis point that stays inside the rectangle.
    const double inner = std::min(half_width_cells_, half_length_cells_ - std::abs(along));
    if (d + kHalfDiagonal < inner) return true;
    const bool inside_map = px - disc > -1.0 && py - disc > -1.0 && px + disc < grid_->cols() &&
                            py + disc < grid_->rows();
    if (!inside_map || d - kHalfDiagonal <= disc) all_clear = false;
  }
  return all_clear ? false : collides_exact(pose);
}

bool FootprintChecker::collides_exact(const Pose& pose) const {
  double cx, cy;
  centre_cells(pose, cx, cy);
  const double ux = std::cos(pose.yaw), uy = std::sin(pose.yaw);
  const double a = half_length_cells_, b = half_width_cells_;
  const double row_reach = a * std::abs(uy) + b * std::abs(ux);
  const int row_lo = static_cast<int>(std::ceil(cy - row_reach - kBoundaryEps));
  const int row_hi = static_cast<int>(std::floor(cy + row_reach + kBoundaryEps));
  const int rows = grid_->rows(), cols = grid_->cols();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int row = row_lo; row <= row_hi; ++row) {
    const double dy = row - cy;
    // Offsets t = x - cx on this row inside both slabs |(t, dy).u| <= a and |(t, dy).v| <= b.
    double lo = -kInf, hi = kInf;
    if (std::abs(ux) > 1e-12) {
      const double p = (-a - dy * uy) / ux, q = (a - dy * uy) / ux;
      lo = std::max(lo, std::min(p, q));
      hi = std::min(hi, std::max(p, q));
    } else if (std::abs(dy * uy) > a + kBoundaryEps) {
      continue;
    }
    if (std::abs(uy) > 1e-12) {
      const double p = (-b - dy * ux) / -uy, q = (b - dy * ux) / -uy;
      lo = std::max(lo, std::min(p, q));
      hi = std::min(hi, std::max(p, q));
    } else if (std::abs(dy * ux) > b + kBoundaryEps) {
      continue;
    }
    const double col_lo_f = std::ceil(cx + lo - kBoundaryEps);
    const double col_hi_f = std::floor(cx + hi + kBoundaryEps);
    if (col_lo_f > col_hi_f) continue;
    if (row < 0 || row >= rows || col_lo_f < 0 || col_hi_f >= cols) return true;  // leaves the map
    const int c0 = static_cast<int>(col_lo_f), c1 = static_cast<int>(col_hi_f);
    const std::int32_t* prefix = &row_prefix_[static_cast<std::size_t>(row) * (cols + 1)];
    if (prefix[c1 + 1] - prefix[c0] > 0) return true;
  }
  return false;
}

double FootprintChecker::clearance(const Pose& pose) const {
  const double r = grid_->resolution();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < outline_x_.size(); ++i) {
    const double x = pose.x + c * outline_x_[i] - s * outline_y_[i];
    const double y = pose.y + s * outline_x_[i] + c * outline_y_[i];
    const int col = static_cast<int>(std::lround(x / r));
    const int row = static_cast<int>(std::lround(y / r));
    if (!grid_->contains(row, col)) return 0.0;
    best = std::min(best, static_cast<double>(field_->distance_at(row, col)) * r);
  }
  return best;
}

}  // namespace bevplan
