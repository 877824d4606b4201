// The safety field against OpenCV's own distanceTransform on the same buffer, same library,
// same process: the ratio is bevplan's overhead (mask, potential). Run: field_bench [sizes...]
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "bevplan/safety_field.hpp"

namespace {

double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

template <typename F>
double time_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {400, 1000, 2000, 4000};
  if (argc > 1) {
    sizes.clear();
    for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  }
  std::printf(
      "| map | bevplan field (ms) | cv::distanceTransform (ms) | ratio |\n|---|---|---|---|\n");
  for (int n : sizes) {
    // Rock blobs on a free background, like a haul-road map.
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(n) * n, 0);
    std::mt19937 rng(1);
    for (int k = 0; k < n / 4; ++k) {
      const int r0 = static_cast<int>(rng() % n), c0 = static_cast<int>(rng() % n),
                rad = 5 + static_cast<int>(rng() % 30);
      for (int r = std::max(0, r0 - rad); r < std::min(n, r0 + rad); ++r)
        for (int c = std::max(0, c0 - rad); c < std::min(n, c0 + rad); ++c)
          cells[static_cast<std::size_t>(r) * n + c] = 1;
    }
    const bevplan::GridView grid(cells, n, n, 0.1);
    const cv::Mat view(n, n, CV_8U, cells.data());
    cv::Mat free_space;
    cv::compare(view, 0, free_space, cv::CMP_EQ);
    const int repeats = n >= 4000 ? 7 : 21;
    // Both produce a new field each time, as a caller would; the two alternate, after one
    // untimed round, so that drift on a shared machine and warm-up favour neither.
    const auto run_ours = [&] { bevplan::SafetyField f(grid, 1.0, 1.0); };
    const auto run_cv = [&] {
      cv::Mat dist;
      cv::distanceTransform(free_space, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    };
    run_ours();
    run_cv();
    std::vector<double> ours_t, cv_t;
    for (int i = 0; i < repeats; ++i) {
      ours_t.push_back(time_ms(run_ours));
      cv_t.push_back(time_ms(run_cv));
    }
    const double ours = median(ours_t), cv_only = median(cv_t);
    std::printf("| %d² | %.2f | %.2f | %.2f |\n", n, ours, cv_only, ours / cv_only);
  }
  return 0;
}
