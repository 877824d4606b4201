#pragma once
// The obstacle-aware half of the kinematic heuristic: a Dijkstra from the goal over a coarse
// copy of the grid, whose per-metre cost is a lower bound of the search's (length plus the
// smallest safety cost any pose in the block could pay). Computed once per goal and reused.
#include <chrono>
#include <vector>

#include "bevplan/grid_view.hpp"
#include "bevplan/safety_field.hpp"
#include "search.hpp"

namespace bevplan {

class ObstacleHeuristic {
 public:
  ObstacleHeuristic() = default;
  /// `block` fine cells per coarse cell side. A block is passable when one of its cells is at
  /// least `reference_clearance` metres (less half a cell diagonal) from every obstacle: the
  /// reference point of any collision-free pose is that far from obstacles. The body holds a disc
  /// of radius `body_inradius` round the reference point, so its clearance is at most the
  /// reference point's less that radius; the per-metre cost of a block is therefore at least
  /// 1 + safety_weight * alpha / (largest clearance in the block - body_inradius + eps).
  ObstacleHeuristic(const GridView& grid, const SafetyField& field, int block, double alpha,
                    double eps, double safety_weight, double reference_clearance,
                    double body_inradius);

  /// Cost-to-go from every coarse cell to the goal at (x, y) metres; cached per goal block.
  /// False when the limits expired first (the goal is then unset).
  bool set_goal(double x, double y, const SearchLimits& limits = SearchLimits{});
  /// Lower bound on the cost from (x, y) to the goal; +inf where the goal cannot be reached.
  double operator()(double x, double y) const;
  bool has_goal() const noexcept { return goal_block_ >= 0; }

 private:
  int rows_ = 0, cols_ = 0, block_ = 1;
  double r_ = 1.0;                   ///< fine resolution (m)
  double cell_m_ = 1.0;              ///< coarse cell side (m)
  std::vector<unsigned char> free_;  ///< coarse cell has any free fine cell
  std::vector<double> step_cost_;    ///< per metre: 1 + safety floor of the block
  std::vector<double> cost_;         ///< cost-to-go per coarse cell
  int goal_block_ = -1;
};

}  // namespace bevplan
