#pragma once
// The kinematic search's record of which node holds each state bin: an open-addressing hash
// table in one flat array, emptied at once by a new generation, so that a table kept for the
// next query costs nothing to clear however large the last one made it.
#include <cstdint>
#include <vector>

namespace bevplan::detail {

class BinTable {
 public:
  /// The node holding `bin`, or nullptr.
  int* find(std::int64_t bin) {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(bin);; i = (i + 1) & mask_) {
      if (slots_[i].generation != generation_) return nullptr;  // an empty slot
      if (slots_[i].bin == bin) return &slots_[i].node;
    }
  }

  /// Holds no bin from now on; keeps its memory.
  void clear() {
    size_ = 0;
    if (++generation_ == 0) {  // every slot's mark is ambiguous once the count wraps
      slots_.assign(slots_.size(), Slot{});
      generation_ = 1;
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
    std::int64_t bin = 0;
    int node = -1;
    std::uint32_t generation = 0;  ///< the table's generation when filled; any other: empty
  };

  std::size_t home(std::int64_t bin) const {
    auto x = static_cast<std::uint64_t>(bin);  // splitmix64's finaliser
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(x ^ (x >> 31)) & mask_;
  }

  void insert(std::int64_t bin, int node) {
    std::size_t i = home(bin);
    while (slots_[i].generation == generation_) i = (i + 1) & mask_;
    slots_[i] = {bin, node, generation_};
    ++size_;
  }

  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), Slot{});
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.generation == generation_) insert(s.bin, s.node);
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

}  // namespace bevplan::detail
