#include "layers/LayerProximity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "common/Parallel.h"
#include "common/Thresholds.h"

namespace galm::layers {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using Triangles = std::vector<Triangle>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 toCgal(const Vec3& p) { return K::Point_3(p.x(), p.y(), p.z()); }

}  // namespace

std::vector<double> distancesToWalls(const mesh::Mesh& m, const std::vector<WallRay>& rays) {
  // The walls: the model faces' triangles that are not degenerate, in index order, found
  // and copied in parallel.
  const std::vector<mesh::Entity> all = m.entities(2);
  auto cgalTriangle = [&m](mesh::Entity t) {
    const auto v = m.vertices(t);
    return Triangle(toCgal(m.point(v[0])), toCgal(m.point(v[1])), toCgal(m.point(v[2])));
  };
  const std::vector<size_t> walls = parallelSelect<size_t>(all.size(), 4096, [&](size_t i) {
    return m.classification(all[i]).dim == 2 && !cgalTriangle(all[i]).is_degenerate();
  });
  Triangles triangles(walls.size());
  std::vector<std::array<mesh::Entity, 3>> corners(walls.size());
  std::vector<std::pair<Vec3, Vec3>> planes(walls.size());  // by triangle: a corner and the unit normal
  parallelFor(walls.size(), 4096, [&](size_t k) {
    const mesh::Entity t = all[walls[k]];
    const auto v = m.vertices(t);
    triangles[k] = cgalTriangle(t);
    corners[k] = {v[0], v[1], v[2]};
    const Vec3 &a = m.point(v[0]), &b = m.point(v[1]), &c = m.point(v[2]);
    planes[k] = {a, (b - a).cross(c - a).normalized()};
  });
  std::vector<double> out(rays.size(), std::numeric_limits<double>::infinity());
  if (triangles.empty()) return out;
  Tree tree(triangles.begin(), triangles.end());
  const auto box = tree.bbox();
  const double reach = std::max(std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                          CGAL::square(box.zmax() - box.zmin())),
                                std::numeric_limits<double>::min());
  // The tree is built now, before the rays run at once: CGAL builds it lazily on the first
  // query otherwise, which concurrent queries must not race to do.
  tree.build();
  parallelFor(rays.size(), 512, [&](size_t i) {
    const WallRay& r = rays[i];
    // The ray starts a little off the wall (one from a model edge or corner runs in the
    // plane of the faces there, which must not count as hit at distance 0).
    const Vec3 start = r.origin + r.offset * r.direction;
    // The ray's vector as long as the walls' box: a unit vector would put CGAL's second
    // point one model unit away, rounded differently at every scale of the model.
    const Vec3 reachVector = reach * r.direction;
    const K::Ray_3 ray(toCgal(start), K::Vector_3(reachVector.x(), reachVector.y(), reachVector.z()));
    // The base vertex's own triangles touch the ray at its origin, and a triangle in the
    // ray's plane runs along it: neither is a wall across. In the plane means up to
    // round-off (kRoundOffRelative of the walls' box, at both ends of the ray): a ray grown
    // along a symmetry plane lies in it only up to the round-off of its direction and of
    // the plane's nodes, which differs with the part's units, and would otherwise graze the
    // plane's next triangle at a distance of zero.
    const Vec3 ahead = start + reachVector;
    const double inPlane = kRoundOffRelative * reach;
    auto skip = [&](Triangles::const_iterator id) {
      const size_t k = size_t(id - triangles.cbegin());
      const auto& c = corners[k];
      if (c[0] == r.base || c[1] == r.base || c[2] == r.base) return true;
      const Vec3& a = planes[k].first;
      const Vec3& n = planes[k].second;
      return std::abs(n.dot(start - a)) <= inPlane && std::abs(n.dot(ahead - a)) <= inPlane;
    };
    const auto hit = tree.first_intersection(ray, skip);
    if (!hit) return;
    double d = std::numeric_limits<double>::infinity();
    if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first))
      d = std::sqrt(CGAL::to_double(CGAL::squared_distance(*p, ray.source())));
    else if (const K::Segment_3* s = boost::get<K::Segment_3>(&hit->first))
      d = std::sqrt(std::min(CGAL::to_double(CGAL::squared_distance(s->source(), ray.source())),
                             CGAL::to_double(CGAL::squared_distance(s->target(), ray.source()))));
    out[i] = d + r.offset;
  });
  return out;
}

double proximityLimit(double gap, double meshSize, const ProximityOptions& o) {
  if (!std::isfinite(gap)) return std::numeric_limits<double>::infinity();
  double limit = std::numeric_limits<double>::infinity();
  if (o.gapFraction > 0) limit = o.gapFraction * gap;
  // Both walls may grow into the gap: each keeps to half of what leaves the fill its gap
  // (a quarter of the mesh size, or a third of a gap narrower than that).
  if (o.minFillGap > 0) {
    const double fill = o.minFillShare > 0 ? std::min(o.minFillGap * meshSize, o.minFillShare * gap)
                                           : o.minFillGap * meshSize;
    limit = std::min(limit, 0.5 * (gap - fill));
  }
  return std::max(0.0, limit);
}

int limitByProximity(const mesh::Mesh& m, std::vector<GrowthCurve>& curves,
                     const std::vector<Vec3>& direction, const ProximityOptions& o) {
  const bool ruleOff = o.gapFraction <= 0 && o.minFillGap <= 0;
  std::vector<WallRay> rays;
  std::vector<int> which;
  for (size_t c = 0; c < curves.size(); ++c)
    if (curves[c].layerCount() > 0 && (!ruleOff || curves[c].layers.gapShare > 0)) {
      rays.push_back(WallRay{curves[c].base, curves[c].nodes[0], direction[c],
                             1e-3 * curves[c].layers.first});
      which.push_back(int(c));
    }
  const std::vector<double> gaps = distancesToWalls(m, rays);
  // Each curve on its own (in parallel): its limit from its gap and its base's mesh size.
  std::vector<char> thinnedHere(which.size(), 0);
  parallelFor(which.size(), 1024, [&](size_t i) {
    GrowthCurve& curve = curves[size_t(which[i])];
    // The local mesh size: the mean length of the surface edges at the base vertex.
    double sum = 0;
    int n = 0;
    for (mesh::Entity e : m.up(curve.base))
      if (m.classification(e).dim < 3)
        sum += (m.point(m.down(e, 0)) - m.point(m.down(e, 1))).norm(), ++n;
    // A thin wall's stack fills its share of the gap (both walls grow, the fill keeps the
    // middle); a boundary-layer stack keeps to the rule.
    const double limit = curve.layers.gapShare > 0 && std::isfinite(gaps[i])
                             ? curve.layers.gapShare * gaps[i]
                             : proximityLimit(gaps[i], n > 0 ? sum / n : 0.0, o);
    if (curve.layers.total <= limit) return;
    thinGrowthCurve(curve, limit);
    thinnedHere[i] = 1;
  });
  return int(std::count(thinnedHere.begin(), thinnedHere.end(), 1));
}

double convergenceHeight(const Vec3& a, const Vec3& da, const Vec3& b, const Vec3& db) {
  const Vec3 ab = b - a;
  const double length = ab.norm();
  if (!(length > 0)) return std::numeric_limits<double>::infinity();
  // The distance along ab shrinks by (db - da) . ab / |ab| per unit of height.
  const double closing = -(db - da).dot(ab) / length;
  if (!(closing > 1e-12)) return std::numeric_limits<double>::infinity();
  return length / closing;
}

int limitByConvergence(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                       const std::vector<Vec3>& direction, const ProximityOptions& o) {
  if (o.convergenceFraction <= 0) return 0;
  // Limits from the unchanged curves first, so that the order of the curves does not matter.
  std::vector<double> limit(curves.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < curves.size(); ++i)
    for (int j : topo.adjacent[i])
      limit[i] = std::min(limit[i], o.convergenceFraction *
                                        convergenceHeight(curves[i].nodes.front(), direction[i],
                                                          curves[j].nodes.front(), direction[j]));
  int thinned = 0;
  for (size_t i = 0; i < curves.size(); ++i) {
    GrowthCurve& curve = curves[i];
    if (curve.layerCount() == 0 || !(curve.isInterior() || curve.isBoundary()) ||
        curveHeight(curve) <= limit[i])
      continue;
    thinGrowthCurve(curve, limit[i]);
    ++thinned;
  }
  return thinned;
}

}  // namespace galm::layers
