#pragma once
/// \file PrismTemplates.h
/// Boundary layer prisms (thesis 7.7) as three tets, their quads' diagonals (7.3), and the
/// prism validity check (6.2.3).
///
/// A boundary layer prism of layer l stands on a mesh face use: bottom a0 a1 a2 = node l of
/// the growth curves at the face's three vertices, in the face use's counter-clockwise
/// order seen from the side the layers grow to; top b0 b1 b2 = node l + 1 of the same
/// curves. Local numbering is Topology.h's prism numbering:
///
/// ```
///      3-------5      b0 b1 b2 (node l+1)       quads (side s over base edge s, s+1):
///      |.     /|                                  s=0: 0 1 4 3   s=1: 1 2 5 4   s=2: 2 0 3 5
///      |  4    |                                quad-local: 0 = a, 1 = b (bottom),
///      0--|----2      a0 a1 a2 (node l)                     2 = b', 3 = a' (top)
///       . |   /
///         1
/// ```
///
/// Diagonal rule (7.3, 7.7): every quad's diagonal goes from the bottom node of the vertex
/// with the lower ID to the top node of the other. IDs are those of the base mesh vertices,
/// so a quad shared by two prisms (or by a prism and a model-face triangulation) is split
/// the same way from both sides, and, since IDs cannot increase strictly around a triangle,
/// no prism gets the two untetrahedralisable diagonal cycles of Fig. 7.7a (vii, viii).
/// The base vertex r with the lowest ID carries two diagonals and is the template's
/// reference vertex; with p1 = r+1, p2 = r+2 (mod 3) only two templates remain (Fig. 7.8):
///
/// ```
///   shared by both:  (r, p1', p2', r')                    the tet at the top of r's edge
///   Template A:      (r, p1, p2, p2') (r, p1, p2', p1')   ID(p1) < ID(p2): diagonal p1-p2'
///   Template B:      (r, p1, p2, p1') (r, p1', p2, p2')   ID(p2) < ID(p1): diagonal p2-p1'
/// ```
///
/// Every tet is listed positively (det[x1-x0, x2-x0, x3-x0] > 0 for a right prism).

#include <array>
#include <span>
#include <vector>

#include "common/Thresholds.h"
#include "common/Vec.h"

namespace galm::layers {

/// Three tets in local prism indices (0..5).
using PrismTets = std::array<std::array<int, 4>, 3>;

/// The two templates of Fig. 7.8 (mirror images of each other, not rotations).
enum class PrismTemplate {
  A,  ///< the non-reference quad's diagonal runs p1 -> p2' (ID(p1) < ID(p2))
  B,  ///< the non-reference quad's diagonal runs p2 -> p1' (ID(p2) < ID(p1))
};

/// A prism split: which template, rotated to which reference vertex, and its tets.
struct PrismSplit {
  PrismTemplate kind = PrismTemplate::A;  ///< template of Fig. 7.8
  int reference = 0;                      ///< local base vertex (0..2) with the lowest ID
  PrismTets tets{};                       ///< the three tets, local prism indices
};

/// Diagonal of a boundary layer quad over base edge (a, b) with base vertex IDs idA, idB
/// (7.3): quad-local {0, 2} (a -> b') if idA < idB, else {1, 3} (b -> a'). Throws
/// Error(Internal) if idA == idB.
std::array<int, 2> quadDiagonal(int idA, int idB);

/// Diagonal of the prism's quad on side s (0..2, over base edge s, s+1 mod 3) as local
/// prism indices {bottom node, top node}. Throws Error(Internal) for equal IDs.
std::array<int, 2> prismQuadDiagonal(const std::array<int, 3>& baseIds, int side);

/// The tets of a template with reference vertex 0 (rotate by rotatePrismIndex).
const PrismTets& templateTets(PrismTemplate kind);

/// Local prism index i (0..5) after rotating the base by r: (i + r) mod 3, same level.
int rotatePrismIndex(int i, int r);

/// Splits a boundary layer prism by the vertex-ID rule (7.7): template and reference from
/// the three base vertex IDs (distinct; Error(Internal) otherwise).
PrismSplit splitPrismByTemplate(const std::array<int, 3>& baseIds);

/// The three tets of splitPrismByTemplate(baseIds), local prism indices.
PrismTets splitPrism(const std::array<int, 3>& baseIds);

/// Overload taking all six global vertex IDs (0..2 base, 3..5 top); only the base IDs
/// decide (the thesis' rule uses the IDs of the growth curves' base vertices).
PrismTets splitPrism(const std::array<int, 6>& globalIds);

/// Default largest dihedral angle of a valid prism tet, in degrees (6.2.3). The thesis
/// writes alpha = 2 pi - pi / 30, which no dihedral angle can reach (they are below pi);
/// we read it as pi - pi / 30 = 174 degrees, the same 6-degree margin from a flat tet.
inline constexpr double kDefaultMaxDihedralDeg = kLayerMaxDihedralDeg;

/// Options of the prism validity check.
struct PrismCheckOptions {
  double maxDihedralDeg = kDefaultMaxDihedralDeg;  ///< alpha of 6.2.3, degrees, in (0, 180]
};

/// Validity of one boundary layer prism (6.2.3): all three tets positive by orient3d, and
/// their largest dihedral angle below alpha.
struct PrismCheck {
  std::array<bool, 3> positive{};  ///< orient3d(tet) > 0, per tet
  std::array<double, 3> maxDihedralPerTet{};  ///< largest dihedral angle per tet, degrees
  double maxDihedralDeg = 0;       ///< largest over the three tets, degrees
  int worstTet = -1;               ///< tet holding maxDihedralDeg
  bool valid = false;              ///< all positive and maxDihedralDeg < alpha
};

/// Checks the prism with corner points `points` (local numbering above) split by the ID
/// rule for `baseIds`.
PrismCheck checkPrism(const std::array<Vec3, 6>& points, const std::array<int, 3>& baseIds,
                      const PrismCheckOptions& options = {});

/// Checks the prism split into the given tets (for callers that already hold a split).
PrismCheck checkPrismTets(const std::array<Vec3, 6>& points, const PrismTets& tets,
                          const PrismCheckOptions& options = {});

/// Validity of the stack of prisms on one mesh face use: prism l uses nodes l and l + 1 of
/// the three growth curves; the stack has min(node counts) - 1 prisms (7.7), and all are
/// split by the same template since the base IDs decide.
struct PrismStackCheck {
  std::vector<PrismCheck> layers;  ///< one check per prism, bottom first
  int firstInvalid = -1;           ///< lowest invalid layer, -1 if none
  double maxDihedralDeg = 0;       ///< largest over the stack, degrees
  bool valid = true;               ///< every layer valid (true for an empty stack)
};

/// Checks the stack on a face use whose three growth curves (node 0 = base point) are
/// `curves`, in the face use's order, with base vertex IDs `baseIds`.
PrismStackCheck checkPrismStack(const std::array<std::span<const Vec3>, 3>& curves,
                                const std::array<int, 3>& baseIds,
                                const PrismCheckOptions& options = {});

}  // namespace galm::layers
