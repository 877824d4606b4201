#include "obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>

#include "moves.hpp"

namespace bevplan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
/// A continuous path of length l crosses coarse cells whose 8-connected centre-to-centre path
/// is at most this many times longer (the octile/Euclidean ratio at 22.5 degrees).
constexpr double kOctileOverEuclid = 1.0823922002923940;
}  // namespace

ObstacleHeuristic::ObstacleHeuristic(const GridView& grid, const SafetyField& field, int block,
                                     double alpha, double eps, double safety_weight,
                                     double reference_clearance, double body_inradius)
    : block_(std::max(1, block)), r_(grid.resolution()) {
  rows_ = (grid.rows() + block_ - 1) / block_;
  cols_ = (grid.cols() + block_ - 1) / block_;
  cell_m_ = block_ * r_;
  free_.assign(static_cast<std::size_t>(rows_) * cols_, 0);
  step_cost_.assign(free_.size(), kInf);
  std::vector<double> best_clearance(free_.size(), -1.0);
  const double needed = reference_clearance - 0.5 * M_SQRT2 * r_;
  // Row by row and a block's columns at a time: no division per cell, which on a map of
  // millions of cells costs more than the rest of the scan.
  for (int row = 0; row < grid.rows(); ++row) {
    const float* distance = field.distance().ptr<float>(row);
    const std::uint8_t* cells = grid.data() + static_cast<std::ptrdiff_t>(row) * grid.row_stride();
    std::size_t b = static_cast<std::size_t>(row / block_) * cols_;
    for (int col = 0; col < grid.cols(); ++b) {
      const int end = std::min(grid.cols(), col + block_);
      for (; col < end; ++col) {
        const double clearance = static_cast<double>(distance[col]) * r_;
        if (cells[col] != 0 || clearance < needed) continue;
        free_[b] = 1;
        best_clearance[b] = std::max(best_clearance[b], clearance);
      }
    }
  }
  for (std::size_t b = 0; b < free_.size(); ++b)
    if (free_[b])
      step_cost_[b] =
          1.0 + safety_weight * alpha /
                    (std::max(0.0, best_clearance[b] + 0.5 * M_SQRT2 * r_ - body_inradius) + eps);
}

bool ObstacleHeuristic::set_goal(double x, double y, const SearchLimits& limits) {
  const int gr = std::clamp(static_cast<int>(std::lround(y / r_)) / block_, 0, rows_ - 1);
  const int gc = std::clamp(static_cast<int>(std::lround(x / r_)) / block_, 0, cols_ - 1);
  const int goal = gr * cols_ + gc;
  if (goal == goal_block_) return true;  // reuse across replans to the same goal
  goal_block_ = -1;
  cost_.assign(free_.size(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  cost_[goal] = 0.0;
  open.push({0.0, goal});
  std::int64_t popped = 0;
  while (!open.empty()) {
    if ((++popped & 1023) == 0 && limits.expired()) return false;
    const auto [c, b] = open.top();
    open.pop();
    if (c > cost_[b]) continue;
    const int row = b / cols_, col = b % cols_;
    for (int dir = 0; dir < moves::kCount; ++dir) {
      const int nr = row + moves::kRow[dir], nc = col + moves::kCol[dir];
      if (nr < 0 || nc < 0 || nr >= rows_ || nc >= cols_) continue;
      const int nb = nr * cols_ + nc;
      if (!free_[nb]) continue;
      // Either block's floor is a valid lower bound for the half of the step inside it.
      const double per_metre = std::min(step_cost_[b], step_cost_[nb]);
      const double nc_cost = c + moves::length_cells(dir) * cell_m_ * per_metre;
      if (nc_cost < cost_[nb]) {
        cost_[nb] = nc_cost;
        open.push({nc_cost, nb});
      }
    }
  }
  goal_block_ = goal;
  return true;
}

double ObstacleHeuristic::operator()(double x, double y) const {
  const int row = static_cast<int>(std::lround(y / r_)) / block_;
  const int col = static_cast<int>(std::lround(x / r_)) / block_;
  if (row < 0 || col < 0 || row >= rows_ || col >= cols_) return kInf;
  const double c = cost_[static_cast<std::size_t>(row) * cols_ + col];
  if (!std::isfinite(c)) return kInf;
  // Scale down for the octile detour and allow for the positions inside the end blocks.
  return std::max(0.0, c / kOctileOverEuclid - 2.0 * M_SQRT2 * cell_m_);
}

}  // namespace bevplan
