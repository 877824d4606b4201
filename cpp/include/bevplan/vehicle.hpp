#pragma once
// The truck: a car-like (bicycle-model) vehicle with a rectangular body, and its pose.
#include <algorithm>
#include <cmath>

namespace bevplan {

/// A pose of the reference point (the rear axle centre) in the grid frame: x = col * r,
/// y = row * r (metres), yaw in radians from the +x axis towards +y.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// The largest |yaw| (rad) a planner takes: a heading, not a count of turns. Past it a double's
/// spacing grows towards a full turn, so no wrapping could say which heading was meant.
inline constexpr double kMaxAbsYaw = 1e6;

/// The body as a rectangle in the vehicle frame (x forward from the reference point, y left),
/// grown by a margin: the one description of the vehicle's shape that the footprint checks, the
/// heuristics, the plots and the scenarios use.
struct BodyRectangle {
  double rear = 0.0;        ///< reference point to the rear edge (m)
  double front = 0.0;       ///< reference point to the front edge (m)
  double half_width = 0.0;  ///< centre line to either side (m)

  double half_length() const { return 0.5 * (rear + front); }
  /// Reference point to the rectangle's centre, along the heading (m).
  double centre_offset() const { return 0.5 * (front - rear); }
  /// Largest distance from the reference point to a point of the rectangle.
  double reach() const { return std::hypot(std::max(front, rear), half_width); }
  /// Largest disc round the reference point inside the rectangle.
  double inradius() const { return std::min({half_width, rear, front}); }
};

/// Body and steering of the vehicle. The defaults approximate a 90-100 t rigid-frame haul
/// truck (the class of the Caterpillar 777 and Komatsu HD785: about 10.5 m long, 6.5 m wide,
/// 4.6 m wheelbase, a turning radius a little over 10 m); set your truck's own figures from its
/// manufacturer's specification sheet.
struct VehicleConfig {
  double length = 10.5;         ///< bumper to bumper (m)
  double width = 6.5;           ///< overall (m)
  double wheelbase = 4.6;       ///< front to rear axle (m)
  double rear_overhang = 2.5;   ///< rear axle (the reference point) to the rear bumper (m)
  double max_steer_deg = 24.0;  ///< largest front-wheel steering angle
  // How the loaded truck may drive a trajectory (the limits of a mining spotting benchmark).
  double max_speed = 4.0;                 ///< forward (m/s)
  double max_reverse_speed = 2.0;         ///< reverse (m/s)
  double max_acceleration = 0.5;          ///< m/s²
  double max_deceleration = 0.7;          ///< braking, m/s²
  double max_lateral_acceleration = 1.0;  ///< v² |κ| at most this (m/s²)
  double max_steering_rate_deg = 5.0;     ///< of the front-wheel angle, deg/s, moving or standing
  double gear_change_time = 2.0;  ///< standing still to change between forward and reverse (s)

  /// R = wheelbase / tan(max steer): the tightest circle the rear axle can drive.
  double min_turning_radius() const { return wheelbase / std::tan(max_steer_deg * M_PI / 180.0); }
  double max_curvature() const { return 1.0 / min_turning_radius(); }
  /// The body grown by `margin` on every side.
  BodyRectangle body(double margin = 0.0) const {
    return {rear_overhang + margin, length - rear_overhang + margin, width / 2 + margin};
  }
  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

}  // namespace bevplan
