#include "volume/FlatTriangles.h"

#include <algorithm>
#include <cmath>

#include "mesh/Modify.h"

namespace galm::volume {

using mesh::Entity;
using mesh::Topo;

double maxTriangleAngleDeg(const Vec3& a, const Vec3& b, const Vec3& c) {
  // atan2(|u x v|, u.v) stays accurate near 0 and 180 degrees, where acos does not.
  auto angle = [](const Vec3& o, const Vec3& p, const Vec3& q) {
    const Vec3 u = p - o, v = q - o;
    return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
  };
  return std::max({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

namespace {

double maxAngleOf(const mesh::Mesh& m, Entity t) {
  auto v = m.vertices(t);
  return maxTriangleAngleDeg(m.point(v[0]), m.point(v[1]), m.point(v[2]));
}

// The repair state: which triangles may change. Triangles alive at the start and not
// changeable are marked; every triangle the repair creates (new slots or reused slots of
// triangles it deleted) is changeable.
class Repair {
 public:
  Repair(mesh::Mesh& m, const std::vector<Entity>& changeable, const FlatTriangleOptions& o)
      : m_(m), o_(o), fixed_(m.capacity(Topo::Triangle), 0) {
    for (Entity t : m.entities(2))
      if (t.topo == Topo::Triangle) fixed_[t.index] = 1;
    for (Entity t : changeable) fixed_[t.index] = 0;
    modify_.swapRequiresImprovement = false;  // the angle test below decides
  }

  bool changeable(Entity t) const {
    return t.topo == Topo::Triangle && m_.alive(t) &&
           !(t.index < int32_t(fixed_.size()) && fixed_[t.index]) && m_.up(t).empty() &&
           m_.classification(t).dim == 2;
  }

  std::vector<Entity> liveChangeable() const {
    std::vector<Entity> out;
    for (Entity t : m_.entities(2))
      if (changeable(t)) out.push_back(t);
    return out;
  }

  std::vector<Entity> flatAmong(const std::vector<Entity>& ts) const {
    std::vector<Entity> out;
    for (Entity t : ts)
      if (maxAngleOf(m_, t) > o_.maxAngleDeg) out.push_back(t);
    return out;
  }

  // Swaps or splits the edge opposite t's flat corner. Returns 1 for a swap, 2 for a split,
  // 0 if neither was possible or neither lowered the largest angle.
  int repair(Entity t) {
    auto v = m_.vertices(t);
    int k = 0;  // the flat corner
    double best = -1;
    for (int i = 0; i < 3; ++i) {
      const Vec3 &o = m_.point(v[i]), &p = m_.point(v[(i + 1) % 3]), &q = m_.point(v[(i + 2) % 3]);
      const double ang = std::atan2((p - o).cross(q - o).norm(), (p - o).dot(q - o));
      if (ang > best) best = ang, k = i;
    }
    const Entity c = v[k], a = v[(k + 1) % 3], b = v[(k + 2) % 3];
    const Entity e = m_.findEdge(a, b);
    if (!e.valid()) return 0;
    double before = 0;
    for (Entity f : m_.up(e)) {
      if (!changeable(f)) return 0;
      before = std::max(before, maxAngleOf(m_, f));
    }
    if (m_.classification(e).dim == 2 && m_.up(e).size() == 2) {
      const Entity other = m_.up(e)[0] == t ? m_.up(e)[1] : m_.up(e)[0];
      Entity d;
      for (Entity x : m_.vertices(other))
        if (x != a && x != b) d = x;
      const double after =
          std::max(maxTriangleAngleDeg(m_.point(a), m_.point(d), m_.point(c)),
                   maxTriangleAngleDeg(m_.point(d), m_.point(b), m_.point(c)));
      if (after < before && mesh::swapEdge(m_, e, modify_)) return 1;
    }
    if (!o_.closestPoint) return 0;
    // Split at the foot of the flat corner: the corner's angle becomes two near-right ones.
    const Vec3 &pa = m_.point(a), &pb = m_.point(b), &pc = m_.point(c);
    const Vec3 ab = pb - pa;
    const double s = std::clamp((pc - pa).dot(ab) / ab.squaredNorm(), 0.1, 0.9);
    const Vec3 foot = pa + s * ab;
    Vec3 x;
    Vec2 param;
    if (!o_.closestPoint(m_.classification(e), foot, x, param)) return 0;
    if ((x - foot).norm() > 0.5 * ab.norm()) return 0;  // a projection gone astray
    double after = 0;
    for (Entity f : m_.up(e)) {
      Entity o;
      for (Entity y : m_.vertices(f))
        if (y != a && y != b) o = y;
      after = std::max({after, maxTriangleAngleDeg(pa, x, m_.point(o)),
                        maxTriangleAngleDeg(x, pb, m_.point(o))});
    }
    if (after >= before) return 0;
    return mesh::splitEdge(m_, e, x, param, modify_) ? 2 : 0;
  }

 private:
  mesh::Mesh& m_;
  const FlatTriangleOptions& o_;
  std::vector<char> fixed_;
  mesh::ModifyOptions modify_;
};

}  // namespace

FlatTriangleStats repairFlatTriangles(mesh::Mesh& m, std::vector<Entity>& changeable,
                                      const FlatTriangleOptions& options) {
  FlatTriangleStats stats;
  if (options.maxAngleDeg <= 0) return stats;
  Repair repair(m, changeable, options);
  std::vector<Entity> flat = repair.flatAmong(changeable);
  stats.flat = int(flat.size());
  bool changed = false;
  for (int pass = 0; pass < options.passes && !flat.empty(); ++pass) {
    int made = 0;
    for (Entity t : flat) {
      if (!repair.changeable(t) || maxAngleOf(m, t) <= options.maxAngleDeg) continue;
      const int r = repair.repair(t);
      stats.swaps += r == 1;
      stats.splits += r == 2;
      made += r != 0;
    }
    if (made == 0) break;
    changed = true;
    flat = repair.flatAmong(repair.liveChangeable());
  }
  stats.left = int(flat.size());
  if (changed) changeable = repair.liveChangeable();
  return stats;
}

}  // namespace galm::volume
