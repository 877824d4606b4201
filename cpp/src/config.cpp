#include "bevplan/config.hpp"

#include <cmath>
#include <string>

#include "bevplan/errors.hpp"

namespace bevplan {

const char* to_string(Profile profile) noexcept {
  switch (profile) {
    case Profile::AStar:
      return "astar";
    case Profile::Paper:
      return "paper";
    case Profile::Kinematic:
      return "kinematic";
  }
  return "unknown";
}

Profile profile_from_string(const std::string& name) {
  if (name == "astar") return Profile::AStar;
  if (name == "paper") return Profile::Paper;
  if (name == "kinematic") return Profile::Kinematic;
  throw InvalidConfig("unknown profile '" + name + "'; expected 'astar', 'paper' or 'kinematic'");
}

namespace {

/// The largest weight, penalty or length a setting may take.
constexpr double kMaxWeight = 1e6;

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) throw InvalidConfig(std::string(name) + " must be " + rule + ", got " + shown(value));
}

}  // namespace

void PlannerConfig::validate() const {
  // Costs are bounded so that no sum of them along a path can overflow the searches' types.
  require(alpha >= 0.0 && alpha <= kMaxWeight, "alpha", alpha, "in [0, 1e6]");
  require(eps >= 1e-6 && eps <= kMaxWeight, "eps", eps, "in [1e-6, 1e6]");
  require(steer_weight >= 0.0 && steer_weight <= kMaxWeight, "steer_weight", steer_weight,
          "in [0, 1e6]");
  require(
      std::isfinite(max_steer_diff_deg) && max_steer_diff_deg >= 0.0 && max_steer_diff_deg <= 180.0,
      "max_steer_diff_deg", max_steer_diff_deg, "in [0, 180]");
  require(std::isfinite(goal_tolerance) && goal_tolerance >= 0.0, "goal_tolerance", goal_tolerance,
          "finite and >= 0");
  require(max_expansions >= 0, "max_expansions", static_cast<double>(max_expansions),
          ">= 0 (0 = no limit)");
  require(std::isfinite(max_planning_time) && max_planning_time > 0.0, "max_planning_time",
          max_planning_time, "finite and > 0 seconds");
  require(search_threads == 1 || search_threads == 2, "search_threads",
          static_cast<double>(search_threads), "1 or 2");
  vehicle.validate();
  kinematic.validate();
}

void VehicleConfig::validate() const {
  require(length > 0.0 && length <= 1e3, "vehicle.length", length, "in (0, 1000] m");
  require(width > 0.0 && width <= 1e3, "vehicle.width", width, "in (0, 1000] m");
  require(std::isfinite(wheelbase) && wheelbase > 0.0 && wheelbase <= length, "vehicle.wheelbase",
          wheelbase, "finite, > 0 and at most the length");
  require(
      std::isfinite(rear_overhang) && rear_overhang >= 0.0 && rear_overhang + wheelbase <= length,
      "vehicle.rear_overhang", rear_overhang, ">= 0 with rear_overhang + wheelbase <= length");
  require(std::isfinite(max_steer_deg) && max_steer_deg > 0.0 && max_steer_deg < 80.0,
          "vehicle.max_steer_deg", max_steer_deg, "in (0, 80) degrees");
  for (const auto& [name, value] : {std::pair{"vehicle.max_speed", max_speed},
                                    {"vehicle.max_reverse_speed", max_reverse_speed},
                                    {"vehicle.max_acceleration", max_acceleration},
                                    {"vehicle.max_deceleration", max_deceleration},
                                    {"vehicle.max_lateral_acceleration", max_lateral_acceleration},
                                    {"vehicle.max_steering_rate_deg", max_steering_rate_deg}})
    require(value >= 1e-3 && value <= 1e3, name, value, "in [0.001, 1000]");
  require(gear_change_time >= 0.0 && gear_change_time <= 1e3, "vehicle.gear_change_time",
          gear_change_time, "in [0, 1000] s");
}

void KinematicConfig::validate() const {
  require(heading_bins >= 8 && heading_bins <= kMaxHeadingBins, "kinematic.heading_bins",
          heading_bins, ("an integer in [8, " + std::to_string(kMaxHeadingBins) + "]").c_str());
  require(steering_samples >= 0 && steering_samples <= 10, "kinematic.steering_samples",
          steering_samples, "an integer in [0, 10]");
  require(open_space_levels >= 0 && open_space_levels <= kMaxOpenSpaceLevels,
          "kinematic.open_space_levels", open_space_levels,
          ("an integer in [0, " + std::to_string(kMaxOpenSpaceLevels) + "]").c_str());
  require(std::isfinite(steer_fraction) && steer_fraction > 0.0 && steer_fraction <= 1.0,
          "kinematic.steer_fraction", steer_fraction, "in (0, 1]");
  for (const auto& [name, value] :
       {std::pair{"kinematic.reverse_penalty", reverse_penalty},
        {"kinematic.steer_penalty", steer_penalty},
        {"kinematic.steer_change_penalty", steer_change_penalty},
        {"kinematic.safety_weight", safety_weight},
        {"kinematic.footprint_margin", footprint_margin},
        {"kinematic.goal_position_tolerance", goal_position_tolerance},
        {"kinematic.goal_heading_tolerance_deg", goal_heading_tolerance_deg},
        {"kinematic.stop_penalty", stop_penalty}})
    require(value >= 0.0 && value <= kMaxWeight, name, value, "in [0, 1e6]");
  for (const auto& [name, value] : {std::pair{"kinematic.gear_switch_penalty", gear_switch_penalty},
                                    {"kinematic.min_segment_length", min_segment_length}})
    if (value)
      require(*value >= 0.0 && *value <= kMaxWeight, name, *value, "in [0, 1e6] (or unset)");
  for (const auto& [name, value] : {std::pair{"kinematic.step_length", step_length},
                                    {"kinematic.bin_size", bin_size},
                                    {"kinematic.analytic_max_length", analytic_max_length}})
    if (value)
      require(*value > 0.0 && *value <= kMaxWeight, name, *value, "in (0, 1e6] m (or unset)");
  require(reverse_penalty >= 1.0, "kinematic.reverse_penalty", reverse_penalty, ">= 1");
  require(goal_heading_tolerance_deg <= 180.0, "kinematic.goal_heading_tolerance_deg",
          goal_heading_tolerance_deg, "at most 180");
  require(std::isfinite(heuristic_weight) && heuristic_weight >= 1.0 && heuristic_weight <= 10.0,
          "kinematic.heuristic_weight", heuristic_weight, "in [1, 10]");
  require(std::isfinite(collision_step) && collision_step >= 0.01 && collision_step <= 0.1 + 1e-12,
          "kinematic.collision_step", collision_step, "in [0.01, 0.1] m");
}

}  // namespace bevplan
