#pragma once
// The smallest clearance along a polyline, as the paper's Table 2 measures it: the distance to
// the nearest obstacle (the EDT, in cells) interpolated bilinearly between cell centres, at
// samples at most half a cell apart.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "bevplan/plan_result.hpp"

namespace bevplan::detail {

/// Bilinear interpolation of a rows x cols field between cell centres, coordinates clamped to
/// the map (scipy's map_coordinates, order 1, mode "nearest"). `at(row, col, cap)` reads a cell,
/// exactly below cap. Returns the value, or +inf as soon as a corner reads cap or more: such a
/// sample lies farther than cap - sqrt(2) from obstacles.
template <class DistanceAt>
double interpolate(double row, double col, int rows, int cols, double cap, DistanceAt& at) {
  const auto clamp_index = [](int i, int n) { return std::clamp(i, 0, n - 1); };
  const double fr = std::floor(row), fc = std::floor(col);
  const double wr = row - fr, wc = col - fc;
  const int r0 = static_cast<int>(std::clamp(fr, -1.0, 1.0 * rows));
  const int c0 = static_cast<int>(std::clamp(fc, -1.0, 1.0 * cols));
  const int ra = clamp_index(r0, rows), rb = clamp_index(r0 + 1, rows);
  const int ca = clamp_index(c0, cols), cb = clamp_index(c0 + 1, cols);
  const struct {
    int row, col;
    double weight;
  } corners[4] = {{ra, ca, (1 - wr) * (1 - wc)},
                  {ra, cb, (1 - wr) * wc},
                  {rb, ca, wr * (1 - wc)},
                  {rb, cb, wr * wc}};
  double value = 0.0;
  for (const auto& corner : corners) {
    const double d = at(corner.row, corner.col, cap);
    if (d >= cap) return std::numeric_limits<double>::infinity();
    if (corner.weight > 0.0) value += corner.weight * d;  // 0 x inf is no number
  }
  return value;
}

/// A costly distance source with the exact values it gave last remembered by cell:
/// consecutive samples, half a cell apart, share most of their corners.
template <class DistanceAt>
class RecentDistances {
 public:
  explicit RecentDistances(const DistanceAt& at) : at_(at) {}
  double operator()(int row, int col, double cap) {
    // Neighbouring cells fall in different slots: a row on is 7 slots on, a column one.
    Entry& e = entries_[static_cast<std::size_t>(row * 7 + col) & (kSize - 1)];
    if (e.row == row && e.col == col) return e.value;
    const double d = at_(row, col, cap);
    if (d < cap) e = {row, col, d};  // a capped answer is not the cell's distance
    return d;
  }

 private:
  static constexpr std::size_t kSize = 64;
  struct Entry {
    int row = -1, col = -1;
    double value = 0.0;
  };
  const DistanceAt& at_;
  std::array<Entry, kSize> entries_{};
};

/// The smallest interpolated distance (m) over the samples of the polyline through `points`
/// (x, y in metres, x = col * r): each vertex, and every segment cut into pieces of at most half
/// a cell. +inf on a map without obstacles.
///
/// Most samples are not read: between cell centres the interpolation changes by at most
/// sqrt(2) per cell moved, so a sample whose bound from the last one read (its value, less
/// sqrt(2) times the distance moved) cannot beat the best so far is skipped.
template <class DistanceAt>
double min_clearance_along(const PointMatrix& points, int rows, int cols, double resolution,
                           DistanceAt&& at) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kSlack = 1e-4;  // the field is float
  double best = kInf, anchor = -kInf, ax = 0.0, ay = 0.0;
  const auto sample = [&](double x, double y) {
    if (anchor - std::sqrt(2.0) * std::hypot(x - ax, y - ay) - kSlack >= best) return;
    const double cap = std::isfinite(best) ? best + 2.0 : kInf;
    const double value = interpolate(y, x, rows, cols, cap, at);
    // A sample read as beyond the cap lies at least cap - sqrt(2) from obstacles.
    anchor = std::isfinite(value) ? value : cap - std::sqrt(2.0);
    ax = x, ay = y;
    best = std::min(best, value);
  };
  const Eigen::Index n = points.rows();
  if (n == 0) return kInf;
  sample(points(0, 0) / resolution, points(0, 1) / resolution);
  for (Eigen::Index i = 1; i < n; ++i) {
    const double x0 = points(i - 1, 0) / resolution, y0 = points(i - 1, 1) / resolution;
    const double dx = points(i, 0) / resolution - x0, dy = points(i, 1) / resolution - y0;
    const double pieces = std::max(1.0, std::ceil(std::hypot(dx, dy) / 0.5));
    for (double k = 1; k <= pieces; ++k) sample(x0 + dx * k / pieces, y0 + dy * k / pieces);
  }
  return best * resolution;
}

}  // namespace bevplan::detail
