#pragma once
/// \file SpacingLaws.h
/// Node spacing along growth curves (thesis 5.8): the thickness of every boundary layer from
/// the parameters a user gives for a face use, in any consistent combination, for the
/// geometric (eqs. 5.1-5.3), exponential (eqs. 5.4-5.6, read in its dimensionally sound
/// form; see docs/spacing-laws.md) and adaptive (alpha * local mesh size) laws; and the
/// first-layer height from a target y+ by a flat-plate skin-friction correlation.

#include <optional>
#include <string>
#include <vector>

namespace galm::attrib {

/// How layer thicknesses grow away from the wall.
enum class GrowthLaw {
  Geometric,    ///< t_{i+1} = r t_i (eq. 5.1)
  Exponential,  ///< see docs/spacing-laws.md for the sound reading of eqs. 5.4-5.6
  Adaptive,     ///< geometric, r chosen so that the last layer is alpha * local mesh size
};

/// Name of a law ("geometric", "exponential", "adaptive").
const char* nameOf(GrowthLaw law);

/// The adaptive law's fraction of the local mesh size for the last layer (thesis 5.8).
inline constexpr double kAdaptiveAlpha = 0.5;

/// Largest layer count accepted (a guard against absurd attribute values).
inline constexpr int kMaxLayerCount = 100000;

/// Relative tolerance for redundant parameters (all four given, or a total/ratio given to a
/// law that derives it) and for T == t0 when n = 1.
inline constexpr double kConsistencyTolerance = 1e-6;

/// Eq. 5.3 forwards: T = t0 (r^n - 1) / (r - 1), = n t0 for r = 1 (summed without
/// cancellation near r = 1). Throws Error(Input) for invalid arguments.
double geometricTotal(double first, double ratio, int count);

/// What a user gave for the layers of one face use, evaluated at one point. Any consistent
/// subset: first + ratio + count, first + total + count, first + total + ratio (geometric),
/// first + count (exponential), first + count (adaptive, with the local mesh size).
struct LayerParams {
  std::optional<double> first;  ///< first layer thickness t_0
  std::optional<double> total;  ///< total thickness T
  std::optional<double> ratio;  ///< growth ratio r
  std::optional<double> count;  ///< number of layers n (rounded to the nearest integer)
  GrowthLaw law = GrowthLaw::Geometric;  ///< growth law
};

/// The resolved layers of one growth curve.
struct LayerStack {
  double first = 0;                ///< t_0
  double total = 0;                ///< T = sum of the thicknesses
  double ratio = 1;                ///< r (for exponential: the ratio of the last two layers)
  int count = 0;                   ///< n
  std::vector<double> thickness;   ///< t_0 .. t_{n-1}
  /// Thin-wall stacks (driver/ThinWallLayers.h): the share of the gap to the opposite wall
  /// the stack fills. A limit on such a stack scales every layer alike: the count is the
  /// number of elements through the wall, never dropped. 0: a boundary-layer stack.
  double gapShare = 0;
  /// Heights of the layer tops above the wall: h_k = t_0 + ... + t_k (size n).
  std::vector<double> heights() const;
};

/// Solves eq. 5.3, T = t0 (r^n - 1) / (r - 1), for r >= 1 by Newton's method (r = 1 when
/// T = n t0). Throws Error(Input) if T < n t0 (no ratio >= 1 exists).
double solveGeometricRatio(double first, double total, int count);

/// Solves eq. 5.3 for n given t0, T and r > 1 (rounded to the nearest integer >= 1).
int solveGeometricCount(double first, double total, double ratio);

/// Resolves the parameters into layer thicknesses. `localMeshSize` is the average mesh size
/// at the base vertex (adaptive law only); alpha is the adaptive law's fraction (0.5 in the
/// thesis). Throws Error(Input) with a one-line reason for an inconsistent,
/// insufficient or impossible combination (first > total, count < 1, ratio < 1, ...).
LayerStack resolveLayers(const LayerParams& params, double localMeshSize = 0.0,
                         double alpha = 0.5);

/// First layer height for a target y+ on a flat plate: y = y+ L / (Re sqrt(Cf / 2)) with
/// Cf = 0.026 Re^(-1/7) (White's turbulent flat-plate correlation), Re = U L / nu based on
/// the reference length L.
double firstLayerFromYPlus(double yPlus, double reynolds, double referenceLength);

}  // namespace galm::attrib
