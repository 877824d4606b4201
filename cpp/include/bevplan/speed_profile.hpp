#pragma once
// When the truck is where along a path: the time parameterisation of a trajectory under the
// vehicle's speed, acceleration, lateral-acceleration and steering-rate limits.
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "bevplan/curves.hpp"
#include "bevplan/vehicle.hpp"

namespace bevplan {

/// A sample of a timed trajectory.
struct TimedSample {
  Pose pose;
  int direction = 1;       ///< +1 forward, -1 reverse: the gear engaged here
  double t = 0.0;          ///< seconds from the start
  double v = 0.0;          ///< speed along the direction of travel (m/s), >= 0
  double steering = 0.0;   ///< front-wheel angle (rad), atan(wheelbase * curvature)
  std::size_t source = 0;  ///< the path sample it is (a stop repeats it; a midpoint added to a
                           ///< one-interval stretch is that interval's end)
};

/// A trajectory in time. Between consecutive samples the acceleration is constant, so each
/// interval's length is (v_i + v_i+1) / 2 * dt; a stop is a repeated pose with t increasing at
/// v = 0. The curvature of a sample is read from the headings on either side of it.
struct SpeedProfile {
  std::vector<TimedSample> samples;
  double execution_time = 0.0;  ///< t of the last sample (s)
  int stops = 0;                ///< stops inside the trajectory (gear changes, steering in
                                ///< place), not its ends
  /// False when the path cannot be driven from SpeedProfileOptions' initial state: moving, the
  /// truck cannot brake or steer in time for what the path asks first, or the path starts in
  /// the other gear. The samples are then not to be driven.
  bool reachable = true;
};

struct SpeedProfileOptions {
  /// Stand still to turn the wheels at every sample where the wheel angle of the interval after
  /// it differs from that of the interval before by more than this many radians. The default never
  /// stops for steering: the truck slows down enough for the steering rate instead (a curvature
  /// jump then costs a crawl, not a stop).
  double stop_to_steer_above = std::numeric_limits<double>::infinity();
  /// The truck's state where the path begins (a replanned path joining the one being driven):
  /// its speed (m/s, >= 0) in the gear `initial_direction`, and its wheel angle (rad). By
  /// default it starts at rest with its wheels where the path needs them; at rest with other
  /// wheel angle it first turns them standing; moving, its first sample keeps this speed and
  /// wheel angle, and the rest of the profile follows from them.
  double initial_speed = 0.0;
  std::optional<double> initial_steering;
  int initial_direction = 1;
};

/// Times `path` (samples of one motion, at most a few decimetres apart) for `vehicle`: it
/// starts and ends at rest; each sample's speed is the highest the limits allow, found by a
/// forward (acceleration) and a backward (braking) pass. A change of direction happens at rest,
/// standing gear_change_time (longer if the wheels need more to turn); where the steering must
/// change quickly the truck slows down enough for the steering rate (or, as options say, stops
/// to steer in place). Throws InvalidConfig for a vehicle that fails validate(), InvalidArray
/// for a sample that is not finite, has a gear other than +1 / -1 or turns in place.
SpeedProfile time_parameterize(const std::vector<PathSample>& path, const VehicleConfig& vehicle,
                               const SpeedProfileOptions& options = {});

}  // namespace bevplan
