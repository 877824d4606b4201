#pragma once
// Transparent huge pages for the map-sized buffers that are written in full once built.
#include <cstddef>

namespace bevplan::detail {

/// Asks the kernel to back the whole 2 MB pages inside [data, data + bytes) with transparent
/// huge pages (Linux, where THP is enabled for madvise). A fresh map-sized buffer then takes a
/// few faults of 2 MB pages instead of thousands of 4 KB ones, which cost more than writing it.
/// Memory already backed, or a system without THP, is left as it is.
void advise_huge_pages(void* data, std::size_t bytes) noexcept;

}  // namespace bevplan::detail
