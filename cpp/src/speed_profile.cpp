#include "bevplan/speed_profile.hpp"

#include <algorithm>
#include <cmath>

#include <string>

#include "angles.hpp"
#include "bevplan/errors.hpp"

namespace bevplan {

namespace {

/// A point of a stretch driven without stopping: where, with which wheel angle, and which input
/// sample it is.
struct Waypoint {
  Pose pose;
  double steering = 0.0;
  std::size_t source = 0;
};

double gap(const Pose& a, const Pose& b) { return std::hypot(b.x - a.x, b.y - a.y); }

/// The input without repeated poses, each with its input index.
std::vector<std::pair<PathSample, std::size_t>> distinct(const std::vector<PathSample>& path) {
  std::vector<std::pair<PathSample, std::size_t>> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!out.empty() && gap(out.back().first.pose, path[i].pose) <= 1e-9 &&
        std::abs(detail::wrap_angle(out.back().first.pose.yaw - path[i].pose.yaw)) <= 1e-9)
      continue;
    out.emplace_back(path[i], i);
  }
  return out;
}

/// The stretches driven in one gear, as [first, last] indices (neighbours share the cusp).
std::vector<std::pair<std::size_t, std::size_t>> gears(
    const std::vector<std::pair<PathSample, std::size_t>>& path) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (out.empty() || path[i].first.direction != path[out.back().second].first.direction)
      out.emplace_back(i - 1, i);
    else
      out.back().second = i;
  }
  return out;
}

/// The waypoints of a stretch, each wheel angle from the curvature the headings on either side
/// give (yaw change per signed metre).
std::vector<Waypoint> waypoints(const std::vector<std::pair<PathSample, std::size_t>>& path,
                                std::size_t first, std::size_t last, int direction,
                                double wheelbase) {
  std::vector<Waypoint> out;
  for (std::size_t i = first; i <= last; ++i) {
    const std::size_t a = i == first ? i : i - 1, b = i == last ? i : i + 1;
    double metres = 0.0;
    for (std::size_t k = a; k < b; ++k) metres += gap(path[k].first.pose, path[k + 1].first.pose);
    const double turn = detail::wrap_angle(path[b].first.pose.yaw - path[a].first.pose.yaw);
    const double curvature = metres > 0 ? turn / (direction * metres) : 0.0;
    out.push_back({path[i].first.pose, std::atan(wheelbase * curvature), path[i].second});
  }
  return out;
}

/// Where a stretch [first, last] is cut to steer in place: the samples where the wheel angle of
/// the interval after differs from the one before by more than `above` radians; then `last`.
std::vector<std::size_t> steering_stops(const std::vector<std::pair<PathSample, std::size_t>>& path,
                                        std::size_t first, std::size_t last, int direction,
                                        double wheelbase, double above) {
  const auto steering = [&](std::size_t j) {  // of the interval from j to j + 1
    const double metres = gap(path[j].first.pose, path[j + 1].first.pose);
    const double turn = detail::wrap_angle(path[j + 1].first.pose.yaw - path[j].first.pose.yaw);
    return std::atan(wheelbase * turn / (direction * metres));
  };
  std::vector<std::size_t> out;
  for (std::size_t k = first + 1; k < last; ++k)
    if (std::abs(steering(k) - steering(k - 1)) > above) out.push_back(k);
  out.push_back(last);
  return out;
}

/// The speeds along waypoints driven from rest to rest: as high as the speed cap, the lateral
/// acceleration and the steering rate allow, found by an accelerating and a braking pass.
std::vector<double> speeds(const std::vector<Waypoint>& w, int direction, const VehicleConfig& v,
                           double initial_speed = 0.0) {
  const std::size_t n = w.size();
  const double rate = v.max_steering_rate_deg * M_PI / 180.0;
  std::vector<double> cap(n, direction > 0 ? v.max_speed : v.max_reverse_speed), step(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    const double curvature = std::abs(std::tan(w[j].steering)) / v.wheelbase;
    if (curvature > 1e-12)
      cap[j] = std::min(cap[j], std::sqrt(v.max_lateral_acceleration / curvature));
  }
  for (std::size_t j = 0; j + 1 < n; ++j) {
    step[j] = gap(w[j].pose, w[j + 1].pose);
    // The wheels turn by |d steering| over the interval: it must last |d steering| / rate at
    // least, which holds when neither end is faster than step * rate / |d steering|.
    const double turn = std::abs(w[j + 1].steering - w[j].steering);
    if (turn > 1e-12) {
      cap[j] = std::min(cap[j], step[j] * rate / turn);
      cap[j + 1] = std::min(cap[j + 1], step[j] * rate / turn);
    }
  }
  std::vector<double> out(n, 0.0);
  out[0] = initial_speed;
  for (std::size_t j = 0; j + 2 < n; ++j)  // accelerating
    out[j + 1] =
        std::min(cap[j + 1], std::sqrt(out[j] * out[j] + 2 * v.max_acceleration * step[j]));
  // Braking, down to the first sample: one that comes out slower than it started says that the
  // start's speed cannot be kept within the limits (see SpeedProfile::reachable).
  for (std::size_t j = n - 1; j-- > 0;)
    out[j] =
        std::min(out[j], std::sqrt(out[j + 1] * out[j + 1] + 2 * v.max_deceleration * step[j]));
  if (initial_speed > 0.0 && std::min(out[0], cap[0]) < initial_speed * (1.0 - 1e-12))
    out[0] = -1.0;
  return out;
}

/// Appends the timed samples of one run from rest to rest (the first waypoint is already in
/// `out`). A run of one interval gets its midpoint: it cannot start and end at rest otherwise.
bool drive(std::vector<Waypoint> w, int direction, const VehicleConfig& v, double& t,
           std::vector<TimedSample>& out, double initial_speed = 0.0) {
  if (w.size() == 2) {
    const Pose& a = w[0].pose;
    const Pose& b = w[1].pose;
    const Waypoint mid{
        {0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.yaw + 0.5 * detail::wrap_angle(b.yaw - a.yaw)},
        0.5 * (w[0].steering + w[1].steering),
        w[1].source};
    w.insert(w.begin() + 1, mid);
  }
  std::vector<double> speed = speeds(w, direction, v, initial_speed);
  const bool reachable = speed[0] >= 0.0;
  speed[0] = initial_speed;
  for (std::size_t j = 1; j < w.size(); ++j) {
    t += 2 * gap(w[j - 1].pose, w[j].pose) / (speed[j - 1] + speed[j]);
    out.push_back({w[j].pose, direction, t, speed[j], w[j].steering, w[j].source});
  }
  return reachable;
}

/// Stands still at the last sample for `seconds`, turning the wheels to `steering`.
void stand(double seconds, double steering, int direction, double& t,
           std::vector<TimedSample>& out) {
  TimedSample still = out.back();
  t += seconds;
  still.t = t;
  still.v = 0.0;
  still.direction = direction;
  still.steering = steering;
  out.push_back(still);
}

/// Throws InvalidArray unless every sample is finite, in gear +1 or -1, and moves on from the
/// one before it whenever its heading differs: a car-like vehicle cannot turn in place.
void check_samples(const std::vector<PathSample>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathSample& p = path[i];
    const std::string at = "path sample " + std::to_string(i);
    if (!(std::isfinite(p.pose.x) && std::isfinite(p.pose.y) && std::isfinite(p.pose.yaw) &&
          std::isfinite(p.curvature)))
      throw InvalidArray(at + " is not finite");
    if (p.direction != 1 && p.direction != -1)
      throw InvalidArray(at + " has direction " + std::to_string(p.direction) +
                         "; a gear is +1 (forward) or -1 (reverse)");
    if (i > 0 && gap(path[i - 1].pose, p.pose) <= 1e-9 &&
        std::abs(detail::wrap_angle(p.pose.yaw - path[i - 1].pose.yaw)) > 1e-9)
      throw InvalidArray(at + " turns in place (" +
                         shown(detail::wrap_angle(p.pose.yaw - path[i - 1].pose.yaw)) +
                         " rad at one position): a car-like vehicle cannot");
  }
}

}  // namespace

SpeedProfile time_parameterize(const std::vector<PathSample>& raw, const VehicleConfig& vehicle,
                               const SpeedProfileOptions& options) {
  vehicle.validate();
  check_samples(raw);
  if (std::isnan(options.stop_to_steer_above) || options.stop_to_steer_above < 0)
    throw InvalidConfig("stop_to_steer_above must be >= 0 rad, got " +
                        shown(options.stop_to_steer_above));
  if (!(std::isfinite(options.initial_speed) && options.initial_speed >= 0.0))
    throw InvalidConfig("initial_speed must be finite and >= 0 m/s, got " +
                        shown(options.initial_speed));
  if (options.initial_steering && !std::isfinite(*options.initial_steering))
    throw InvalidConfig("initial_steering must be finite");
  if (options.initial_direction != 1 && options.initial_direction != -1)
    throw InvalidConfig("initial_direction must be +1 or -1, got " +
                        std::to_string(options.initial_direction));
  SpeedProfile out;
  const auto path = distinct(raw);
  if (path.empty()) return out;
  const double rate = vehicle.max_steering_rate_deg * M_PI / 180.0;
  double t = 0.0;
  const auto runs = gears(path);
  if (runs.empty()) {  // standing still
    out.samples.push_back({path.front().first.pose, path.front().first.direction, 0.0, 0.0, 0.0,
                           path.front().second});
    return out;
  }
  const bool moving = options.initial_speed > 0.0;
  for (const auto& [first, last] : runs) {
    const int direction = path[last].first.direction;
    std::size_t from = first;
    for (const std::size_t to : steering_stops(path, first, last, direction, vehicle.wheelbase,
                                               options.stop_to_steer_above)) {
      std::vector<Waypoint> w = waypoints(path, from, to, direction, vehicle.wheelbase);
      const bool starting = out.samples.empty();
      if (starting && moving) {
        // Rolling on from the state given: its wheel angle is where the wheels are now.
        if (options.initial_steering) w[0].steering = *options.initial_steering;
        out.reachable = direction == options.initial_direction;
        out.samples.push_back(
            {w[0].pose, direction, 0.0, options.initial_speed, w[0].steering, w[0].source});
      } else if (starting) {
        const double wheels = options.initial_steering.value_or(w[0].steering);
        out.samples.push_back({w[0].pose, direction, 0.0, 0.0, wheels, w[0].source});
        if (std::abs(wheels - w[0].steering) > 1e-12)  // turned standing before it moves
          stand(std::abs(wheels - w[0].steering) / rate, w[0].steering, direction, t, out.samples);
      } else {
        // Standing: at a cusp long enough to change gear, and in any case long enough to turn
        // the wheels from where the last run left them to where this one starts.
        const bool cusp = from == first;
        const double turn = std::abs(w[0].steering - out.samples.back().steering);
        stand(std::max(cusp ? vehicle.gear_change_time : 0.0, turn / rate), w[0].steering,
              direction, t, out.samples);
        ++out.stops;
      }
      const bool rolling = starting && moving;
      out.reachable &=
          drive(w, direction, vehicle, t, out.samples, rolling ? options.initial_speed : 0.0);
      from = to;
    }
  }
  out.execution_time = t;
  return out;
}

}  // namespace bevplan
