#pragma once
// What the grid searches share and declare: their limits (SearchLimits), outcome
// (SearchOutcome), record tables and open-list storage kept across queries, and the two search
// entry points (jump_point_search for `astar`, heading_astar for `paper`). Each search is a free
// function over a borrowed grid so that it can be tested alone; the Planner validates input and
// owns the reusable buffers. (Plain A*, the reference they are tested against, is in tests/cpp.)
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/safety_field.hpp"
#include "grid_bits.hpp"

namespace bevplan {

/// When a search must give up.
struct SearchLimits {
  std::int64_t max_expansions = 0;  ///< 0 = no limit
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Cancellation: the query stops once *cancel no longer holds cancel_epoch.
  const std::atomic<std::uint64_t>* cancel = nullptr;
  std::uint64_t cancel_epoch = 0;

  bool cancelled() const noexcept {
    return cancel != nullptr && cancel->load(std::memory_order_relaxed) != cancel_epoch;
  }
  /// The deadline has passed or the query was cancelled: every stage stops on this.
  bool expired() const { return cancelled() || std::chrono::steady_clock::now() >= deadline; }
};

/// Raw search outcome: the path as cells, start first.
struct SearchOutcome {
  Status status = Status::NoPath;
  std::string message;
  std::vector<Cell> path;
  double cost = 0.0;
  std::int64_t expansions = 0;
};

/// The open list's storage, kept across queries so that a query allocates nothing: the window
/// of per-key lists (a pool of links, a head and an occupied bit per key) and the heap of keys
/// beyond the window.
struct OpenListStorage {
  struct Link {
    std::uint32_t state;
    std::uint32_t next;
  };
  struct Entry {
    std::uint64_t key;
    std::uint32_t state;
  };
  std::vector<Link> links;
  std::vector<std::uint32_t> heads;
  std::vector<std::uint64_t> occupied;
  std::vector<Entry> far;
};

/// One record per cell for a search, kept across queries. The table is calloc'd, so its zero
/// pages (stamp 0 = never touched) are only faulted in as a search reaches them, and a query
/// does not clear it: a record stamped by an older query reads as fresh. `Node` is a trivial
/// struct with a `stamp` member, a `fault_in` byte touch() writes (and nothing reads) and a
/// static `fresh()` (an unvisited record).
template <class Node>
class NodeTable {
 public:
  OpenListStorage open;

  /// Sizes the table for `cells` cells and starts a new query.
  void begin(std::size_t cells) {
    // A new size, or the counter wrapped (old stamps could match again): a fresh zero table,
    // which costs no more than the pages the next queries touch.
    if (cells_ != cells || ++query_ == 0) {
      memory_.reset();
      nodes_ = nullptr;
      // calloc aligns to 16 bytes: one record more leaves room to align to the record's own
      // alignment (a cache line for the paper search's), inside memory that is still zero.
      memory_.reset(std::calloc(cells + 1, sizeof(Node)));
      if (!memory_) throw std::bad_alloc();
      void* start = memory_.get();
      std::size_t room = (cells + 1) * sizeof(Node);
      nodes_ = static_cast<Node*>(std::align(alignof(Node), cells * sizeof(Node), start, room));
      cells_ = cells;
      query_ = 1;
    }
  }
  /// The record of `cell`, reset to fresh if an older query last touched it.
  Node& touch(std::size_t cell) {
    Node& n = nodes_[cell];
    // Write before reading (volatile keeps the order): the first access to a page the table
    // has not used yet then faults once, for a writable page, instead of once for the shared
    // zero page and again to copy it on the first write.
    static_cast<volatile std::uint8_t&>(n.fault_in) = 0;
    if (static_cast<const volatile std::uint16_t&>(n.stamp) != query_) {
      n = Node::fresh();
      n.stamp = query_;
    }
    return n;
  }
  /// The record of a cell already touched by this query.
  Node& operator[](std::size_t cell) { return nodes_[cell]; }
  /// The current query's stamp.
  std::uint16_t query() const noexcept { return query_; }

 private:
  struct Free {
    void operator()(void* p) const noexcept { std::free(p); }
  };
  std::unique_ptr<void, Free> memory_;
  Node* nodes_ = nullptr;  // inside memory_, aligned
  std::size_t cells_ = 0;
  std::uint16_t query_ = 0;
};

/// Jump point search's record: all it keeps about a cell in 12 bytes, because its jump points
/// lie far apart and each separate array would cost a cache miss.
struct JumpNode {
  float g;                 ///< best cost so far
  std::uint32_t parent;    ///< the jump point the run into this cell started from
  std::uint16_t stamp;     ///< the query that last touched the cell
  std::uint8_t came_from;  ///< direction of that run; flags in the high bits
  std::uint8_t fault_in;   ///< see NodeTable::touch
  static JumpNode fresh() { return {std::numeric_limits<float>::infinity(), 0, 0, 8, 0}; }
};
using JumpPointWorkspace = NodeTable<JumpNode>;

/// The paper search's record of a cell, one cache line: its eight (heading) states, the
/// cell's potential and cost-to-go, each worked out once per query instead of once per move
/// into the cell, and the relaxed backward search's own state for the cell. Keeping that here
/// too means one table, and the pages of one table, for both searches over the same road. The
/// two parts have their own stamps and are reset apart, so the two searches can run at once on
/// two threads without writing to each other's part.
struct alignas(64) HeadingNode {
  // The forward search's part.
  float g[8];                 ///< best cost so far per heading; 0 once expanded
  float potential;            ///< the cell's potential, -1 until computed
  float cost_to_go;           ///< the relaxed heuristic in metres, -1 until asked for
  std::uint8_t came_from[8];  ///< heading of the previous state; flags in the high bits
  std::uint16_t stamp;        ///< the query that last touched this part
  std::uint8_t free_moves;    ///< moves::free_moves of the cell, once known
  bool known : 1;             ///< free_moves and at_goal are set (on the cell's first pop)
  bool at_goal : 1;           ///< the cell is a goal cell
  // The relaxed search's part.
  std::uint16_t relaxed_stamp;  ///< the query that last touched this part
  bool relaxed_closed;          ///< relaxed_g is final
  /// Written before either part's stamp is read (see NodeTable::touch), by both searches, so
  /// atomic; nothing reads it.
  std::atomic<std::uint8_t> fault_in;
  std::uint64_t relaxed_g;  ///< the relaxed search's cost from the goal, in whole quanta

  void reset_forward(std::uint16_t query) {
    for (int i = 0; i < 8; ++i) {
      g[i] = std::numeric_limits<float>::infinity();
      came_from[i] = 8;  // detail::kNoParent
    }
    potential = cost_to_go = -1.0f;
    free_moves = 0;
    known = at_goal = false;
    stamp = query;
  }
  void reset_relaxed(std::uint16_t query) {
    relaxed_closed = false;
    relaxed_g = std::numeric_limits<std::uint64_t>::max();
    relaxed_stamp = query;
  }
};
static_assert(sizeof(HeadingNode) == 64, "a paper record is one cache line");

/// The paper search's table, and the open list of its relaxed backward search.
struct HeadingWorkspace : NodeTable<HeadingNode> {
  OpenListStorage relaxed_open;
  /// The record of `cell` with its forward part reset if an older query last touched it.
  HeadingNode& touch_forward(std::size_t cell) {
    HeadingNode& n = fault_in(cell);
    if (n.stamp != query()) n.reset_forward(query());
    return n;
  }
  /// The same for the relaxed part.
  HeadingNode& touch_relaxed(std::size_t cell) {
    HeadingNode& n = fault_in(cell);
    if (n.relaxed_stamp != query()) n.reset_relaxed(query());
    return n;
  }

 private:
  // NodeTable::touch's write before the first read, here as an atomic store (the two searches
  // may fault in the same record at once) kept ahead of the stamp's read by a compiler fence.
  HeadingNode& fault_in(std::size_t cell) {
    HeadingNode& n = (*this)[cell];
    n.fault_in.store(0, std::memory_order_relaxed);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    return n;
  }
};

/// The `astar` profile's search: the same problem and optimal length as plain 8-connected A*
/// (the tests' grid_astar), solved by jump point search (expansions count the jump points
/// expanded). The path may be a different one of equal length. `bits` must be GridBits(grid).
SearchOutcome jump_point_search(const GridView& grid, const GridBits& bits, Cell start, Cell goal,
                                double goal_tolerance, const SearchLimits& limits,
                                JumpPointWorkspace& ws);

/// The paper's search over (row, col, heading) with steering penalty, pruning and potential.
SearchOutcome heading_astar(const GridView& grid, const SafetyField& field,
                            const PlannerConfig& config, Cell start, Cell goal,
                            const SearchLimits& limits, HeadingWorkspace& ws);

}  // namespace bevplan
