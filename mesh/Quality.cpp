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

void tetDihedralAngles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       double anglesDeg[6]) {
  const Vec3 p[4] = {a, b, c, d};
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3},
                                       {0, 3, 1, 2}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    const Vec3& o = p[kEdges[i][0]];
    Vec3 axis = p[kEdges[i][1]] - o;
    const double len = axis.norm();
    if (len == 0.0) {
      anglesDeg[i] = 0.0;
      continue;
    }
    axis /= len;
    // The dihedral angle is the angle between the two opposite vertices projected onto the
    // plane normal to the edge.
    Vec3 u = p[kEdges[i][2]] - o, w = p[kEdges[i][3]] - o;
    u -= axis * axis.dot(u);
    w -= axis * axis.dot(w);
    const double nu = u.norm(), nw = w.norm();
    if (nu == 0.0 || nw == 0.0) {
      anglesDeg[i] = 0.0;
      continue;
    }
    const double cosine = std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0);
    anglesDeg[i] = std::acos(cosine) * 180.0 / M_PI;
  }
}

namespace {

// The cosines of tetDihedralAngles' six angles, at once: the smallest and the largest, and
// whether an edge or an opposite vertex was degenerate (tetDihedralAngles gives 0 there).
struct DihedralCosines {
  double smallest = 1.0, largest = -1.0;
  bool degenerate = false;
};

DihedralCosines dihedralCosines(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 p[4] = {a, b, c, d};
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3},
                                       {0, 3, 1, 2}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  DihedralCosines out;
  for (const auto& e : kEdges) {
    const Vec3& o = p[e[0]];
    Vec3 axis = p[e[1]] - o;
    const double len = axis.norm();
    if (len == 0.0) {
      out.degenerate = true;
      continue;
    }
    axis /= len;
    Vec3 u = p[e[2]] - o, w = p[e[3]] - o;
    u -= axis * axis.dot(u);
    w -= axis * axis.dot(w);
    const double nu = u.norm(), nw = w.norm();
    if (nu == 0.0 || nw == 0.0) {
      out.degenerate = true;
      continue;
    }
    const double cosine = std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0);
    out.smallest = std::min(out.smallest, cosine);
    out.largest = std::max(out.largest, cosine);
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
