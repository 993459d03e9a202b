#include "mesh/Quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/Predicates.h"

namespace galm::mesh {

double tetQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // The sign comes from the exact predicate so that "quality <= 0" and "invalid" agree.
  const double sign = orient3d(a, b, c, d);
  if (sign == 0.0) return 0.0;
  const double volume = std::abs(tetVolume(a, b, c, d));
  const double sumSq = (b - a).squaredNorm() + (c - a).squaredNorm() + (d - a).squaredNorm() +
                       (c - b).squaredNorm() + (d - b).squaredNorm() + (d - c).squaredNorm();
  if (sumSq <= 0.0) return 0.0;
  // Mean ratio 12 (3V)^(2/3) / sum(l^2): exactly 1 for the regular tet.
  const double q = 12.0 * std::cbrt(9.0 * volume * volume) / sumSq;
  return sign > 0.0 ? q : -q;
}

namespace {

// The six edges in tetDihedralAngles' order, each with the two faces on it (by the vertex
// opposite each face).
constexpr int kEdgeFaces[6][2] = {{2, 3}, {0, 3}, {1, 3}, {1, 2}, {0, 2}, {0, 1}};

// The cosines of a tet's six dihedral angles, in its edge order, from its faces' normals:
// the angle at an edge is pi minus the angle between the normals of its two faces, all
// oriented the same way round (all outward for a positive tet, all inward for a negative
// one, which gives the same cosines). `degenerate[i]`: a face on edge i has no normal (an
// edge of zero length or three vertices on a line), its cosine then 1 (angle 0). Four cross
// products and four square roots, where projecting onto each edge's normal plane takes 18.
struct FaceNormalCosines {
  double cosine[6];
  bool degenerate[6];
};

FaceNormalCosines faceNormalCosines(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Face k is opposite vertex k, its vertices in the tet's boundary orientation.
  const Vec3 n[4] = {(c - b).cross(d - b), (d - a).cross(c - a), (b - a).cross(d - a), (c - a).cross(b - a)};
  double inverse[4];
  for (int k = 0; k < 4; ++k) {
    const double len = n[k].norm();
    inverse[k] = len > 0.0 ? 1.0 / len : 0.0;
  }
  FaceNormalCosines out;
  for (int i = 0; i < 6; ++i) {
    const int k = kEdgeFaces[i][0], l = kEdgeFaces[i][1];
    out.degenerate[i] = inverse[k] == 0.0 || inverse[l] == 0.0;
    out.cosine[i] = out.degenerate[i] ? 1.0 : std::clamp(-n[k].dot(n[l]) * inverse[k] * inverse[l], -1.0, 1.0);
  }
  return out;
}

}  // namespace

void tetDihedralAngles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       double anglesDeg[6]) {
  const FaceNormalCosines k = faceNormalCosines(a, b, c, d);
  for (int i = 0; i < 6; ++i) anglesDeg[i] = k.degenerate[i] ? 0.0 : std::acos(k.cosine[i]) * 180.0 / M_PI;
}

namespace {

// The cosines of tetDihedralAngles' six angles, at once: the smallest and the largest, and
// whether an edge or an opposite vertex was degenerate (tetDihedralAngles gives 0 there).
struct DihedralCosines {
  double smallest = 1.0, largest = -1.0;
  bool degenerate = false;
};

DihedralCosines dihedralCosines(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const FaceNormalCosines k = faceNormalCosines(a, b, c, d);
  DihedralCosines out;
  for (int i = 0; i < 6; ++i) {
    if (k.degenerate[i]) {
      out.degenerate = true;
      continue;
    }
    out.smallest = std::min(out.smallest, k.cosine[i]);
    out.largest = std::max(out.largest, k.cosine[i]);
  }
  return out;
}

}  // namespace

double tetMaxDihedralAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // The largest angle has the smallest cosine (arc cosine decreases, so this is exactly
  // the largest of tetDihedralAngles' values).
  return std::acos(dihedralCosines(a, b, c, d).smallest) * 180.0 / M_PI;
}

DihedralRange tetDihedralRange(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const DihedralCosines k = dihedralCosines(a, b, c, d);
  return {k.degenerate ? 0.0 : std::acos(k.largest) * 180.0 / M_PI,
          std::acos(k.smallest) * 180.0 / M_PI};
}

double tetAspectRatio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double volume = std::abs(tetVolume(a, b, c, d));
  if (volume == 0.0) return std::numeric_limits<double>::infinity();
  const double longest =
      std::sqrt(std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (d - a).squaredNorm(),
                          (c - b).squaredNorm(), (d - b).squaredNorm(), (d - c).squaredNorm()}));
  const double maxArea =
      0.5 * std::max({(c - a).cross(b - a).norm(), (b - a).cross(d - a).norm(),
                      (c - b).cross(d - b).norm(), (a - c).cross(d - c).norm()});
  // Smallest altitude is 3V / largest face area; the regular tet has longest/altitude =
  // sqrt(3/2), hence the scale.
  return longest * maxArea / (3.0 * volume) * std::sqrt(2.0 / 3.0);
}

double triangleQuality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double sumSq = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (sumSq <= 0.0) return 0.0;
  return 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / sumSq;
}

Vec3 triangleNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len == 0.0) return Vec3::Zero();
  return n / len;
}

}  // namespace galm::mesh
