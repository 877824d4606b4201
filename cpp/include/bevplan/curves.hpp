#pragma once
// Shortest curvature-bounded paths between poses: Dubins (forward only) and Reeds-Shepp
// (forward and reverse), and the sampling of such paths.
#include <array>
#include <vector>

#include "bevplan/vehicle.hpp"

namespace bevplan {

/// One piece of a curve path: steering (+1 left / full lock towards +yaw, -1 right, 0 straight)
/// and signed length in metres (negative = reverse).
struct CurveSegment {
  int steer = 0;
  double length = 0.0;
};

struct CurvePath {
  std::vector<CurveSegment> segments;
  double length = 0.0;  ///< total |length| (m); +inf when no path exists
  bool valid() const;
};

/// A sample along a path: the pose and the direction of travel (+1 forward, -1 reverse).
struct PathSample {
  Pose pose;
  int direction = 1;
  double curvature = 0.0;  ///< of the motion arriving here (the first sample: leaving)
};

/// Shortest forward-only path with turning radius `radius`.
CurvePath dubins_shortest(const Pose& start, const Pose& goal, double radius);
/// Shortest path with forward and reverse motion and turning radius `radius`.
CurvePath reeds_shepp_shortest(const Pose& start, const Pose& goal, double radius);

/// The pose after driving `distance` metres (negative: reverse) on curvature `curvature`.
Pose drive(const Pose& from, double curvature, double distance);

/// Samples `path` from `start` at most `step` metres apart, both ends included.
std::vector<PathSample> sample_path(const Pose& start, const CurvePath& path, double radius,
                                    double step);

}  // namespace bevplan
