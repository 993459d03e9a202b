#pragma once
/// \file CentroidSplit.h
/// Fig. 12.12b in a column of stacked wedges: when the three lateral sides of a column are
/// fixed (by tets that stay, or by a wave that found no free boundary side) in an order
/// that no sweep of the column follows, the base and the top triangles are split at their
/// centroids and a new path Z joins the two centroids. The column becomes three columns
/// (P_i, P_i+1, Z), each with one of the old sides and two new, free sides towards Z; the
/// new sides are chosen here so that all three columns sweep (thesis 12.3.2: "the face is
/// split at the centroid and the new edges assigned diagonal directions appropriately so
/// as to form 3 valid triangle configurations"). This file is the combinatorial part.

#include <array>
#include <optional>
#include <vector>

#include "thin/WedgeSweep.h"

namespace galm::thin {

/// The sides of the three columns of a centroid split.
struct CentroidSplitSides {
  /// For column i (paths P_i, P_i+1, Z in that order): its sides (P_i, P_i+1), which is
  /// the old side i, (P_i+1, Z) and (Z, P_i), in the SideOrder convention of sweepOrder.
  std::array<std::array<SideOrder, 3>, 3> sides;
  /// before[j][k]: steps path P_j has made when Z makes its step k.
  std::array<std::vector<int>, 3> before;
};

/// Chooses the new sides for a column whose old sides are `outer` (side i between P_i and
/// P_i+1, n edges on every path, any orders): Z's step k comes where every P_j is as near
/// as the old sides allow to the middle of its step k (a dynamic programme over the states
/// the three old sides pass through; ties go to the first state, so the choice is
/// deterministic). A choice always exists (Z may climb first); nullopt only if `outer` is
/// malformed.
std::optional<CentroidSplitSides> centroidSplitSides(const std::array<SideOrder, 3>& outer, int n);

}  // namespace galm::thin
