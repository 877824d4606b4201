#pragma once
// The grid searches' open list: a monotone priority queue on integer keys.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "search.hpp"

namespace bevplan::detail {

/// Monotone priority queue for the grid searches, on integer keys that never decrease from pop
/// to pop (the searches' f with a consistent heuristic). Keys within kWindow of the smallest
/// live in a window of last-in-first-out lists, one per key: a push or a pop is a few
/// instructions on memory that stays in cache, and an occupied bit per key finds the next one.
/// Keys further ahead wait in a binary heap and move into the window as it reaches them, so any
/// spread of keys works. Equal keys come out last-in first-out: the deepest node, which reaches
/// the goal with fewer expansions; the order is deterministic. Each entry is moved at most once
/// (from the heap into the window), where a radix heap's refills move it several times.
class OpenList {
 public:
  /// Uses (and empties) the given storage, so its memory is reused across queries.
  explicit OpenList(OpenListStorage& storage) : s_(storage) { clear(); }
  /// Empties the list; the next key may be any.
  void clear() {
    current_ = 0;
    free_ = kNone;
    size_ = 0;
    if (s_.heads.size() != kWindow) {
      s_.heads.assign(kWindow, kNone);
      s_.occupied.assign(kWindow / 64, 0);
    } else {
      // Only the lists a previous query left behind need clearing.
      for (std::size_t w = 0; w < s_.occupied.size(); ++w) {
        for (std::uint64_t bits = s_.occupied[w]; bits != 0; bits &= bits - 1)
          s_.heads[w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))] = kNone;
        s_.occupied[w] = 0;
      }
    }
    s_.links.clear();
    s_.far.clear();
  }
  bool empty() const { return size_ == 0; }

  /// Pushes with key f: its float bits, which order non-negative floats as their values, less
  /// the kDropBits lowest. f to 16 float ulps (2e-6 relative) is about the precision the float
  /// g values keep after a few thousand steps anyway, and it keeps a road's keys within the
  /// window instead of the heap beyond it; dropping more bits would merge keys that the
  /// searches' costs tell apart.
  void push(double f, std::uint32_t state) {
    const float value = static_cast<float>(f);
    std::uint32_t key;
    std::memcpy(&key, &value, sizeof key);
    push_key(key >> kDropBits, state);
  }
  /// Pushes with an integer key, at least the last popped one (a smaller key, from rounding,
  /// is raised to it).
  __attribute__((always_inline)) void push_key(std::uint64_t key, std::uint32_t state) {
    if (key < current_) key = current_;
    ++size_;
    if (key - current_ < kWindow)
      link(static_cast<std::uint32_t>(key & kMask), state);
    else
      far_push(key, state);
  }
  /// The state pop() will most likely return next (to prefetch its record), or none.
  bool peek(std::uint32_t& state) const {
    const std::uint32_t head = s_.heads[slot_of(current_)];
    if (head == kNone) return false;
    state = s_.links[head].state;
    return true;
  }
  /// The state with the smallest key. Not on an empty list.
  __attribute__((always_inline)) std::uint32_t pop() {
    std::uint32_t slot = slot_of(current_);
    if (s_.heads[slot] == kNone) slot = advance();
    const std::uint32_t i = s_.heads[slot];
    const OpenListStorage::Link l = s_.links[i];
    s_.heads[slot] = l.next;
    if (l.next == kNone) s_.occupied[slot / 64] &= ~(std::uint64_t{1} << (slot % 64));
    s_.links[i].next = free_;  // recycled: the pool stays as small as the list
    free_ = i;
    --size_;
    return l.state;
  }

 private:
  static constexpr int kDropBits = 4;
  static constexpr std::uint32_t kWindow = 1u << 14;
  static constexpr std::uint32_t kMask = kWindow - 1;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static std::uint32_t slot_of(std::uint64_t key) {
    return static_cast<std::uint32_t>(key & kMask);
  }

  __attribute__((always_inline)) void link(std::uint32_t slot, std::uint32_t state) {
    std::uint32_t i = free_;
    if (i != kNone) {
      free_ = s_.links[i].next;
      s_.links[i] = {state, s_.heads[slot]};
    } else {
      i = static_cast<std::uint32_t>(s_.links.size());
      s_.links.push_back({state, s_.heads[slot]});
    }
    s_.heads[slot] = i;
    s_.occupied[slot / 64] |= std::uint64_t{1} << (slot % 64);
  }

  /// Moves current_ to the next key that has entries and returns its slot: the next occupied
  /// slot in the window, or when the window is empty the smallest key beyond it. Keys beyond
  /// the window that it now covers move into it first, so that the window holds the minimum.
  std::uint32_t advance() {
    const std::uint32_t slot = slot_of(current_);
    const std::uint32_t words = kWindow / 64;
    // Slots from `slot` to the next occupied one: most often in the same word.
    std::uint64_t bits = s_.occupied[slot / 64] & (~std::uint64_t{0} << (slot % 64));
    std::uint32_t ahead = kWindow;
    if (bits != 0) {
      ahead = (slot & ~63u) + static_cast<std::uint32_t>(__builtin_ctzll(bits)) - slot;
    } else {
      for (std::uint32_t k = 1; k <= words; ++k) {
        const std::uint32_t w = (slot / 64 + k) % words;
        bits = s_.occupied[w];
        if (k == words) bits &= ~(~std::uint64_t{0} << (slot % 64));  // wrapped round: before slot
        if (bits != 0) {
          ahead = (w * 64 + static_cast<std::uint32_t>(__builtin_ctzll(bits)) - slot) & kMask;
          break;
        }
      }
    }
    current_ = ahead < kWindow ? current_ + ahead : far_min();
    if (!s_.far.empty()) migrate();
    return slot_of(current_);
  }
  /// Moves the entries beyond the window that it now covers into it.
  void migrate() {
    while (!s_.far.empty() && far_min() - current_ < kWindow) {
      const OpenListStorage::Entry e = far_pop();
      link(slot_of(e.key), e.state);
    }
  }

  // Beyond the window: a binary min-heap on key. Only maps whose costs spread over more than
  // kWindow keys at once use it.
  static bool later(const OpenListStorage::Entry& a, const OpenListStorage::Entry& b) {
    return a.key > b.key;
  }
  void far_push(std::uint64_t key, std::uint32_t state) {
    s_.far.push_back({key, state});
    std::push_heap(s_.far.begin(), s_.far.end(), later);
  }
  std::uint64_t far_min() const { return s_.far.front().key; }
  OpenListStorage::Entry far_pop() {
    std::pop_heap(s_.far.begin(), s_.far.end(), later);
    const OpenListStorage::Entry e = s_.far.back();
    s_.far.pop_back();
    return e;
  }

  OpenListStorage& s_;
  std::uint64_t current_ = 0;  // the smallest key any entry can have
  std::uint32_t free_ = kNone;
  std::size_t size_ = 0;
};

}  // namespace bevplan::detail
