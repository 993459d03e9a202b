#pragma once
/// \file Predicates.h
/// Robust geometric predicates (Shewchuk's adaptive exact arithmetic, as exported by libtet).
/// Every validity decision in galm (inverted tets, flipped faces) goes through these, never a
/// bare floating-point determinant.

#include "common/Vec.h"

namespace galm {

/// Sign-exact orientation: > 0 if d lies below the plane through a, b, c seen with a, b, c
/// counter-clockwise from above, i.e. > 0 when tet (a, b, c, d) has positive volume in
/// galm's convention (det[b-a, c-a, d-a] > 0). Returns a value whose sign is exact.
double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Signed volume of tet (a, b, c, d): det[b-a, c-a, d-a] / 6 (floating point, for measures).
double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace galm
