#pragma once
// Planner configuration with the paper's defaults.
#include <cstdint>
#include <string>

#include "bevplan/kinematic_config.hpp"
#include "bevplan/vehicle.hpp"

namespace bevplan {

/// Which search the planner runs.
enum class Profile {
  AStar,      ///< the paper's baseline: minimum-length 8-connected path (jump point search)
  Paper,      ///< the paper's search on (row, col, heading) with steering penalty, pruning and
              ///< potential
  Kinematic,  ///< Hybrid A* for the truck: footprint, turning radius, optional reverse
};

const char* to_string(Profile profile) noexcept;
/// Parses "astar", "paper" or "kinematic"; throws InvalidConfig otherwise.
Profile profile_from_string(const std::string& name);

/// A max_planning_time of this many seconds or more is no limit at all.
constexpr double kUnlimitedTime = 1e9;

struct PlannerConfig {
  Profile profile = Profile::Paper;
  double alpha = 1.0;                ///< safety weight of the potential alpha / (d * r + eps)
  double eps = 1.0;                  ///< keeps the potential finite next to obstacles (> 0)
  double steer_weight = 0.5;         ///< cost per 45-degree heading index of turning
  double max_steer_diff_deg = 45.0;  ///< a step turning by more than this is pruned
  double goal_tolerance = 0.0;       ///< metres; 0 = the goal cell itself
  std::int64_t max_expansions = 0;   ///< 0 = no limit
  double max_planning_time = 5.0;    ///< seconds, > 0; kUnlimitedTime or more: no limit
  /// Threads one paper plan may use, 1 or 2: with 2, on maps of 2^20 cells or more, the relaxed
  /// cost-to-go starts on a second thread while the search begins. The cost is the same either
  /// way (the path may be another of the same cost); set 1 when every core already runs a
  /// planner.
  int search_threads = 2;
  VehicleConfig vehicle;      ///< the truck (kinematic profile)
  KinematicConfig kinematic;  ///< Hybrid A* settings (kinematic profile)

  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

/// The values one kinematic search runs with: the configuration with every unset setting
/// derived from the vehicle and the map's resolution.
struct KinematicSettings {
  double radius = 0.0;           ///< tightest turn the search drives: R / steer_fraction (m)
  double step = 0.0;             ///< primitive arc length (m)
  double bin_size = 0.0;         ///< side of a state bin (m)
  double min_segment = 0.0;      ///< metres between changes of gear
  double gear_penalty = 0.0;     ///< cost of a change of gear
  double shot_max_length = 0.0;  ///< longest analytic shot (m)
  bool reverse = false;          ///< reverse allowed
  int heading_bins = 0;
  double margin = 0.0;           ///< footprint margin (m)
  std::string describe() const;  ///< the limits in words, for messages
};

KinematicSettings derive_settings(const PlannerConfig& config, double resolution);

}  // namespace bevplan
