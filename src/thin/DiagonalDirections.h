#pragma once
/// \file DiagonalDirections.h
/// Choosing the diagonal directions of the lateral quads of a set of wedges so that every
/// wedge has a tetrahedronization (thesis 12.3.2, Fig. 12.11). A wedge (one level of a
/// column) is invalid exactly when its three quads' directions are cyclic (Rule 1). Free
/// quads may be flipped; quads fixed by the mesh around may not. An invalid wedge is made
/// valid by flipping a chain of free quads that ends (a) at a neighbour the flip leaves
/// valid, (b) at another invalid wedge (both become valid), or (c) at a free quad on the
/// boundary of the set. With every bounding quad fixed, an odd number of invalid wedges in
/// a connected set cannot all be fixed this way; those are reported.

#include <array>
#include <vector>

namespace galm::thin {

/// Wedges and the quads between them.
struct DirectionProblem {
  /// A lateral quad: its current diagonal (a boolean whose meaning each wedge reads through
  /// `sameSense`), whether it may be flipped, whether it is on the boundary of the set.
  struct Quad {
    bool value = true;
    bool fixed = false;
    bool boundary = false;
  };
  /// A wedge: its three quads, around its base in order, and for each whether the quad's
  /// value true means that the side's first path (in that order) steps up first.
  struct Wedge {
    std::array<int, 3> quad{};
    std::array<bool, 3> sameSense{};
  };
  std::vector<Quad> quads;    ///< all quads
  std::vector<Wedge> wedges;  ///< all wedges
};

/// True if wedge w's directions are cyclic (it has no tetrahedronization: Rule 1).
bool isCyclic(const DirectionProblem& p, int w);

/// What resolveDirections did.
struct DirectionResult {
  int flips = 0;                ///< quads flipped
  std::vector<int> unresolved;  ///< wedges still cyclic (no chain of free quads helps)
};

/// Makes every wedge acyclic where a chain of flips can (shortest chains, breadth-first,
/// wedges in index order: deterministic).
DirectionResult resolveDirections(DirectionProblem& p);

}  // namespace galm::thin
