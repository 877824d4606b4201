#include "bevplan/goal.hpp"

#include <cmath>
#include <string>

#include "bevplan/errors.hpp"

namespace bevplan {

namespace {

void require_optional(const std::optional<double>& value, const char* name) {
  if (value && !(std::isfinite(*value) && *value >= 0.0))
    throw InvalidConfig(std::string("goal.") + name + " must be finite and >= 0, got " +
                        shown(*value));
}

}  // namespace

void Goal::validate() const {
  require_optional(position_tolerance, "position_tolerance");
  require_optional(heading_tolerance_deg, "heading_tolerance_deg");
  require_optional(longitudinal_tolerance, "longitudinal_tolerance");
  require_optional(lateral_tolerance, "lateral_tolerance");
  if (heading_tolerance_deg && *heading_tolerance_deg > 180.0)
    throw InvalidConfig("goal.heading_tolerance_deg must be at most 180, got " +
                        shown(*heading_tolerance_deg));
  if (!(std::isfinite(approach_length) && approach_length >= 0.0))
    throw InvalidConfig("goal.approach_length must be finite and >= 0 m, got " +
                        shown(approach_length));
  if (approach_direction != 1 && approach_direction != -1)
    throw InvalidConfig("goal.approach_direction must be +1 (forward) or -1 (reverse), got " +
                        std::to_string(approach_direction));
}

Pose Goal::approach_start() const {
  const double back = approach_direction * approach_length;
  return Pose{pose.x - back * std::cos(pose.yaw), pose.y - back * std::sin(pose.yaw), pose.yaw};
}

}  // namespace bevplan
