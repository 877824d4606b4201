#pragma once
// A kinematic search tree's storage: its nodes, open list, bin table and junction buckets. A
// planner keeps one per tree across queries, so that a search of millions of nodes frees
// nothing when it stops (a cancel returns at once) and the next query reuses the memory; the
// buffers stay at the size of the largest query the planner has run.
#include <vector>

#include "bevplan/curves.hpp"
#include "bin_table.hpp"

namespace bevplan::detail {

struct TreeNode {
  Pose pose;
  double g = 0.0;
  int parent = -1;
  int direction = 0;        ///< search-time direction of the motion that reached it; 0 at the root
  double curvature = 0;     ///< of that motion
  double distance = 0.0;    ///< its signed search-time length
  int lattice = 0;          ///< where it is keyed: -1 fine, 0 base, k > 0 open
  double run = 0.0;         ///< metres in the current direction
  bool after_cusp = false;  ///< the current run began at a change of gear
  bool closed = false;
  bool keyed = false;  ///< its open-list key holds the full heuristic, not only the obstacle part
};

struct OpenEntry {
  double f;
  double g;
  int node;
};

struct TreeBuffers {
  std::vector<TreeNode> nodes;
  std::vector<OpenEntry> open;
  BinTable best;             ///< the node holding each state bin
  std::vector<int> buckets;  ///< per bucket and heading sector, the node last expanded

  /// Empties every buffer and keeps its memory.
  void clear() {
    nodes.clear();
    open.clear();
    best.clear();
  }
};

/// The buffers of a query's two trees.
struct KinematicBuffers {
  TreeBuffers trees[2];
};

}  // namespace bevplan::detail
