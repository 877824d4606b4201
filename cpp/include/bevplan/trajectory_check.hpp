#pragma once
// The per-sample checks that verify a trajectory's shape before it is handed to the vehicle:
// sample spacing, curvature (as reported and as the samples bend) and heading continuity. The
// footprint's checks along the motion are FootprintChecker's.
#include <optional>
#include <string>
#include <vector>

#include "bevplan/curves.hpp"

namespace bevplan {

struct ShapeLimits {
  double max_curvature = 0.0;     ///< 1/m: the vehicle's 1 / R
  double max_spacing = 0.1;       ///< metres between consecutive samples, at most
  double curvature_slack = 1e-4;  ///< relative slack on max_curvature: the samples' rounding

  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

/// The first reason `path` is not drivable as a shape, or nullopt when it is:
/// - consecutive samples farther apart than max_spacing;
/// - a sample's curvature above the limit (max_curvature x (1 + curvature_slack));
/// - the circle through three consecutive samples of one gear bending more than the limit (the
///   sample where the gear changes belongs to both gears' stretches);
/// - a heading change between two samples larger than an arc at the limit turns between them.
/// The messages name the value found and the limit.
std::optional<std::string> shape_problem(const std::vector<PathSample>& path,
                                         const ShapeLimits& limits);

}  // namespace bevplan
