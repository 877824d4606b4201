#pragma once
// The kinematic search's record of which node holds each state bin: an open-addressing hash
// table in one flat array. A search of millions of bins frees it at once, where a node-based
// map would free its entries one by one after a cancel or a timeout.
#include <cstdint>
#include <limits>
#include <vector>

namespace bevplan::detail {

class BinTable {
 public:
  /// The node holding `bin`, or nullptr.
  int* find(std::int64_t bin) {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(bin);; i = (i + 1) & mask_) {
      if (slots_[i].bin == bin) return &slots_[i].node;
      if (slots_[i].bin == kEmpty) return nullptr;
    }
  }

  /// `bin` is held by `node` from now on.
  void set(std::int64_t bin, int node) {
    if (int* held = find(bin)) {
      *held = node;
      return;
    }
    if (2 * (size_ + 1) > slots_.size()) grow();
    insert(bin, node);
  }

 private:
  struct Slot {
    std::int64_t bin = kEmpty;
    int node = -1;
  };
  static constexpr std::int64_t kEmpty = std::numeric_limits<std::int64_t>::min();

  std::size_t home(std::int64_t bin) const {
    auto x = static_cast<std::uint64_t>(bin);  // splitmix64's finaliser
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(x ^ (x >> 31)) & mask_;
  }

  void insert(std::int64_t bin, int node) {
    std::size_t i = home(bin);
    while (slots_[i].bin != kEmpty) i = (i + 1) & mask_;
    slots_[i] = {bin, node};
    ++size_;
  }

  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), Slot{});
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.bin != kEmpty) insert(s.bin, s.node);
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace bevplan::detail
