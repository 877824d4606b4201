#include <algorithm>

#include "bevplan/search.hpp"

namespace bevplan {

void SearchWorkspace::begin(std::size_t cells, int states_per_cell) {
  const std::size_t states = cells * static_cast<std::size_t>(states_per_cell);
  if (stamp.size() != cells || per_cell_ != states_per_cell) {
    // First use, or another search shape: allocate once and mark every cell stale.
    per_cell_ = states_per_cell;
    g.reset(new float[states]);  // default-initialised: untouched pages are never faulted in
    came_from.reset(new std::uint8_t[states]);
    stamp.assign(cells, 0);
    query = 0;
  }
  if (++query == 0) {  // the counter wrapped: old stamps could match again
    std::fill(stamp.begin(), stamp.end(), 0);
    query = 1;
  }
  for (auto& bucket : open.buckets) bucket.clear();
}

}  // namespace bevplan
