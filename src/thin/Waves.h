#pragma once
/// \file Waves.h
/// Routing of waves through columns of stacked wedges (thesis 12.3.2's propagation of an
/// invalid configuration, for whole sides). A column next to tets that stay has a side
/// fixed by them, which its own zigzag quads cannot follow (the corollary of 12.3 once that
/// side is split). It starts a wave: its sweep follows the fixed side and passes the rest
/// on through its exit side to the next column, and so on, breadth-first along free shared
/// sides, to a column with a free boundary side, which absorbs it. A second fixed side is
/// fine too: two fixed sides always merge through their common path. This file finds the
/// routes on the column graph; StackedWedges.cpp makes the sweeps.

#include <array>
#include <functional>
#include <utility>
#include <vector>

namespace galm::thin {

/// How a lateral side of a column is bounded.
enum class SideType {
  Boundary,     ///< by boundary triangles of one model face (free to re-make)
  Shared,       ///< by one other column
  Constrained,  ///< by tets that stay (or a mix)
};

/// The columns as the routing sees them.
struct WaveGraph {
  /// One column: its sides' types, and whether it may start or join a wave (not left as
  /// it is, not split at its centroids).
  struct Column {
    std::array<SideType, 3> type{};
    bool open = true;
  };
  std::vector<Column> columns;  ///< all columns
  /// The column across side s of column c, and the side of it that faces c ({-1, -1} if
  /// none); asked only for shared sides, lazily, since routes stay local.
  std::function<std::pair<int, int>(int c, int s)> across;
};

/// A column's place on a wave.
struct WaveStep {
  int wave = -1;   ///< the wave's number (-1: on none)
  int entry = -1;  ///< the side the wave comes in through (fixed, or the previous column's exit)
  int exit = -1;   ///< the side it leaves through (a free boundary side at the last column)
  int next = -1;   ///< the next column of the wave (-1 at the last)
};

/// Routes of one pass.
struct WaveRouting {
  std::vector<WaveStep> steps;  ///< per column
  std::vector<int> failed;      ///< columns with a fixed side and no route (or three fixed)
  int waves = 0;                ///< waves routed
};

/// Routes a wave from every open column with a fixed side, in column order, to the nearest
/// free boundary side within `maxColumns` columns (breadth-first, so deterministic). A
/// column joins at most one wave, and no column of a wave borders another wave's except
/// along the wave itself.
WaveRouting routeWaves(const WaveGraph& graph, int maxColumns = 64);

}  // namespace galm::thin
