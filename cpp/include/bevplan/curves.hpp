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

/// What a curve path costs, ranked the way the kinematic search ranks motions: a forward metre
/// costs 1, a reverse metre `reverse`, a metre on a turn `turn` more, a change of direction
/// `cusp`. The defaults rank by length.
struct CurveCosts {
  double reverse = 1.0;
  double turn = 0.0;
  double cusp = 0.0;
};

double path_cost(const CurvePath& path, const CurveCosts& costs);
/// The lowest cost among the candidate paths, from their closed forms alone (not integrated):
/// a fast heuristic value. +inf when there is none.
double dubins_cost(const Pose& start, const Pose& goal, double radius, const CurveCosts& costs);
double reeds_shepp_cost(const Pose& start, const Pose& goal, double radius,
                        const CurveCosts& costs);
/// Every candidate path that, integrated, ends on `goal`, cheapest first.
std::vector<CurvePath> dubins_paths(const Pose& start, const Pose& goal, double radius,
                                    const CurveCosts& costs);
std::vector<CurvePath> reeds_shepp_paths(const Pose& start, const Pose& goal, double radius,
                                         const CurveCosts& costs);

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
