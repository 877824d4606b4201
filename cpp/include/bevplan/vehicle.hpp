#pragma once
// The truck: a car-like (bicycle-model) vehicle with a rectangular body, and its pose.
#include <cmath>

namespace bevplan {

/// A pose of the reference point (the rear axle centre) in the grid frame: x = col * r,
/// y = row * r (metres), yaw in radians from the +x axis towards +y.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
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

  /// R = wheelbase / tan(max steer): the tightest circle the rear axle can drive.
  double min_turning_radius() const { return wheelbase / std::tan(max_steer_deg * M_PI / 180.0); }
  double max_curvature() const { return 1.0 / min_turning_radius(); }
  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

}  // namespace bevplan
