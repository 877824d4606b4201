#include <gtest/gtest.h>

#include <cmath>

#include "bevplan/errors.hpp"
#include "bevplan/trajectory_check.hpp"

using namespace bevplan;

namespace {

/// `n` samples `step` metres apart along a line from `from` in direction `direction`.
std::vector<PathSample> line(Pose from, int n, double step, int direction = 1) {
  std::vector<PathSample> path;
  for (int i = 0; i < n; ++i) {
    const double s = direction * i * step;
    path.push_back({{from.x + s * std::cos(from.yaw), from.y + s * std::sin(from.yaw), from.yaw},
                    direction,
                    0.0});
  }
  return path;
}

/// A left arc of `radius` sampled every `step` metres over `length` metres, curvature reported.
std::vector<PathSample> arc(double radius, double length, double step) {
  std::vector<PathSample> path;
  for (int i = 0; i * step <= length + 1e-12; ++i) {
    const double turn = i * step / radius;
    path.push_back({{radius * std::sin(turn), radius * (1 - std::cos(turn)), turn}, 1, 1 / radius});
  }
  return path;
}

ShapeLimits limit(double max_curvature) { return ShapeLimits{max_curvature, 0.1, 1e-4}; }

}  // namespace

TEST(ShapeProblem, AStraightLineSampledCloseEnoughIsDrivable) {
  EXPECT_EQ(shape_problem(line({}, 50, 0.1), limit(0.1)), std::nullopt);
  EXPECT_EQ(shape_problem(line({}, 1, 0.1), limit(0.1)), std::nullopt);
  EXPECT_EQ(shape_problem({}, limit(0.1)).value(), "empty trajectory");
}

TEST(ShapeProblem, SamplesTooFarApartAreNamedWithTheWidestGap) {
  auto path = line({}, 10, 0.1);
  for (std::size_t i = 6; i < path.size(); ++i) path[i].pose.x += 0.05;
  EXPECT_EQ(shape_problem(path, limit(0.1)).value(), "samples 0.150 m apart (more than 0.1 m)");
}

TEST(ShapeProblem, AnArcIsHeldToTheLimitAsReportedAndAsSampled) {
  const auto path = arc(10.0, 5.0, 0.05);
  EXPECT_EQ(shape_problem(path, limit(0.1)), std::nullopt);
  EXPECT_EQ(shape_problem(path, limit(0.09)).value(),
            "curvature 0.1000 1/m above the limit 0.0900");
  auto unreported = path;
  for (PathSample& s : unreported) s.curvature = 0.0;
  EXPECT_EQ(shape_problem(unreported, limit(0.09)).value(),
            "sampled curvature 0.1000 1/m above the limit 0.0900");
}

TEST(ShapeProblem, TheBendAtACuspIsNotACurvature) {
  // Forward 1 m along x, then reversing 1 m at 90 degrees to it: the three samples around the
  // cusp make a right angle, which belongs to neither gear.
  auto path = line({}, 11, 0.1);
  const auto reverse = line({1.0, 0.0, -M_PI / 2}, 11, 0.1, -1);
  path.insert(path.end(), reverse.begin() + 1, reverse.end());
  for (PathSample& s : path) s.pose.yaw = 0.0;  // no heading jump to report
  EXPECT_EQ(shape_problem(path, limit(0.1)), std::nullopt);
  for (PathSample& s : path) s.direction = 1;  // one gear: the corner is a bend
  EXPECT_EQ(shape_problem(path, limit(0.1)).value(),
            "sampled curvature 14.1421 1/m above the limit 0.1000");
}

TEST(ShapeProblem, AHeadingJumpIsNamedWhereItIsWorst) {
  auto path = line({}, 20, 0.1);
  for (std::size_t i = 5; i < path.size(); ++i) path[i].pose.yaw = 0.5 * M_PI / 180;
  for (std::size_t i = 12; i < path.size(); ++i) path[i].pose.yaw = 1.5 * M_PI / 180;
  EXPECT_EQ(shape_problem(path, limit(0.1)).value(),
            "heading jumps 1.00 deg between samples 11 and 12");
  // An arc at the limit turns 0.1 x 0.1 rad between samples: that much is no jump.
  for (std::size_t i = 0; i < path.size(); ++i) path[i].pose.yaw = 0.0099 * static_cast<double>(i);
  EXPECT_EQ(shape_problem(path, limit(0.1)), std::nullopt);
  // Across the wrap at pi the turn is the short way round.
  for (std::size_t i = 0; i < path.size(); ++i) path[i].pose.yaw = i < 10 ? M_PI - 1e-3 : -M_PI;
  EXPECT_EQ(shape_problem(path, limit(0.1)), std::nullopt);
}

TEST(ShapeProblem, BadLimitsAreRefused) {
  const auto path = line({}, 5, 0.1);
  for (const ShapeLimits& bad :
       {ShapeLimits{0.0, 0.1, 0.0}, ShapeLimits{NAN, 0.1, 0.0}, ShapeLimits{0.1, -1.0, 0.0},
        ShapeLimits{0.1, 0.1, -1e-3}, ShapeLimits{0.1, INFINITY, 0.0}})
    EXPECT_THROW(shape_problem(path, bad), InvalidConfig);
}
