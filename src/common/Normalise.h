#pragma once
/// \file Normalise.h
/// The power-of-two scaling under which galm hands geometry to Gmsh and TetGen (by default:
/// SurfaceOptions and VolumeOptions::scaleInvariant, `--no-scale-invariant`). Both hold
/// absolute constants, so that the same part drawn in millimetres and in metres would get
/// different meshes; they are given a copy scaled into one canonical range instead, and
/// what they return is scaled back. A power of two keeps both scalings exact in floating
/// point, so a part and its copy scaled by any power of two get the same canonical copy, and
/// meshes that are the same up to the scale.

#include <cmath>

namespace galm {

/// The canonical copy's bounding-box diagonal lies in [2^(k-1), 2^k) for this k: [64, 128),
/// the size of a typical part drawn in millimetres (galm's samples among them), which then
/// meshes exactly as without the scaling. Any octave gives invariance; which one changes the
/// meshes of every part of another size (README, *Units*).
inline constexpr int kNormalisedDiagonalExponent = 7;

/// The power of two that brings a bounding-box diagonal `diagonal` into the canonical range
/// (kNormalisedDiagonalExponent); 1 for a diagonal that is zero or not finite.
inline double normalisingFactor(double diagonal) {
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return 1.0;
  int exponent = 0;
  std::frexp(diagonal, &exponent);  // diagonal = m * 2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, kNormalisedDiagonalExponent - exponent);
}

}  // namespace galm
