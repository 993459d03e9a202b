#pragma once
/// \file Predicates.h
/// Robust geometric predicates (Shewchuk's adaptive exact arithmetic, as exported by libtet).
/// Every validity decision in galm (inverted tets, flipped faces) goes through these, never a
/// bare floating-point determinant.
///
/// The floating-point filter is galm's own, inline: Shewchuk's dynamic error bound (bound A,
/// scaled by the permanent of the very points), which holds at any coordinate magnitude.
/// libtet's orient3d() is not used for the filter: TetGen 1.5 puts a static filter in front
/// of it whose bound is set by exactinit()'s bounding box, so with any one box it returns
/// unverified signs for points outside it (with a unit box, 15% of nearly coplanar quads of
/// a part 100 units across came out with the wrong sign).

#include <cmath>

#include "common/Vec.h"

namespace galm {

namespace detail {
/// Shewchuk's error bound A of orient3d, (7 + 56 eps) eps with eps = 2^-53 (half an ulp of
/// 1), as exactinit() computes it.
inline constexpr double kOrient3dErrorBoundA = (7.0 + 56.0 * 0x1p-53) * 0x1p-53;
/// The exact orient3d (Shewchuk's orient3dadapt) where the filter cannot decide; Shewchuk's
/// sign convention, `permanent` the filter's.
double orient3dAdaptive(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double permanent);
}  // namespace detail

/// Sign-exact orientation: > 0 if d lies below the plane through a, b, c seen with a, b, c
/// counter-clockwise from above, i.e. > 0 when tet (a, b, c, d) has positive volume in
/// galm's convention (det[b-a, c-a, d-a] > 0). Returns a value whose sign is exact.
inline double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Shewchuk's orient3d, term for term (so that a decided value is his det): it is positive
  // when d lies below plane abc, which is det[a-d, b-d, c-d] > 0 = -det[b-a, c-a, d-a];
  // negated for galm's convention.
  const double adx = a.x() - d.x(), bdx = b.x() - d.x(), cdx = c.x() - d.x();
  const double ady = a.y() - d.y(), bdy = b.y() - d.y(), cdy = c.y() - d.y();
  const double adz = a.z() - d.z(), bdz = b.z() - d.z(), cdz = c.z() - d.z();
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                           (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                           (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
  const double bound = detail::kOrient3dErrorBoundA * permanent;
  if (det > bound || -det > bound) return -det;
  return -detail::orient3dAdaptive(a, b, c, d, permanent);
}

/// Signed volume of tet (a, b, c, d): det[b-a, c-a, d-a] / 6 (floating point, for measures).
double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace galm
