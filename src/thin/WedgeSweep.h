#pragma once
/// \file WedgeSweep.h
/// Tetrahedronizations of a stack of wedges (thesis 12.2-12.3) without new points, in
/// lattice form. A column stands on a base triangle (a, b, c) and is bounded by the three
/// edge paths from its corners to the opposite face. Each lateral side, the triangulated
/// "quadrilateral" between two paths x and y (Fig. 12.3), is a strip in which every
/// triangle moves one of the two paths up by one vertex: its SideOrder. A tet of the column
/// moves one path up while the other two stay, so a tetrahedronization is one sequence of
/// all the steps (a sweep) whose restriction to every pair of paths is that side's order.
/// At each state at most one path may step (two paths allowed at once would contradict
/// the order of their shared side), so the sweep is unique when it exists and the column
/// has no tetrahedronization exactly when it deadlocks: the order of steps around the
/// three sides is cyclic. Rules 1-3 of 12.3 and their corollary are consequences of this
/// test (tested in thin_tests).

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace galm::thin {

/// The triangulation of one lateral side between paths x and y: per triangle, from the
/// base up, 0 if it moves path x up one vertex, 1 if it moves path y. Its length is the
/// number of edges of x plus those of y.
using SideOrder = std::vector<uint8_t>;

/// Kinds of side triangulations (Fig. 12.4a).
enum class SideKind {
  Zigzag,    ///< both paths reach level k together for every k (a rung at every level)
  Diagonal,  ///< one path climbs all the way before the other moves
  General,   ///< anything else
};

/// A zigzag side with `levels` levels; xFirst[k] tells which path steps first in level k.
SideOrder zigzagSide(const std::vector<bool>& xFirst);
/// A diagonal side: all of one path's n steps, then all of the other's.
SideOrder diagonalSide(int n, bool xFirst);
/// The kind of a side with n edges on each path.
SideKind kindOf(const SideOrder& side);

/// The sweep of a column: the sequence of path indices (0 = a, 1 = b, 2 = c) that moves
/// the base triangle to the top, given the sides ab (0 = a), bc (0 = b) and ca (0 = c) and
/// the number of edges of each path; nullopt if the sides admit no tetrahedronization.
std::optional<std::vector<int>> sweepOrder(const SideOrder& ab, const SideOrder& bc,
                                           const SideOrder& ca, const std::array<int, 3>& n);

/// The side order between paths x and y (indices 0-2) that a sweep implies.
SideOrder sideOf(const std::vector<int>& sweep, int x, int y);

/// The tets of a sweep as path-vertex levels: each tet lists (path, level) for its four
/// corners, the triangle (a_i, b_j, c_k) first and the new vertex last.
std::vector<std::array<std::array<int, 2>, 4>> sweepTets(const std::vector<int>& sweep);

}  // namespace galm::thin
