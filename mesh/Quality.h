#pragma once
/// \file Quality.h
/// Element measures shared by the modifications, verify() and the quality report.

#include "common/Vec.h"

namespace galm::mesh {

/// Mean-ratio quality of a tet in [0, 1] (1: regular; <= 0: inverted or flat).
double tetQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The six dihedral angles of tet (a, b, c, d) in degrees, in the tet's edge order.
void tetDihedralAngles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       double anglesDeg[6]);

/// The largest of the six dihedral angles of tetDihedralAngles, in degrees (the same value,
/// computed with one arc cosine).
double tetMaxDihedralAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The smallest and largest of a tet's dihedral angles, in degrees.
struct DihedralRange {
  double minDeg = 0;  ///< smallest angle
  double maxDeg = 0;  ///< largest angle
};
/// The smallest and largest of the six angles of tetDihedralAngles, the same values,
/// computed with two arc cosines instead of six (the sliver tests' hot path).
DihedralRange tetDihedralRange(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Aspect ratio of a tet: longest edge over the smallest altitude, scaled so that a
/// regular tet has 1 (infinite for a flat tet).
double tetAspectRatio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Shape quality of a triangle in [0, 1]: 4 sqrt(3) area / sum of squared edges (1:
/// equilateral, 0: degenerate). Triangles have no sign in 3D, so this is never negative.
double triangleQuality(const Vec3& a, const Vec3& b, const Vec3& c);

/// Unit normal of triangle (a, b, c) by the right-hand rule (zero for a degenerate one).
Vec3 triangleNormal(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace galm::mesh
