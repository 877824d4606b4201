#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bevplan/curves.hpp"

using namespace bevplan;

namespace {
double wrap(double a) { return std::remainder(a, 2 * M_PI); }

void expect_reaches(const Pose& start, const Pose& goal, const CurvePath& path, double radius) {
  ASSERT_TRUE(path.valid());
  const auto samples = sample_path(start, path, radius, 0.05);
  const Pose end = samples.back().pose;
  EXPECT_NEAR(end.x, goal.x, 1e-6);
  EXPECT_NEAR(end.y, goal.y, 1e-6);
  EXPECT_NEAR(wrap(end.yaw - goal.yaw), 0.0, 1e-6);
  double travelled = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double step = std::hypot(samples[i].pose.x - samples[i - 1].pose.x,
                                   samples[i].pose.y - samples[i - 1].pose.y);
    EXPECT_LE(step, 0.05 + 1e-9);
    travelled += step;
    // No sample turns tighter than the radius allows (a chord c of a circle turns 2 asin(c/2R)).
    EXPECT_LE(std::abs(wrap(samples[i].pose.yaw - samples[i - 1].pose.yaw)),
              2 * std::asin(std::min(1.0, step / (2 * radius))) + 1e-9);
  }
  EXPECT_NEAR(travelled, path.length, 1e-3 * path.length + 1e-9);  // chords of arcs
}
}  // namespace

TEST(Curves, DriveOnAnArcAndStraight) {
  const Pose p = drive({0, 0, 0}, 0.5, 2 * M_PI);  // half a circle of radius 2
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
  EXPECT_NEAR(std::abs(p.yaw), M_PI, 1e-12);
  const Pose q = drive({1, 1, M_PI / 2}, 0.0, -3.0);  // reverse 3 m
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(q.y, -2.0, 1e-12);
}

TEST(Curves, KnownLengths) {
  const double R = 2.0;
  EXPECT_NEAR(dubins_shortest({0, 0, 0}, {10, 0, 0}, R).length, 10.0, 1e-9);
  EXPECT_NEAR(reeds_shepp_shortest({0, 0, 0}, {10, 0, 0}, R).length, 10.0, 1e-9);
  // A quarter circle.
  EXPECT_NEAR(dubins_shortest({0, 0, 0}, {R, R, M_PI / 2}, R).length, M_PI * R / 2, 1e-9);
  EXPECT_NEAR(reeds_shepp_shortest({0, 0, 0}, {R, R, M_PI / 2}, R).length, M_PI * R / 2, 1e-9);
  // Straight back: Reeds-Shepp reverses 10 m; Dubins must drive a loop.
  const CurvePath back = reeds_shepp_shortest({0, 0, 0}, {-10, 0, 0}, R);
  EXPECT_NEAR(back.length, 10.0, 1e-9);
  ASSERT_EQ(back.segments.size(), 3u);
  for (const auto& s : back.segments) EXPECT_LE(s.length, 1e-12);
  EXPECT_GT(dubins_shortest({0, 0, 0}, {-10, 0, 0}, R).length, 10.0 + 2 * R);
  // Turning on the spot is impossible: the same position facing back costs a U-turn.
  EXPECT_GT(dubins_shortest({0, 0, 0}, {0, 0, M_PI}, R).length, M_PI * R);
}

TEST(Curves, RandomQueriesReachTheGoal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-20, 20), ang(-M_PI, M_PI), rad(1.0, 12.0);
  for (int i = 0; i < 400; ++i) {
    const Pose s{pos(rng), pos(rng), ang(rng)}, g{pos(rng), pos(rng), ang(rng)};
    const double R = rad(rng);
    const CurvePath d = dubins_shortest(s, g, R);
    const CurvePath rs = reeds_shepp_shortest(s, g, R);
    expect_reaches(s, g, d, R);
    expect_reaches(s, g, rs, R);
    for (const auto& seg : d.segments) EXPECT_GE(seg.length, -1e-12);  // Dubins never reverses
    EXPECT_LE(rs.length, d.length + 1e-9);
    EXPECT_GE(rs.length, std::hypot(g.x - s.x, g.y - s.y) - 1e-9);
    // Reeds-Shepp distance is symmetric.
    EXPECT_NEAR(reeds_shepp_shortest(g, s, R).length, rs.length, 1e-6 * rs.length);
  }
}
