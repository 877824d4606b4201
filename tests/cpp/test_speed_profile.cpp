#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bevplan/errors.hpp"
#include "bevplan/speed_profile.hpp"

using namespace bevplan;

namespace {

constexpr double kStep = 0.1;  // metres between path samples

/// Appends `metres` of straight motion (in `direction`) to `path`, starting at its last pose.
void straight(std::vector<PathSample>& path, double metres, int direction) {
  const Pose from = path.empty() ? Pose{} : path.back().pose;
  if (path.empty()) path.push_back({from, direction, 0.0});
  const int n = static_cast<int>(std::lround(metres / kStep));
  for (int i = 1; i <= n; ++i) {
    const double s = direction * i * kStep;
    path.push_back({{from.x + s * std::cos(from.yaw), from.y + s * std::sin(from.yaw), from.yaw},
                    direction,
                    0.0});
  }
}

/// Appends a forward left arc of `radius` turning by `angle` radians.
void arc(std::vector<PathSample>& path, double radius, double angle) {
  const Pose from = path.back().pose;
  const int n = static_cast<int>(std::lround(radius * angle / kStep));
  for (int i = 1; i <= n; ++i) {
    const double turn = angle * i / n;
    const Pose p{from.x + radius * (std::sin(from.yaw + turn) - std::sin(from.yaw)),
                 from.y - radius * (std::cos(from.yaw + turn) - std::cos(from.yaw)),
                 from.yaw + turn};
    path.push_back({p, 1, 1.0 / radius});
  }
}

/// Time to drive `d` metres from rest to rest with the given cap, acceleration and braking.
double rest_to_rest(double d, double cap, double accel, double brake) {
  const double peak = std::sqrt(2 * d * accel * brake / (accel + brake));
  if (peak <= cap) return peak / accel + peak / brake;
  const double ramps = cap * cap / (2 * accel) + cap * cap / (2 * brake);
  return cap / accel + cap / brake + (d - ramps) / cap;
}

}  // namespace

TEST(SpeedProfile, AStraightRunAcceleratesCruisesAndBrakes) {
  std::vector<PathSample> path;
  straight(path, 100.0, 1);
  const VehicleConfig truck;
  const SpeedProfile profile = time_parameterize(path, truck);
  // 16 m to reach 4 m/s in 8 s, 11.43 m to brake in 5.71 s, the rest at 4 m/s.
  EXPECT_NEAR(profile.execution_time, 8.0 + 4.0 / 0.7 + (100.0 - 16.0 - 16.0 / 1.4) / 4.0, 1e-3);
  EXPECT_EQ(profile.stops, 0);
  EXPECT_DOUBLE_EQ(profile.samples.front().v, 0.0);
  EXPECT_DOUBLE_EQ(profile.samples.back().v, 0.0);
  for (const TimedSample& s : profile.samples) EXPECT_LE(s.v, truck.max_speed + 1e-12);
}

TEST(SpeedProfile, AGearChangeStandsStillForTheGearChangeTime) {
  std::vector<PathSample> path;
  straight(path, 10.0, 1);
  straight(path, 10.0, -1);
  const VehicleConfig truck;
  const SpeedProfile profile = time_parameterize(path, truck);
  EXPECT_EQ(profile.stops, 1);
  EXPECT_NEAR(profile.execution_time,
              rest_to_rest(10.0, 4.0, 0.5, 0.7) + 2.0 + rest_to_rest(10.0, 2.0, 0.5, 0.7), 1e-3);
  // The stand: the same pose twice, gear_change_time apart, at rest, the gear changed.
  std::size_t cusp = 0;
  while (profile.samples[cusp + 1].direction > 0) ++cusp;
  const TimedSample& before = profile.samples[cusp];
  const TimedSample& after = profile.samples[cusp + 1];
  EXPECT_DOUBLE_EQ(before.pose.x, after.pose.x);
  EXPECT_DOUBLE_EQ(before.v, 0.0);
  EXPECT_DOUBLE_EQ(after.v, 0.0);
  EXPECT_NEAR(after.t - before.t, truck.gear_change_time, 1e-12);
}

TEST(SpeedProfile, ACurveIsDrivenWithinTheLateralLimit) {
  std::vector<PathSample> path;
  straight(path, 30.0, 1);
  arc(path, 12.0, M_PI / 2);
  straight(path, 30.0, 1);
  VehicleConfig truck;
  truck.max_steering_rate_deg = 1e3;  // the curvature jumps cost nothing here
  const SpeedProfile profile = time_parameterize(path, truck);
  double slowest_on_arc = truck.max_speed;
  for (const TimedSample& s : profile.samples) {
    const double curvature = std::abs(std::tan(s.steering)) / truck.wheelbase;
    EXPECT_LE(s.v * s.v * curvature, truck.max_lateral_acceleration + 1e-9);
    if (curvature > 0.07) slowest_on_arc = std::min(slowest_on_arc, s.v);
  }
  EXPECT_NEAR(slowest_on_arc, std::sqrt(truck.max_lateral_acceleration * 12.0), 0.05);
}

TEST(SpeedProfile, ACurvatureJumpIsACrawlByDefaultAndAStopWhenAsked) {
  std::vector<PathSample> path;
  straight(path, 30.0, 1);
  arc(path, 20.0, M_PI / 2);
  const VehicleConfig truck;
  const double rate = truck.max_steering_rate_deg * M_PI / 180.0;
  const SpeedProfile crawl = time_parameterize(path, truck);
  EXPECT_EQ(crawl.stops, 0);
  for (std::size_t i = 1; i < crawl.samples.size(); ++i) {
    const double dt = crawl.samples[i].t - crawl.samples[i - 1].t;
    EXPECT_LE(std::abs(crawl.samples[i].steering - crawl.samples[i - 1].steering),
              rate * dt + 1e-9);
  }
  SpeedProfileOptions options;
  options.stop_to_steer_above = M_PI / 180.0;
  const SpeedProfile stop = time_parameterize(path, truck, options);
  EXPECT_EQ(stop.stops, 1);
  // The stand turns the wheels from straight to the arc's angle at the steering rate.
  double longest_stand = 0.0;
  for (std::size_t i = 1; i < stop.samples.size(); ++i)
    if (stop.samples[i].v == 0.0 && stop.samples[i - 1].v == 0.0)
      longest_stand = std::max(longest_stand, stop.samples[i].t - stop.samples[i - 1].t);
  EXPECT_NEAR(longest_stand, std::atan(truck.wheelbase / 20.0) / rate, 0.02 / rate);
}

TEST(SpeedProfile, StandingStillTakesNoTime) {
  const std::vector<PathSample> path(3, PathSample{{1.0, 2.0, 0.5}, 1, 0.0});
  const SpeedProfile profile = time_parameterize(path, VehicleConfig{});
  ASSERT_EQ(profile.samples.size(), 1u);
  EXPECT_DOUBLE_EQ(profile.execution_time, 0.0);
  EXPECT_EQ(time_parameterize({}, VehicleConfig{}).samples.size(), 0u);
}

TEST(SpeedProfile, RefusesWhatNoVehicleCanDrive) {
  std::vector<PathSample> line;
  straight(line, 1.0, 1);
  VehicleConfig backwards;
  backwards.max_speed = -1.0;
  EXPECT_THROW(time_parameterize(line, backwards), InvalidConfig);
  std::vector<PathSample> gear = line;
  gear[3].direction = 7;
  EXPECT_THROW(time_parameterize(gear, VehicleConfig{}), InvalidArray);
  std::vector<PathSample> nan = line;
  nan[2].pose.x = std::nan("");
  EXPECT_THROW(time_parameterize(nan, VehicleConfig{}), InvalidArray);
  const std::vector<PathSample> spin = {{{0, 0, 0}, 1, 0.0}, {{0, 0, 1.0}, 1, 0.0}};
  try {
    time_parameterize(spin, VehicleConfig{});
    ADD_FAILURE() << "a turn in place was timed";
  } catch (const InvalidArray& e) {
    EXPECT_NE(std::string(e.what()).find("turns in place"), std::string::npos) << e.what();
  }
}
