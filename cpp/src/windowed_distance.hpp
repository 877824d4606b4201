#pragma once
// OpenCV's exact EDT, computed in windows round the parts of a map that hold free cells, none of
// them wider than the EDT computes exactly.
#include <opencv2/core.hpp>

namespace bevplan::detail {

/// The widest image (columns) whose DIST_MASK_PRECISE transform OpenCV 4.6 computes exactly:
/// beyond it the squared column numbers pass float's exact integers and obstacle cells can read
/// a distance of 1 (opencv/opencv#22732, fixed in 4.8; Debian's libopencv-dev is 4.6).
constexpr int kWidestExactTransform = 4096;

/// The distance (cells) from each cell of `free_space` (CV_8U, non-zero: free) to the nearest
/// zero cell, outside the image counting as free, into `distance` (CV_32F, allocated here):
/// what cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE) computes, cell for cell, where it is
/// exact. +inf everywhere when there is no zero cell.
///
/// A haul-road map is mostly rock, whose distance is 0: the map is cut into blocks, and only the
/// runs of blocks that hold a free cell are transformed, each in a window round it (runs joined
/// into one rectangle where its window is smaller than theirs apart). A window a halo wider
/// than its rectangle holds every obstacle nearer than the halo to it; a rectangle whose
/// distances all come out below the halo is therefore exact, and any other is done again with
/// twice the halo. A map whose windows would cover most of it is transformed whole.
///
/// No transform is wider than `widest` columns: a map wider than that but not taller is worked
/// on transposed, and on one wider and taller a window's halo stops at widest / 4, so that a
/// cell farther than that from every obstacle reads widest / 4 (a lower bound: there is no
/// obstacle nearer).
void windowed_distance(const cv::Mat& free_space, cv::Mat& distance,
                       int widest = kWidestExactTransform);

}  // namespace bevplan::detail
