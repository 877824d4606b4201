#pragma once
// The paper's safety potential field: Euclidean distance to the nearest obstacle (OpenCV's exact
// EDT) and the potential alpha / (d * resolution + eps) derived from it.
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>

#include "bevplan/grid_view.hpp"

namespace bevplan {

class SafetyField {
 public:
  SafetyField() = default;
  /// Computes the field for `grid`. Cells outside the map are not obstacles; a map without any
  /// obstacle has distance +inf everywhere and potential 0.
  SafetyField(const GridView& grid, double alpha, double eps);

  /// Distance in cells to the nearest obstacle cell centre (0 on obstacles), CV_32F.
  const cv::Mat& distance() const noexcept { return distance_; }
  /// Potential alpha / (d * r + eps) per cell, CV_32F (alpha / eps on obstacles). Made on the
  /// first call (for plots): the searches compute it from the distance as they go, which costs
  /// less than a second map-sized buffer.
  const cv::Mat& potential() const;
  float distance_at(int row, int col) const { return distance_.at<float>(row, col); }
  /// The potential of a cell at distance `d` cells, as float (the map's precision).
  float potential_of(float d) const {
    return static_cast<float>(alpha_ / (static_cast<double>(d) * resolution_ + eps_));
  }
  float potential_at(int row, int col) const { return potential_of(distance_at(row, col)); }
  /// The smallest potential of any free cell: a lower bound on the potential paid per step.
  /// Found on the first call (a scan of the field; thread-safe).
  double min_free_potential() const;

 private:
  cv::Mat distance_;
  double alpha_ = 1.0, eps_ = 1.0, resolution_ = 1.0;
  struct Lazy {
    std::once_flag potential_once, min_potential_once;
    cv::Mat potential;
    double min_potential = 0.0;
  };
  std::shared_ptr<Lazy> lazy_ = std::make_shared<Lazy>();
};

/// OpenCV's exact EDT of the free space (cells), made in windows round the free cells (see
/// cpp/src/windowed_distance.hpp); +inf everywhere on a map without any obstacle.
cv::Mat distance_to_obstacles(const GridView& grid);

}  // namespace bevplan
