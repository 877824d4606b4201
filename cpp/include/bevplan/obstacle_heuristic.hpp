#pragma once
// The obstacle-aware half of the kinematic heuristic: a Dijkstra from the goal over a coarse
// copy of the grid, whose per-metre cost is a lower bound of the search's (length plus the
// smallest safety cost any pose in the block could pay). Computed once per goal and reused.
#include <vector>

#include "bevplan/grid_view.hpp"
#include "bevplan/safety_field.hpp"

namespace bevplan {

class ObstacleHeuristic {
 public:
  ObstacleHeuristic() = default;
  /// `block` fine cells per coarse cell side; `safety_per_metre_floor(d_m)` is applied to the
  /// largest clearance (m) of each block.
  ObstacleHeuristic(const GridView& grid, const SafetyField& field, int block, double alpha,
                    double eps, double safety_weight);

  /// Cost-to-go from every coarse cell to the goal at (x, y) metres; cached per goal block.
  void set_goal(double x, double y);
  /// Lower bound on the cost from (x, y) to the goal; +inf where the goal cannot be reached.
  double operator()(double x, double y) const;
  bool has_goal() const noexcept { return goal_block_ >= 0; }

 private:
  int rows_ = 0, cols_ = 0, block_ = 1;
  double r_ = 1.0;            ///< fine resolution (m)
  double cell_m_ = 1.0;       ///< coarse cell side (m)
  std::vector<unsigned char> free_;  ///< coarse cell has any free fine cell
  std::vector<double> step_cost_;    ///< per metre: 1 + safety floor of the block
  std::vector<double> cost_;         ///< cost-to-go per coarse cell
  int goal_block_ = -1;
};

}  // namespace bevplan
