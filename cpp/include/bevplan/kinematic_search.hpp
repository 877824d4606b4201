#pragma once
// Hybrid A* for a car-like truck: continuous poses binned by grid cell and heading, arcs of the
// bicycle model as motion primitives, footprint collision checks, the paper's safety cost on
// the body's clearance, and Dubins / Reeds-Shepp shots to the goal.
#include <cstdint>
#include <string>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/curves.hpp"
#include "bevplan/footprint.hpp"
#include "bevplan/obstacle_heuristic.hpp"
#include "bevplan/search.hpp"

namespace bevplan {

struct KinematicOutcome {
  Status status = Status::NoPath;
  std::string message;
  std::vector<PathSample> samples;  ///< the raw path, at most collision_step apart
  double cost = 0.0;
  std::int64_t expansions = 0;
  bool analytic = false;  ///< the last stretch is a Dubins / Reeds-Shepp shot
};

/// Plans from `start` to `goal`. `footprint` and `heuristic` belong to the same grid; the
/// heuristic's goal is set here (and kept for the next query to the same goal).
KinematicOutcome kinematic_search(const GridView& grid, const FootprintChecker& footprint,
                                  ObstacleHeuristic& heuristic, const PlannerConfig& config,
                                  const Pose& start, const Pose& goal, const SearchLimits& limits);

/// Tightest radius the search drives: R / steer_fraction.
double planning_radius(const PlannerConfig& config);

/// Primitive arc length used for `config`: one heading bin at the tightest planning turn, and at least 1.5 cell
/// diagonals so that every primitive leaves its cell.
double primitive_length(const PlannerConfig& config, double resolution);

}  // namespace bevplan
