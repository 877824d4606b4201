#pragma once
// Where and how the vehicle must arrive: a pose, how closely, and an optional straight approach
// (the last metres into a loading pocket or up to a dump edge).
#include <optional>

#include "bevplan/vehicle.hpp"

namespace bevplan {

struct Goal {
  Pose pose;  ///< the rear axle's pose on arrival (grid frame)
  /// Metres between the reached and the goal position; unset: the configured
  /// KinematicConfig::goal_position_tolerance.
  std::optional<double> position_tolerance;
  /// Degrees between the reached and the goal heading; unset: the configured
  /// KinematicConfig::goal_heading_tolerance_deg.
  std::optional<double> heading_tolerance_deg;
  /// Metres along / across the goal heading, on top of position_tolerance (unset: no extra limit),
  /// as Autoware's longitudinal and lateral goal tolerances.
  std::optional<double> longitudinal_tolerance;
  std::optional<double> lateral_tolerance;
  /// The trajectory's last approach_length metres are a straight line (curvature 0) driven in
  /// approach_direction (+1 forward, -1 reverse) that ends on the goal pose exactly.
  double approach_length = 0.0;
  int approach_direction = 1;

  Goal() = default;
  /// A pose is a goal with the configured tolerances and no approach.
  Goal(const Pose& goal_pose) : pose(goal_pose) {}  // NOLINT(google-explicit-constructor)

  /// Throws InvalidConfig naming the first bad value (the pose itself is checked by the planner).
  void validate() const;
  /// Where the straight approach begins: the goal pose itself when approach_length is 0.
  Pose approach_start() const;
};

}  // namespace bevplan
