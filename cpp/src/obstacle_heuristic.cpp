#include "obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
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
  const double needed = reference_clearance - 0.5 * M_SQRT2 * r_;
  // A block is passable when its largest distance is: an obstacle cell's distance is 0 and a
  // free cell's at least 1, so the largest distance over all the block's cells is the largest
  // over its free cells, and it is at least `needed` exactly when one of them is. OpenCV takes
  // the largest of each band of rows, column by column, in one vectorised pass.
  const cv::Mat& distance = field.distance();
  cv::Mat band_max;
  for (int top = 0, br = 0; top < grid.rows(); top += block_, ++br) {
    const int height = std::min(block_, grid.rows() - top);
    cv::reduce(distance.rowRange(top, top + height), band_max, 0, cv::REDUCE_MAX);
    const float* column_max = band_max.ptr<float>(0);
    for (int bc = 0; bc < cols_; ++bc) {
      const int end = std::min(grid.cols(), (bc + 1) * block_);
      const float largest = *std::max_element(column_max + bc * block_, column_max + end);
      const double clearance = static_cast<double>(largest) * r_;
      if (largest <= 0.0f || clearance < needed) continue;
      const std::size_t b = static_cast<std::size_t>(br) * cols_ + bc;
      free_[b] = 1;
      step_cost_[b] =
          1.0 + safety_weight * alpha /
                    (std::max(0.0, clearance + 0.5 * M_SQRT2 * r_ - body_inradius) + eps);
    }
  }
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
