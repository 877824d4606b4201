#pragma once
// Hybrid A* for a car-like truck: continuous poses binned by position and heading, arcs of the
// bicycle model as motion primitives, footprint checks of the continuous motion, the paper's
// safety cost on the body's clearance, and Dubins / Reeds-Shepp shots that end exactly on the
// target pose. Two searches run in turns, one from the start and one backwards from the goal
// (the motion reversed in time), and the first to connect wins: whichever end is tight (a
// loading pocket, a parking slot) is the easier one to leave. A search that goes on long joins
// the two trees where they meet round an obstacle, and open ground is crossed in primitives
// and bins doubled up to `open_space_levels` times.
#include <cstdint>
#include <string>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/curves.hpp"
#include "bevplan/footprint.hpp"
#include "bevplan/goal.hpp"
#include "obstacle_heuristic.hpp"
#include "search.hpp"
#include "tree_buffers.hpp"

namespace bevplan {

/// A goal with its tolerances resolved from the configuration.
struct ResolvedGoal {
  Goal goal;
  double position_tolerance = 0.0;
  double heading_tolerance = 0.0;  ///< radians
};

struct KinematicOutcome {
  Status status = Status::NoPath;
  std::string message;
  std::vector<PathSample> samples;  ///< the raw path, at most collision_step apart
  double cost = 0.0;
  std::int64_t expansions = 0;
  bool analytic = false;   ///< the path reaches its target by a Dubins / Reeds-Shepp shot
  bool exhausted = false;  ///< NoPath after both trees expanded every bin they reached
};

/// The obstacle-aware heuristics of the two searches: cost-to-go to the goal and to the start.
struct KinematicHeuristics {
  ObstacleHeuristic to_goal;
  ObstacleHeuristic to_start;
};

/// Plans from `start` to `goal`. `footprint` and `heuristics` belong to the same grid; their
/// targets are set here (and kept for the next query to the same ends). The trees grow in
/// `buffers`, which the next query reuses.
KinematicOutcome kinematic_search(const GridView& grid, const FootprintChecker& footprint,
                                  KinematicHeuristics& heuristics,
                                  detail::KinematicBuffers& buffers, const PlannerConfig& config,
                                  const Pose& start, const ResolvedGoal& goal,
                                  const SearchLimits& limits);

/// Tightest radius the search drives: R / steer_fraction.
double planning_radius(const PlannerConfig& config);

/// Primitive arc length used for `config`: one heading bin at the tightest planning turn, and
/// at least 1.5 cell diagonals so that every primitive leaves its cell.
double primitive_length(const PlannerConfig& config, double resolution);

}  // namespace bevplan
