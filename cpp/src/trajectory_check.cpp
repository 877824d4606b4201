#include "bevplan/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "angles.hpp"
#include "bevplan/errors.hpp"

namespace bevplan {
namespace {

/// Slack (1/m) on the curvature of the circle through samples: their rounding in metres.
constexpr double kMengerSlack = 1e-9;
/// Slack (rad) on a heading change between samples.
constexpr double kTurnSlack = 1e-6;

std::string format(const char* pattern, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

double step(const PathSample& a, const PathSample& b) {
  return std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y);
}

/// Curvature of the circle through three points (0 where they are degenerate).
double menger(const Pose& a, const Pose& b, const Pose& c) {
  const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double denominator = std::hypot(b.x - a.x, b.y - a.y) * std::hypot(c.x - b.x, c.y - b.y) *
                             std::hypot(c.x - a.x, c.y - a.y);
  return denominator > 1e-15 ? 2.0 * std::abs(cross) / denominator : 0.0;
}

std::optional<std::string> spacing_problem(const std::vector<PathSample>& path, double most) {
  double widest = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    widest = std::max(widest, step(path[i - 1], path[i]));
  if (widest > most + 1e-9) return format("samples %.3f m apart (more than %g m)", widest, most);
  return std::nullopt;
}

std::optional<std::string> curvature_problem(const std::vector<PathSample>& path, double limit,
                                             double max_curvature) {
  double highest = 0.0;
  for (const PathSample& s : path) highest = std::max(highest, std::abs(s.curvature));
  if (highest > limit)
    return format("curvature %.4f 1/m above the limit %.4f", highest, max_curvature);
  return std::nullopt;
}

/// Gear by gear, in order: the first stretch whose samples bend above the limit.
std::optional<std::string> sampled_curvature_problem(const std::vector<PathSample>& path,
                                                     double limit, double max_curvature) {
  double stretch_max = 0.0;
  const auto over = [&] { return stretch_max > limit + kMengerSlack; };
  const auto report = [&] {
    return format("sampled curvature %.4f 1/m above the limit %.4f", stretch_max, max_curvature);
  };
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    if (path[i + 1].direction != path[i].direction) {  // a stretch ends at sample i
      if (over()) return report();
      stretch_max = 0.0;
      continue;
    }
    stretch_max = std::max(stretch_max, menger(path[i - 1].pose, path[i].pose, path[i + 1].pose));
  }
  if (over()) return report();
  return std::nullopt;
}

std::optional<std::string> heading_problem(const std::vector<PathSample>& path, double limit) {
  double worst_excess = -std::numeric_limits<double>::infinity(), worst_turn = 0.0;
  std::size_t worst = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double turn = std::abs(detail::wrap_angle(path[i + 1].pose.yaw - path[i].pose.yaw));
    const double arc = 2 * std::asin(std::min(1.0, step(path[i], path[i + 1]) * limit / 2));
    const double excess = turn - (arc + kTurnSlack);
    if (excess > worst_excess) {
      worst_excess = excess;
      worst_turn = turn;
      worst = i;
    }
  }
  if (worst_excess <= 0) return std::nullopt;
  char text[160];
  std::snprintf(text, sizeof text, "heading jumps %.2f deg between samples %zu and %zu",
                worst_turn * 180.0 / M_PI, worst, worst + 1);
  return std::string(text);
}

}  // namespace

void ShapeLimits::validate() const {
  if (!(std::isfinite(max_curvature) && max_curvature > 0))
    throw InvalidConfig("ShapeLimits.max_curvature must be positive and finite, got " +
                        std::to_string(max_curvature));
  if (!(std::isfinite(max_spacing) && max_spacing > 0))
    throw InvalidConfig("ShapeLimits.max_spacing must be positive and finite, got " +
                        std::to_string(max_spacing));
  if (!(std::isfinite(curvature_slack) && curvature_slack >= 0))
    throw InvalidConfig("ShapeLimits.curvature_slack must be non-negative and finite, got " +
                        std::to_string(curvature_slack));
}

std::optional<std::string> shape_problem(const std::vector<PathSample>& path,
                                         const ShapeLimits& limits) {
  limits.validate();
  if (path.empty()) return std::string("empty trajectory");
  const double limit = limits.max_curvature * (1 + limits.curvature_slack);
  if (auto reason = spacing_problem(path, limits.max_spacing)) return reason;
  if (auto reason = curvature_problem(path, limit, limits.max_curvature)) return reason;
  if (auto reason = sampled_curvature_problem(path, limit, limits.max_curvature)) return reason;
  return heading_problem(path, limit);
}

}  // namespace bevplan
