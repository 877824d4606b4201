// The grid searches' open list: pops in key order (within the window and beyond it), last in
// first out among equal keys, and reuses its storage without leaking entries between queries.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "open_list.hpp"

namespace bevplan {
namespace {

using detail::OpenList;

constexpr std::uint64_t kWindow = 1u << 14;  // OpenList's window, in keys

TEST(OpenList, EqualKeysComeOutLastInFirstOut) {
  OpenListStorage storage;
  OpenList open(storage);
  for (std::uint32_t s = 1; s <= 3; ++s) open.push_key(7, s);
  open.push_key(9, 4);
  EXPECT_EQ(open.pop(), 3u);
  EXPECT_EQ(open.pop(), 2u);
  EXPECT_EQ(open.pop(), 1u);
  EXPECT_EQ(open.pop(), 4u);
  EXPECT_TRUE(open.empty());
}

TEST(OpenList, AKeyBelowTheLastPoppedIsRaisedToIt) {
  OpenListStorage storage;
  OpenList open(storage);
  open.push_key(10, 1);
  open.push_key(12, 2);
  EXPECT_EQ(open.pop(), 1u);
  open.push_key(4, 3);  // rounding undercut the last key: it comes out before key 12
  EXPECT_EQ(open.pop(), 3u);
  EXPECT_EQ(open.pop(), 2u);
}

TEST(OpenList, KeysBeyondTheWindowComeOutInOrder) {
  OpenListStorage storage;
  OpenList open(storage);
  // Far apart: each key but the first starts beyond the window of the one before.
  const std::vector<std::uint64_t> keys = {5 * kWindow + 3, 3,          2 * kWindow, 9 * kWindow,
                                           2 * kWindow + 1, kWindow - 1};
  for (std::uint32_t i = 0; i < keys.size(); ++i) open.push_key(keys[i], i);
  const std::vector<std::uint32_t> order = {1, 5, 2, 4, 0, 3};
  for (std::uint32_t expected : order) EXPECT_EQ(open.pop(), expected);
  EXPECT_TRUE(open.empty());
}

// The window is circular: a key almost a window ahead sits in a slot before the current one.
TEST(OpenList, FindsAKeyAtTheFarEndOfTheCircularWindow) {
  OpenListStorage storage;
  OpenList open(storage);
  open.push_key(10, 1);
  open.push_key(10 + kWindow - 5, 2);  // slot 5: before slot 10, in the same bit word
  open.push_key(10 + kWindow + 1, 3);  // beyond the window
  EXPECT_EQ(open.pop(), 1u);
  EXPECT_EQ(open.pop(), 2u);
  EXPECT_EQ(open.pop(), 3u);
  EXPECT_TRUE(open.empty());
}

// A monotone workload like a search's: every push is at least the last popped key, spread over
// up to three windows; each pop must be a smallest key present.
TEST(OpenList, MatchesAnOrderedReferenceOnRandomMonotoneWorkloads) {
  OpenListStorage storage;  // reused by every trial, as a planner reuses it
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    OpenList open(storage);
    std::multimap<std::uint64_t, std::uint32_t> reference;
    std::vector<std::uint64_t> key_of;
    const std::uint64_t spread = trial % 2 == 0 ? 200 : 3 * kWindow;
    std::uint64_t last = rng() % 1000;
    for (int step = 0; step < 4000; ++step) {
      const bool push = reference.empty() || rng() % 3 != 0;
      if (push) {
        const std::uint64_t key = last + rng() % spread;
        const auto state = static_cast<std::uint32_t>(key_of.size());
        key_of.push_back(key);
        open.push_key(key, state);
        reference.emplace(key, state);
      } else {
        const std::uint32_t state = open.pop();
        ASSERT_LT(state, key_of.size());
        ASSERT_EQ(key_of[state], reference.begin()->first) << "trial " << trial;
        // Remove that very entry (one of the smallest keys).
        auto range = reference.equal_range(key_of[state]);
        bool found = false;
        for (auto it = range.first; it != range.second; ++it)
          if (it->second == state) {
            reference.erase(it);
            found = true;
            break;
          }
        ASSERT_TRUE(found);
        last = key_of[state];
      }
      ASSERT_EQ(open.empty(), reference.empty());
    }
    // Half the trials stop with entries left: the next list on the storage must not see them.
  }
  OpenList fresh(storage);
  EXPECT_TRUE(fresh.empty());
  fresh.push_key(1, 42);
  EXPECT_EQ(fresh.pop(), 42u);
  EXPECT_TRUE(fresh.empty());
}

TEST(OpenList, PeekNamesTheNextStateWhenItsKeyIsCurrent) {
  OpenListStorage storage;
  OpenList open(storage);
  std::uint32_t state = 0;
  open.push_key(0, 8);
  open.push_key(0, 9);
  ASSERT_TRUE(open.peek(state));
  EXPECT_EQ(state, 9u);
  EXPECT_EQ(open.pop(), 9u);
}

}  // namespace
}  // namespace bevplan
