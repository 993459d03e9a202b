#pragma once
/// \file GrowthCurveRepair.h
/// Validity repair of straight interior growth curves (thesis ch. 6): crossover of growth
/// curves (Fig. 6.2) leaves boundary layer prisms invalid (6.2.3), and is corrected by
/// smoothing (6.3.1), then shrinking (6.4.1), then pruning (6.5), in that order.
///
/// The module works on an abstract description so that it is independent of how the
/// growth curves were made: the curves, the curve triangles (mesh face uses carrying
/// prisms, and blend triangles) as triples of curve indices, and per curve the unit normals
/// of the face uses it must stay visible from. The column of a triangle (c0, c1, c2) has
/// one cell per layer of its tallest curve, split by LayerCells.h (prisms, transitions and
/// blends by one rule, curve indices as the IDs of 7.7); "prism" below means such a cell.
///
/// Readings of the thesis (see also the comments at each option):
///  - Adjacent growth curves (6.1, Def. 6.2 case 2) are the curves sharing a layered
///    triangle, i.e. a boundary layer prism; derived from the triangles.
///  - The Laplacian weights of 6.3.1 are |e|, the length of the mesh edge between the two
///    base vertices, as written (longer edges weigh more; the thesis' formula, not the more
///    usual inverse weights).
///  - gamma of Fig. 6.7: T2 = T1 + L_e tan(theta), so gamma = 1 + L_e tan(theta_max) / T1
///    with T1 the lower (shrunk) curve's total height and L_e the RMS length of the edges at
///    its base vertex (the thesis' "approximate value ... at the vertex"); theta_max = pi/4.
///  - "75% per pass": each attempt scales the curve to 0.75^a of its height, a = 1..15.
///  - Interior (straight) curves are smoothed and shrunk. A boundary curve on a face is
///    smoothed by its neighbours on that face alone (6.3.2), damped by its own direction;
///    the growth stage puts its nodes back onto the curved face. Boundary curves are not
///    shrunk (6.4.2 would re-grow them along the face; pruning keeps their first height),
///    nor are curves along model edges smoothed. All curves can be pruned.

#include <array>
#include <vector>

#include "common/Vec.h"
#include "layers/GrowthCurve.h"
#include "layers/PrismTemplates.h"

namespace galm::layers {

/// The layered triangles over a set of growth curves and the curves' adjacency (6.1).
struct LayeredTriangles {
  std::vector<std::array<int, 3>> triangles;   ///< curve indices, one triple per face use
  std::vector<std::vector<Vec3>> faceNormals;  ///< per curve: unit normals it must see
  std::vector<std::vector<int>> adjacent;      ///< per curve: A(C), sorted, derived
  std::vector<std::vector<int>> trianglesOf;   ///< per curve: triangles using it, derived
};

/// Builds the description: checks the indices (in range, distinct within a triangle) and
/// derives adjacency and the triangle lists. `faceNormals` may be empty (no visibility
/// constraint) or must have one entry per curve. Throws Error(Internal) otherwise.
LayeredTriangles makeLayeredTriangles(int curveCount, std::vector<std::array<int, 3>> triangles,
                                      std::vector<std::vector<Vec3>> faceNormals = {});

/// One boundary layer prism: layer `layer` of triangle `triangle`.
struct PrismRef {
  int triangle = -1;  ///< index into LayeredTriangles::triangles
  int layer = -1;     ///< 0 = the prism on the base face
  auto operator<=>(const PrismRef&) const = default;
};

/// The six corner points of a cell (bottom node `layer`, top node `layer + 1`, clamped to
/// each curve's top node).
std::array<Vec3, 6> prismPoints(const std::vector<GrowthCurve>& curves,
                                const std::array<int, 3>& triangle, int layer);

/// Number of cells a triangle carries: the largest layer count of its curves (cellCount).
int prismCount(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle);

/// Every invalid prism by checkPrism (6.2.3), ordered by triangle then layer.
std::vector<PrismRef> invalidPrisms(const std::vector<GrowthCurve>& curves,
                                    const LayeredTriangles& topo,
                                    const PrismCheckOptions& prism = {});

/// Total height T of a curve: distance from the base to the top node (0 without layers).
double curveHeight(const GrowthCurve& curve);

/// RMS length of the edges from a curve's base to its adjacent curves' bases (L_e of
/// Fig. 6.7, approximated at the vertex as the thesis does); 0 without neighbours.
double rmsEdgeLength(const std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                     int curve);

/// Largest height a neighbour of `curve` may keep: gamma * T1 = T1 + L_e tan(theta_max).
double gradationBound(const std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                      int curve, double maxAngleDeg);

// ---------------------------------------------------------------------------------------
// Smoothing (6.3.1)

/// Options of the weighted Laplacian smoothing.
struct SmoothingOptions {
  int passes = 10;             ///< number of passes ("typically 10 passes", 6.3.1)
  double minVisibility = 1e-2; ///< a new direction needs min_i d . n_i > this (step 4)
  /// Smooth only the curves of invalid prisms and `rings` rings of their neighbours, so
  /// that a valid mesh is never touched (the thesis smooths every curve of a face).
  bool onlyNearInvalid = true;
  int rings = 2;               ///< neighbour rings around invalid prisms (onlyNearInvalid)
  /// Undo the whole smoothing if it did not lower the number of invalid prisms (ours: the
  /// thesis keeps it unconditionally, which can distort a mesh without fixing anything).
  bool keepOnlyIfImproved = true;
};

/// What smoothing did.
struct SmoothingStats {
  int smoothedCurves = 0;  ///< curves whose direction changed (and was kept)
  int passesRun = 0;       ///< passes that were carried out
  int invalidBefore = 0;   ///< invalid prisms before
  int invalidAfter = 0;    ///< invalid prisms after
  bool reverted = false;   ///< undone by keepOnlyIfImproved
};

/// Weighted Laplacian smoothing of the growth directions (6.3.1), Jacobi-style per pass:
/// v_ave = sum |e| v_k / sum |e| over the adjacent curves (v = base-to-top span), kept only
/// if visible from all the curve's face uses; the nodes are re-placed along the new
/// direction at their old distances from the base (the rotation of step 5).
SmoothingStats smoothGrowthCurves(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                                  const SmoothingOptions& options = {},
                                  const PrismCheckOptions& prism = {});

// ---------------------------------------------------------------------------------------
// Shrinking (6.4.1)

/// Options of shrinking.
struct ShrinkOptions {
  double factor = 0.75;  ///< height kept per attempt: attempt a scales to factor^a (6.4.1)
  int attempts = 15;     ///< attempts per curve subset ("a total of 15 attempts")
  int passes = 5;        ///< passes over the invalid prisms ("typically 5"), stop early
                         ///< when a pass fixes nothing
  /// No layer may become thinner than this (absolute; the thesis takes 10 times the
  /// isotropic mesher's intersection tolerance). Callers should set it from the model size.
  double minLayerThickness = 1e-8;
  double minTotalHeight = 0.0;        ///< no curve may become lower than this (absolute)
  double maxGradationAngleDeg = 45.0; ///< theta_max of Fig. 6.7 (pi/4 in the thesis)
  /// Lower a curve by thinning its upper layers (thinGrowthCurve: the first height kept
  /// while the count fits, then fewer layers) rather than scaling every layer (6.4.1).
  bool thinUpperLayers = false;
  /// Validity shrinking (shrinkGrowthCurves) first tries to lower each subset by thinning
  /// its upper layers, keeping the first height and the count, and scales every layer
  /// (6.4.1) only where that cannot make the stack valid: the first layer height is what
  /// CFD users ask to keep.
  bool keepFirstLayer = true;
};

/// What shrinking did.
struct ShrinkStats {
  int shrunkCurves = 0;    ///< distinct curves made lower (including by gradation)
  int gradedCurves = 0;    ///< of those, curves lowered only by the neighbour gradation
  int fixedTriangles = 0;  ///< triangles whose prism stack was made valid
  int passesRun = 0;       ///< passes carried out
  int invalidBefore = 0;   ///< invalid prisms before
  int invalidAfter = 0;    ///< invalid prisms after
};

/// Shrinks the interior curves of every triangle holding an invalid prism (6.4.1): each
/// curve alone, then each pair, then all three, scaled to factor^a of their height for
/// a = 1..attempts, each followed by the recursive neighbour gradation (heights of adjacent
/// curves within gradationBound). A change is kept only if the triangle's whole stack
/// becomes valid and no prism that was valid becomes invalid; otherwise every curve it
/// touched is restored. Layer counts are never changed.
ShrinkStats shrinkGrowthCurves(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                               const ShrinkOptions& options = {},
                               const PrismCheckOptions& prism = {});

/// Lowers each seed curve once by `factor` (not below the minimum heights), then grades
/// its neighbours recursively as shrinking does (Fig. 6.7). Returns the number of curves
/// lowered. For repairs driven by something other than an invalid prism (collisions, 8.1).
int shrinkWithGradation(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                        const std::vector<int>& seeds, const ShrinkOptions& options = {});

// ---------------------------------------------------------------------------------------
// Pruning (6.5)

/// Options of pruning.
struct PruneOptions {
  /// Largest difference in layer counts allowed between a pruned curve and its adjacent
  /// curves ("allowed to differ by only one node", 6.5).
  int maxLevelDifference = 1;
  /// Besides that, a neighbour keeps every layer whose top lies under the pruned curve's
  /// top plus tan(maxSlopeDeg) times their distance (0: the thesis' rule alone). One layer
  /// per ring spreads a pruned corner over as many rings as there are layers; a slope in
  /// height confines the taper to where the transition cells would be steep.
  double maxSlopeDeg = 0.0;
  /// Per curve, whether the slope may let it keep more layers (null: all may). The layer
  /// stage allows it only where a curve kept its requested total: in a gap too narrow for
  /// the stack, a jump of many levels leaves the volume fill steep fans of slivers.
  const std::vector<char>* slopeAllowed = nullptr;
};

/// What pruning did.
struct PruneStats {
  int prunedCurves = 0;    ///< distinct curves that lost layers
  int removedLayers = 0;   ///< layers removed in all
  int zeroLayerCurves = 0; ///< curves left without layers
  int invalidBefore = 0;   ///< invalid prisms before
  int invalidAfter = 0;    ///< invalid prisms after (always 0)
};

/// Keeps the first `layers` layers of a curve (nodes, classification, layer stack).
void truncateGrowthCurve(GrowthCurve& curve, int layers);

/// Prunes top down (6.5): while a prism is invalid, the three curves of its triangle are cut
/// below it (keeping only the valid layers under the lowest invalid one), then adjacent
/// curves are cut recursively to at most maxLevelDifference layers more than a pruned
/// neighbour (or as the slope allows, PruneOptions). Ends with no invalid prism (a curve
/// may be left with zero layers).
PruneStats pruneGrowthCurves(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                             const PruneOptions& options = {},
                             const PrismCheckOptions& prism = {});

/// Pruning after the caller has cut the curves `cut` (the collision repair): the neighbour
/// rule is applied from them, then only the triangles of curves that changed are checked
/// and pruned as pruneGrowthCurves does (the others' prisms were valid and still are).
PruneStats pruneAround(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                       const std::vector<int>& cut, const PruneOptions& options = {},
                       const PrismCheckOptions& prism = {});

// ---------------------------------------------------------------------------------------
// Driver

/// Options of the whole repair; each step can be switched off.
struct RepairOptions {
  bool smooth = true;            ///< run smoothing (6.3)
  bool shrink = true;            ///< run shrinking (6.4)
  bool prune = true;             ///< run pruning (6.5)
  SmoothingOptions smoothing;    ///< see SmoothingOptions
  ShrinkOptions shrinking;       ///< see ShrinkOptions
  PruneOptions pruning;          ///< see PruneOptions
  PrismCheckOptions prism;       ///< validity of a prism (6.2.3)
};

/// What the repair did.
struct RepairStats {
  int invalidBefore = 0;          ///< invalid prisms at the start
  int invalidAfterSmoothing = 0;  ///< after smoothing
  int invalidAfterShrinking = 0;  ///< after shrinking
  int remainingInvalid = 0;       ///< at the end: 0 whenever pruning ran
  int smoothedCurves = 0;         ///< SmoothingStats::smoothedCurves
  int shrunkCurves = 0;           ///< ShrinkStats::shrunkCurves
  int gradedCurves = 0;           ///< ShrinkStats::gradedCurves
  int prunedCurves = 0;           ///< PruneStats::prunedCurves
  int removedLayers = 0;          ///< PruneStats::removedLayers
  int zeroLayerCurves = 0;        ///< curves without layers at the end
};

/// Smoothing, then shrinking, then pruning (ch. 6), each only while prisms are invalid: a
/// valid input is returned untouched.
RepairStats repairGrowthCurves(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                               const RepairOptions& options = {});

}  // namespace galm::layers
