#pragma once
/// \file Normalise.h
/// The canonical frame in which galm hands geometry to Gmsh and TetGen (by default:
/// SurfaceOptions and VolumeOptions::scaleInvariant, `--no-scale-invariant`). Both hold
/// absolute constants, so that the same part drawn in millimetres and in metres would get
/// different meshes; they are given a copy scaled to one canonical size instead, and what
/// they return is scaled back.
///
/// Scaling alone makes the copies of a part and of the part in other units equal only up to
/// round-off (1e-3 is not a binary fraction, and OCCT rebuilds a scaled B-spline's
/// coefficients), and the meshers' discrete choices (which point to insert next, which of
/// two cocircular diagonals to take) flip on round-off. So every real of the canonical copy
/// is rounded as well, to kCanonicalBits significant bits: two copies a few units in the
/// last place apart round to the same bits, except for a value within those few units of a
/// rounding boundary (a chance of about 2^-20 per value), and Gmsh and TetGen then see the
/// same input, bit for bit.

#include <cmath>

namespace galm {

/// The canonical copy's bounding-box diagonal: about that of a typical part drawn in
/// millimetres (galm's samples among them). Only a factor that maps every diagonal to the
/// same value makes the copies of a part in millimetres and in metres equal (the products of
/// powers of 2 and 10 are dense in the reals, so no discrete set of canonical sizes can).
inline constexpr double kNormalisedDiagonal = 100.0;

/// The factor that brings a bounding-box diagonal `diagonal` to kNormalisedDiagonal; 1 for
/// a diagonal that is zero or not finite.
inline double normalisingFactor(double diagonal) {
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return 1.0;
  return kNormalisedDiagonal / diagonal;
}

/// Significant bits kept of the reals of the canonical copy (2^-32 = 2.3e-10 relative):
/// far below any CAD tolerance (1e-7 of a 100 mm part is 1e-9 of it), and far above the
/// round-off between two scalings of one part (a few times 2^-52).
inline constexpr int kCanonicalBits = 32;

/// `v` rounded to kCanonicalBits significant bits (to nearest, ties to even); a value under
/// kNormalisedDiagonal * 2^-(kCanonicalBits + 8) in magnitude, where round-off of a zero
/// lands (a residue of a sum that cancels), becomes 0.
inline double canonicalReal(double v) {
  if (!std::isfinite(v)) return v;
  if (std::abs(v) < std::ldexp(kNormalisedDiagonal, -(kCanonicalBits + 8))) return 0.0;
  int exponent = 0;
  const double mantissa = std::frexp(v, &exponent);  // v = mantissa * 2^exponent
  return std::ldexp(std::nearbyint(std::ldexp(mantissa, kCanonicalBits)), exponent - kCanonicalBits);
}

/// 0 for a zero of either sign, else `v`: the sign of a zero that rounding made is round-off
/// (-1e-20 and 1e-20 both round to a zero), and a -0 would reach the meshers as other bits.
inline double unsignedZero(double v) { return v == 0 ? 0.0 : v; }

/// The step of the canonical frame's grid of coordinates: kNormalisedDiagonal *
/// 2^-kCanonicalBits times pi/4. Not a power of two: the canonical copy's coordinates have
/// kCanonicalBits significant bits, so that on a dyadic grid finer than their last bit
/// (those under 16 in magnitude) one in eight would lie exactly halfway between two grid
/// points, where the round-off between two scalings of a part would pick the side.
inline const double kCanonicalGridStep = std::ldexp(kNormalisedDiagonal, -kCanonicalBits) * 0.78539816339744831;

/// A coordinate of the canonical frame rounded to the grid of kCanonicalGridStep: an absolute
/// grid, because a coordinate near 0 that a sum made (a layer node's) carries the round-off
/// of the sum's terms, not of its own size. The grid points are the products of integers and
/// the step, computed the same way whatever the coordinate's round-off.
inline double canonicalCoordinate(double v) {
  if (!std::isfinite(v)) return v;
  return unsignedZero(std::nearbyint(v / kCanonicalGridStep) * kCanonicalGridStep);
}

}  // namespace galm
