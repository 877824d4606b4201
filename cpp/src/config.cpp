#include "bevplan/config.hpp"

#include <cmath>

#include "bevplan/errors.hpp"

namespace bevplan {

const char* to_string(Profile profile) noexcept {
  switch (profile) {
    case Profile::AStar: return "astar";
    case Profile::Paper: return "paper";
  }
  return "unknown";
}

Profile profile_from_string(const std::string& name) {
  if (name == "astar") return Profile::AStar;
  if (name == "paper") return Profile::Paper;
  throw InvalidConfig("unknown profile '" + name + "'; expected 'astar' or 'paper'");
}

namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok)
    throw InvalidConfig(std::string(name) + " must be " + rule + ", got " + std::to_string(value));
}

}  // namespace

void PlannerConfig::validate() const {
  require(std::isfinite(alpha) && alpha >= 0.0, "alpha", alpha, "finite and >= 0");
  require(std::isfinite(eps) && eps > 0.0, "eps", eps, "finite and > 0");
  require(std::isfinite(steer_weight) && steer_weight >= 0.0, "steer_weight", steer_weight,
          "finite and >= 0");
  require(std::isfinite(max_steer_diff_deg) && max_steer_diff_deg >= 0.0 &&
              max_steer_diff_deg <= 180.0,
          "max_steer_diff_deg", max_steer_diff_deg, "in [0, 180]");
  require(std::isfinite(goal_tolerance) && goal_tolerance >= 0.0, "goal_tolerance",
          goal_tolerance, "finite and >= 0");
  require(max_expansions >= 0, "max_expansions", static_cast<double>(max_expansions),
          ">= 0 (0 = no limit)");
  require(std::isfinite(max_planning_time) && max_planning_time > 0.0, "max_planning_time",
          max_planning_time, "finite and > 0 seconds");
}

}  // namespace bevplan
