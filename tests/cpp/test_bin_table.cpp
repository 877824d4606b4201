// The kinematic search's bin table: what it holds matches a std::map through growth and clears,
// and a cleared table holds nothing of what it held.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <random>

#include "bin_table.hpp"

namespace bevplan {
namespace {

using detail::BinTable;

TEST(BinTable, HoldsWhatAMapHoldsThroughGrowthAndClears) {
  BinTable table;
  std::mt19937_64 rng(7);
  for (int round = 0; round < 4; ++round) {
    std::map<std::int64_t, int> reference;
    // Keys of every sign, the extremes included, and repeats that overwrite.
    const int count = 3000 << round;
    for (int i = 0; i < count; ++i) {
      std::int64_t bin = static_cast<std::int64_t>(rng() % 5000) - 2500;
      if (i % 97 == 0) bin = std::numeric_limits<std::int64_t>::min() + i;
      if (i % 89 == 0) bin = std::numeric_limits<std::int64_t>::max() - i;
      table.set(bin, i);
      reference[bin] = i;
    }
    for (const auto& [bin, node] : reference) {
      const int* held = table.find(bin);
      ASSERT_NE(held, nullptr) << bin;
      EXPECT_EQ(*held, node);
    }
    EXPECT_EQ(table.find(2600), nullptr);
    table.clear();
    for (const auto& [bin, node] : reference) EXPECT_EQ(table.find(bin), nullptr) << bin;
  }
}

}  // namespace
}  // namespace bevplan
