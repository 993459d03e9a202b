#include "layers/FaceRetriangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "common/Check.h"
#include "common/Predicates.h"
#include "layers/BoundaryCurves.h"
#include "layers/RetriangulatedSurface.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

EntityId classificationOfKey(const mesh::Mesh& m, const std::vector<GrowthCurve>& curves,
                             const NodeKey& k) {
  if (k.curve < 0) return m.classification(Entity{Topo::Vertex, k.level});
  return curves[size_t(k.curve)].classification[size_t(k.level)];
}

Vec3 pointOfKey(const mesh::Mesh& m, const std::vector<GrowthCurve>& curves, const NodeKey& k) {
  if (k.curve < 0) return m.point(Entity{Topo::Vertex, k.level});
  return curves[size_t(k.curve)].nodes[size_t(k.level)];
}

Vec3 faceNormalAt(const model::Model& model, int face, const Vec3& p) {
  const model::ClosestPoint c = model.closestPointOnFace(face, p);
  return model.normal(FaceUse{face, +1}, c.param);
}

// ---- 2D geometry in the chart -----------------------------------------------------------

using P2 = Vec2;

double cross2(const P2& a, const P2& b, const P2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Inside or on triangle abc (counter-clockwise).
bool inTriangle(const P2& p, const std::array<P2, 3>& t) {
  return cross2(t[0], t[1], p) >= 0 && cross2(t[1], t[2], p) >= 0 && cross2(t[2], t[0], p) >= 0;
}

double pointSegmentDistance(const P2& p, const P2& a, const P2& b) {
  const P2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segmentsCross(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d);
  const double d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

// Distance between two counter-clockwise triangles (0 where they overlap or touch).
double triangleDistance(const std::array<P2, 3>& s, const std::array<P2, 3>& t) {
  for (int i = 0; i < 3; ++i)
    if (inTriangle(s[i], t) || inTriangle(t[i], s)) return 0;
  double d = INFINITY;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (segmentsCross(s[i], s[(i + 1) % 3], t[j], t[(j + 1) % 3])) return 0;
      d = std::min({d, pointSegmentDistance(s[i], t[j], t[(j + 1) % 3]),
                    pointSegmentDistance(t[j], s[i], s[(i + 1) % 3])});
    }
  return d;
}

double area2(const std::array<P2, 3>& t) { return 0.5 * cross2(t[0], t[1], t[2]); }

// An R-tree of 2D triangles by their boxes.
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using RPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using RBox = bg::model::box<RPoint>;
using RValue = std::pair<RBox, int>;
using RTree = bgi::rtree<RValue, bgi::rstar<16>>;

RBox boxOf(const std::array<P2, 3>& t, double grow) {
  P2 lo = t[0], hi = t[0];
  for (const P2& p : t) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return RBox(RPoint(lo.x() - grow, lo.y() - grow), RPoint(hi.x() + grow, hi.y() + grow));
}

RTree treeOf(const std::vector<std::array<P2, 3>>& tris) {
  std::vector<RValue> values;
  for (size_t i = 0; i < tris.size(); ++i) values.emplace_back(boxOf(tris[i], 0), int(i));
  return RTree(values.begin(), values.end());
}

// Smallest distance from triangle t to any triangle of `tris` (through the tree), stopping
// at `enough`.
double distanceToSet(const std::array<P2, 3>& t, double grow, const RTree& tree,
                     const std::vector<std::array<P2, 3>>& tris) {
  std::vector<RValue> hits;
  tree.query(bgi::intersects(boxOf(t, grow)), std::back_inserter(hits));
  double best = INFINITY;
  for (const RValue& h : hits) best = std::min(best, triangleDistance(t, tris[size_t(h.second)]));
  return best;
}

// Smallest distance from point p to the triangles of `tris` within `grow` of it.
double pointDistanceToSet(const P2& p, double grow, const RTree& tree,
                          const std::vector<std::array<P2, 3>>& tris) {
  std::vector<RValue> hits;
  tree.query(bgi::intersects(RBox(RPoint(p.x() - grow, p.y() - grow), RPoint(p.x() + grow, p.y() + grow))),
             std::back_inserter(hits));
  double best = INFINITY;
  for (const RValue& h : hits) {
    const auto& t = tris[size_t(h.second)];
    if (inTriangle(p, t)) return 0;
    for (int i = 0; i < 3; ++i) best = std::min(best, pointSegmentDistance(p, t[i], t[(i + 1) % 3]));
  }
  return best;
}

// ---- the CDT ------------------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

// The plan of one face, or the reason it is refused (empty plan.face).
struct Planned {
  FacePlan plan;
  std::string refused;
  // Where a new triangle came out flat: cavity vertices to drop, or vertices around which
  // the cavity must grow, for another try.
  std::vector<int> drop, grow;
};

// A footprint edge or patch edge by its two keys, either way.
std::pair<NodeKey, NodeKey> unordered(const NodeKey& a, const NodeKey& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

// " near (x, y, z)" at the centroid of a triangle, for the reasons of refusals.
std::string nearText(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 x = (a + b + c) / 3;
  char buf[96];
  std::snprintf(buf, sizeof buf, " near (%.6g, %.6g, %.6g)", x.x(), x.y(), x.z());
  return std::string(buf);
}

// The retriangulation of one model face around the layers' footprint (7.6), in the steps
// of a planar chart: the chart, the footprint in it, the cavity of the face's triangles
// that the footprint overlaps or comes close to, its border and the footprint's outline,
// the points kept, their constrained Delaunay triangulation, the fill triangles between
// the border and the outline, and the check that fill and footprint tile the cavity. Each
// step returns the reason the face is refused, or empty. Members are named as the steps
// use them.
class FacePlanner {
 public:
  FacePlanner(const mesh::Mesh& m, const model::Model& model, const std::vector<GrowthCurve>& curves,
              int face, const std::vector<FootprintTriangle>& foot,
              const std::vector<const EdgeChain*>& chains, const std::set<int>& drop,
              const std::set<int>& grow, bool lastTry, const std::set<int>& layeredBases,
              const RetriangulationOptions& o)
      : m(m), model(model), curves(curves), face(face), foot(foot), chains(chains), drop(drop),
        grow(grow), lastTry(lastTry), layeredBases(layeredBases), o(o) {}

  // The plan, or the reason it is refused (with the vertices to drop or grow around).
  Planned run() {
    for (auto step : {&FacePlanner::makeChart, &FacePlanner::chartFootprint, &FacePlanner::growCavity,
                      &FacePlanner::cavityBorder, &FacePlanner::collectPoints,
                      &FacePlanner::triangulate, &FacePlanner::markFill, &FacePlanner::takeFill})
      if (std::string why = (this->*step)(); !why.empty()) {
        out.refused = std::move(why);
        return out;
      }
    return out;
  }

 private:
  std::string makeChart();
  std::string chartFootprint();
  std::string growCavity();
  std::string cavityBorder();
  std::string collectPoints();
  std::string triangulate();
  std::string markFill();
  std::string takeFill();

  P2 chart(const Vec3& p) const { return P2((p - origin).dot(e1), (p - origin).dot(e2)); }
  std::array<P2, 3> triangle2(Entity t) const {
    const auto v = m.vertices(t);
    return std::array<P2, 3>{chart(m.point(v[0])), chart(m.point(v[1])), chart(m.point(v[2]))};
  }
  static double meanEdge(const std::array<P2, 3>& t) {
    return ((t[1] - t[0]).norm() + (t[2] - t[1]).norm() + (t[0] - t[2]).norm()) / 3;
  }
  bool layeredBase(Entity v) const { return layeredBases.count(v.index) > 0; }

  const mesh::Mesh& m;
  const model::Model& model;
  const std::vector<GrowthCurve>& curves;
  const int face;
  const std::vector<FootprintTriangle>& foot;
  const std::vector<const EdgeChain*>& chains;
  const std::set<int>& drop;
  const std::set<int>& grow;
  const bool lastTry;
  const std::set<int>& layeredBases;
  const RetriangulationOptions& o;

  Planned out;
  Vec3 n0 = Vec3::Zero(), origin = Vec3::Zero(), e1 = Vec3::Zero(), e2 = Vec3::Zero();  // the chart
  std::vector<std::array<P2, 3>> foot2;  // the footprint in the chart
  std::map<NodeKey, P2> keyPoint;        // its corners and the chains' nodes in the chart
  RTree footTree;
  std::set<Entity> cavity;
  std::set<int> chainRemoved;               // old edge vertices under the curves
  std::set<std::pair<int, int>> chainOld;   // old mesh edges of the model edges, either way
  std::vector<std::array<P2, 3>> cavity2;   // the cavity in the chart
  std::set<int> cavityVertices;
  double cavityArea = 0;
  std::vector<std::pair<int, int>> border;  // the cavity's border, directed
  std::set<int> borderVertices;
  std::vector<std::pair<NodeKey, NodeKey>> outline;  // the footprint's outline, directed
  std::map<NodeKey, P2> points;             // every point of the CDT
  CDT cdt;
  std::vector<NodeKey> keyOf;               // CDT vertex info - 1 -> key
  std::map<NodeKey, CDT::Vertex_handle> handle;
  std::map<CDT::Face_handle, int> parity;   // 1: fill
};

// The chart: the footprint's area-weighted mean normal (a face with no footprint, only a
// re-made model edge of a curve in another region: the face's normal at the curve).
std::string FacePlanner::makeChart() {
  origin = foot.empty() ? pointOfKey(m, curves, chains.front()->chain.front())
                                   : pointOfKey(m, curves, foot.front().keys[0]);
  for (const FootprintTriangle& f : foot) {
    const Vec3 a = pointOfKey(m, curves, f.keys[0]), b = pointOfKey(m, curves, f.keys[1]),
               c = pointOfKey(m, curves, f.keys[2]);
    n0 += (b - a).cross(c - a);
  }
  if (foot.empty()) n0 = faceNormalAt(model, face, origin);
  if (!(n0.norm() > 0)) return std::string("its layer faces have no area");
  n0.normalize();
  e1 = (std::abs(n0.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n0).normalized();
  e2 = n0.cross(e1);
  return {};
}

std::string FacePlanner::chartFootprint() {
  // The footprint in the chart; every triangle must keep its orientation there.
  double scale = 0;
  for (const FootprintTriangle& f : foot) {
    std::array<P2, 3> t;
    for (int i = 0; i < 3; ++i) {
      t[i] = chart(pointOfKey(m, curves, f.keys[i]));
      keyPoint[f.keys[i]] = t[i];
    }
    scale = std::max({scale, (t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
    foot2.push_back(t);
  }
  for (const auto& t : foot2)
    if (!(area2(t) > 1e-12 * scale * scale))
      return std::string("a layer face on it folds over in the face's tangent plane");
  // A chain's nodes are points of the patch too.
  for (const EdgeChain* ch : chains)
    for (const NodeKey& k : ch->chain) keyPoint[k] = chart(pointOfKey(m, curves, k));
  footTree = treeOf(foot2);

  return {};
}

std::string FacePlanner::growCavity() {
  // 1. The cavity: triangles of the face at the footprint's wall vertices, grown across the
  // face's own mesh edges while they overlap or come close to the footprint.
  std::vector<Entity> queue;
  for (const FootprintTriangle& f : foot)
    for (const NodeKey& k : f.keys) {
      if (k.curve >= 0) continue;
      for (Entity t : m.computeAdjacent(Entity{Topo::Vertex, k.level}, 2))
        if (t.topo == Topo::Triangle && m.classification(t) == EntityId{2, face} &&
            cavity.insert(t).second)
          queue.push_back(t);
    }
  // Earlier tries' flat triangles: the cavity grows around these vertices.
  for (int v : grow)
    for (Entity t : m.computeAdjacent(Entity{Topo::Vertex, v}, 2))
      if (t.topo == Topo::Triangle && m.classification(t) == EntityId{2, face} &&
          cavity.insert(t).second)
        queue.push_back(t);
  // The triangles on the old vertices of re-made model edges go too.
  for (const EdgeChain* ch : chains)
    for (Entity t : m.computeAdjacent(Entity{Topo::Vertex, ch->chain.front().level}, 2))
      if (t.topo == Topo::Triangle && m.classification(t) == EntityId{2, face} &&
          cavity.insert(t).second)
        queue.push_back(t);
  for (const EdgeChain* ch : chains)
    for (Entity v : ch->removed) {
      chainRemoved.insert(v.index);
      for (Entity t : m.computeAdjacent(v, 2))
        if (t.topo == Topo::Triangle && m.classification(t) == EntityId{2, face} &&
            cavity.insert(t).second)
          queue.push_back(t);
    }
  for (const EdgeChain* ch : chains) {
    // The old chain: the base, the removed vertices, the kept one, along the edge.
    std::vector<int> old{ch->chain.front().level};
    for (Entity v : ch->removed) old.push_back(v.index);
    old.push_back(ch->chain.back().level);
    for (size_t i = 0; i + 1 < old.size(); ++i)
      chainOld.insert({std::min(old[i], old[i + 1]), std::max(old[i], old[i + 1])});
  }
  if (cavity.empty()) return std::string("no triangle of it meets the layers' wall vertices");
  while (!queue.empty()) {
    const Entity t = queue.back();
    queue.pop_back();
    for (Entity e : m.downs(t)) {
      if (m.classification(e).dim != 2) continue;  // do not cross model edges
      for (Entity n : m.up(e)) {
        if (n == t || cavity.count(n) || m.classification(n) != EntityId{2, face}) continue;
        const auto n2 = triangle2(n);
        const double near = o.clearance * meanEdge(n2);
        if (distanceToSet(n2, near, footTree, foot2) <= near && cavity.insert(n).second)
          queue.push_back(n);
      }
    }
  }
  return {};
}

std::string FacePlanner::cavityBorder() {
  // 2. The cavity in the chart, with its orientation, and its border.
  std::map<std::pair<int, int>, int> edgeUses;  // directed vertex pairs of the cavity
  for (Entity t : cavity) {
    if (!m.up(t).empty()) return std::string("its triangles already have tets");
    const auto v = m.vertices(t);
    const auto t2 = triangle2(t);
    // Triangles are stored along the face's +1 normal.
    if (!(area2(t2) > 0)) return std::string("it is too curved around the junction for a chart");
    cavity2.push_back(t2);
    cavityArea += area2(t2);
    for (int i = 0; i < 3; ++i) {
      cavityVertices.insert(v[i].index);
      ++edgeUses[{v[i].index, v[(i + 1) % 3].index}];
    }
  }
  for (const auto& [e, n] : edgeUses)
    if (!edgeUses.count({e.second, e.first})) {
      // The old mesh of a re-made model edge gives way to its chain.
      if (chainOld.count({std::min(e.first, e.second), std::max(e.first, e.second)})) continue;
      border.push_back(e);
      borderVertices.insert(e.first), borderVertices.insert(e.second);
    }
  for (int v : chainRemoved) {
    borderVertices.erase(v);
    out.plan.removedVertices.push_back(Entity{Topo::Vertex, v});
  }
  // The footprint's outline: its edges used once.
  std::map<std::pair<NodeKey, NodeKey>, int> footEdges;
  for (const FootprintTriangle& f : foot)
    for (int i = 0; i < 3; ++i) ++footEdges[{f.keys[i], f.keys[(i + 1) % 3]}];
  for (const auto& [e, n] : footEdges)
    if (!footEdges.count({e.second, e.first})) outline.push_back(e);

  return {};
}

std::string FacePlanner::collectPoints() {
  // 3. The points: footprint corners, the border, and interior vertices clear of it.
  out.plan.face = face;
  out.plan.footprint = foot;
  for (Entity t : cavity) out.plan.removedTriangles.push_back(t);
  points = keyPoint;
  for (int v : borderVertices) points[NodeKey{-1, v}] = chart(m.point(Entity{Topo::Vertex, v}));
  for (const EdgeChain* ch : chains)
    for (const NodeKey& k : {ch->chain.front(), ch->chain.back()})
      if (!points.count(k)) points[k] = chart(pointOfKey(m, curves, k));
  for (int v : cavityVertices) {
    const NodeKey k{-1, v};
    if (borderVertices.count(v) || keyPoint.count(k) || chainRemoved.count(v) || points.count(k))
      continue;
    const Entity vertex{Topo::Vertex, v};
    double len = 0;
    int n = 0;
    for (Entity e : m.up(vertex)) {
      const auto ev = m.vertices(e);
      len += (m.point(ev[0]) - m.point(ev[1])).norm(), ++n;
    }
    const P2 p = chart(m.point(vertex));
    const double near = o.clearance * (n ? len / n : 0);
    if (m.classification(vertex) == EntityId{2, face} && !drop.count(v) &&
        pointDistanceToSet(p, near, footTree, foot2) > near)
      points[k] = p;
    else if (layeredBase(vertex))
      return std::string("its footprint would take the base vertex of other layers");
    else
      out.plan.removedVertices.push_back(vertex);
  }
  return {};
}

// The constrained Delaunay triangulation of the points, constrained by the outline, the
// border and the chains.
std::string FacePlanner::triangulate() {
  for (const auto& [k, p] : points) {
    CDT::Vertex_handle h = cdt.insert(CDT::Point(p.x(), p.y()));
    if (int(cdt.number_of_vertices()) != int(keyOf.size()) + 1)
      return std::string("two of its points coincide in the tangent plane");
    h->info() = int(keyOf.size()) + 1;
    keyOf.push_back(k);
    handle[k] = h;
  }
  if (int(cdt.number_of_vertices()) != int(points.size()))
    return std::string("two of its points coincide in the tangent plane");
  try {
    std::set<std::pair<NodeKey, NodeKey>> constraints;  // each once, either direction
    auto add = [&](const NodeKey& a, const NodeKey& b) {
      constraints.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
    };
    for (const auto& [a, b] : outline) add(a, b);
    for (const auto& [a, b] : border) add(NodeKey{-1, a}, NodeKey{-1, b});
    for (const EdgeChain* ch : chains)
      for (size_t i = 0; i + 1 < ch->chain.size(); ++i) add(ch->chain[i], ch->chain[i + 1]);
    for (const auto& [a, b] : constraints) cdt.insert_constraint(handle.at(a), handle.at(b));
  } catch (const std::exception&) {  // No_constraint_intersection_tag: they cross
    return std::string("the layers' outline crosses the face's mesh or itself");
  }
  if (int(cdt.number_of_vertices()) != int(points.size()))
    return std::string("the layers' outline crosses the face's mesh or itself");
  auto isEdge = [&](const NodeKey& a, const NodeKey& b) {
    return cdt.is_edge(handle.at(a), handle.at(b));
  };
  for (const auto& [a, b] : outline)
    if (!isEdge(a, b)) return std::string("a point of it lies on the layers' outline");
  for (const auto& [a, b] : border)
    if (!isEdge(NodeKey{-1, a}, NodeKey{-1, b}))
      return std::string("a point of it lies on the border of the patch");

  return {};
}

std::string FacePlanner::markFill() {
  // Which triangles are fill: the region between the patch's border (with the re-made
  // model edges' chains) and the footprint's outline. Decided by parity from the outside,
  // flipped across each edge that bounds that region (a border or chain edge that is not
  // an outline edge, or the reverse; the footprint's wall edges are both and bound only the
  // footprint), never by testing points: a model edge's mesh is straight up to rounding,
  // so the hull slivers the CDT makes on its far side have centroids on the border itself.
  std::set<std::pair<NodeKey, NodeKey>> flips;
  auto toggle = [&](const NodeKey& a, const NodeKey& b) {
    if (!flips.insert(unordered(a, b)).second) flips.erase(unordered(a, b));
  };
  {
    std::set<std::pair<NodeKey, NodeKey>> outer;  // border and chains, each once
    for (const auto& [a, b] : border) outer.insert(unordered(NodeKey{-1, a}, NodeKey{-1, b}));
    for (const EdgeChain* ch : chains)
      for (size_t i = 0; i + 1 < ch->chain.size(); ++i) outer.insert(unordered(ch->chain[i], ch->chain[i + 1]));
    std::set<std::pair<NodeKey, NodeKey>> inner;
    for (const auto& [a, b] : outline) inner.insert(unordered(a, b));
    for (const auto& [a, b] : outer) toggle(a, b);
    for (const auto& [a, b] : inner) toggle(a, b);
  }
  auto flipsAcross = [&](CDT::Face_handle f, int i) {
    if (!f->is_constrained(i)) return false;
    const NodeKey a = keyOf[size_t(f->vertex(CDT::cw(i))->info() - 1)];
    const NodeKey b = keyOf[size_t(f->vertex(CDT::ccw(i))->info() - 1)];
    return flips.count(unordered(a, b)) > 0;
  };
  auto nearFace = [&](CDT::Face_handle f) {
    std::array<Vec3, 3> p;
    for (int i = 0; i < 3; ++i) p[size_t(i)] = pointOfKey(m, curves, keyOf[size_t(f->vertex(i)->info() - 1)]);
    return nearText(p[0], p[1], p[2]);
  };
  {
    std::vector<CDT::Face_handle> stack;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
      for (int i = 0; i < 3; ++i)
        if (cdt.is_infinite(f->neighbor(i))) {
          const int p = flipsAcross(f, i) ? 1 : 0;
          const auto [it, fresh] = parity.emplace(f, p);
          if (fresh) stack.push_back(f);
          else if (it->second != p) return std::string("the layers' outline and the patch's border cross" + nearFace(f));
        }
    while (!stack.empty()) {
      const CDT::Face_handle g = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle h = g->neighbor(i);
        if (cdt.is_infinite(h)) continue;
        const int p = parity.at(g) ^ (flipsAcross(g, i) ? 1 : 0);
        const auto [it, fresh] = parity.emplace(h, p);
        if (fresh) stack.push_back(h);
        else if (it->second != p) return std::string("the layers' outline and the patch's border cross" + nearFace(h));
      }
    }
  }
  return {};
}

// The fill triangles, each checked (facing like the face, not flat, not a layer face), then
// the tiling of the cavity by fill and footprint.
std::string FacePlanner::takeFill() {
  std::set<std::array<NodeKey, 3>> footSorted;
  for (const FootprintTriangle& f : foot) {
    std::array<NodeKey, 3> sorted = f.keys;
    std::sort(sorted.begin(), sorted.end());
    footSorted.insert(sorted);
  }
  double fillArea = 0, footArea = 0;
  for (const auto& t : foot2) footArea += area2(t);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!parity.at(f)) continue;
    std::array<NodeKey, 3> tri;
    std::array<P2, 3> t2;
    for (int i = 0; i < 3; ++i) {
      tri[i] = keyOf[size_t(f->vertex(i)->info() - 1)];
      t2[i] = points.at(tri[i]);
    }
    fillArea += area2(t2);
    // The new triangle must face like the face in real space too.
    const Vec3 a = pointOfKey(m, curves, tri[0]), b = pointOfKey(m, curves, tri[1]),
               c = pointOfKey(m, curves, tri[2]);
    const Vec3 normal = (b - a).cross(c - a);
    if (!(normal.dot(faceNormalAt(model, face, (a + b + c) / 3)) > 0))
      return std::string("a new triangle would face against the model face" + nearText(a, b, c));
    // No flat triangle (TetGen cannot take a degenerate one, and every tet on a flat one is
    // folded): the vertex at the widest angle over maxFillAngleDeg is dropped, if it is the
    // face's own, or the cavity grows around it, and the face is tried again; on the last
    // try only an angle over flatFillAngleDeg refuses the face.
    const std::array<Vec3, 3> p3{a, b, c};
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = p3[(i + 1) % 3] - p3[i], w = p3[(i + 2) % 3] - p3[i];
      const double angle = std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0)) * 180 / M_PI;
      if (!(angle <= o.maxFillAngleDeg)) {
        for (int j = 0; j < 3; ++j) {
          const NodeKey& k = tri[size_t((i + j) % 3)];
          if (k.curve >= 0) continue;
          if (borderVertices.count(k.level)) out.grow.push_back(k.level);
          else if (cavityVertices.count(k.level)) out.drop.push_back(k.level);
        }
      }
      if (!(angle <= (lastTry ? o.flatFillAngleDeg : o.maxFillAngleDeg)))
        return std::string("a new triangle would be flat (an angle of " + std::to_string(int(angle)) +
                      " degrees)" + nearText(a, b, c));
    }
    {
      std::array<NodeKey, 3> sorted = tri;
      std::sort(sorted.begin(), sorted.end());
      if (footSorted.count(sorted)) return std::string("a new triangle is a layer face" + nearText(a, b, c));
    }
    out.plan.fill.push_back(tri);
  }
  // The fill and the footprint tile the cavity: no gap, no overlap.
  // (A re-made curved model edge is a slightly different chord line: a looser bound.)
  const double areaTolerance = chains.empty() ? 1e-6 : 1e-3;
  if (!(std::abs(fillArea + footArea - cavityArea) <= areaTolerance * cavityArea))
    return std::string("the layers' faces do not lie inside the face (areas differ by " +
                  std::to_string(100 * std::abs(fillArea + footArea - cavityArea) / cavityArea) +
                  "%)");
  return {};
}

}  // namespace

std::vector<FootprintTriangle> findFootprint(const mesh::Mesh& m, const model::Model& model,
                                             const std::vector<GrowthCurve>& curves,
                                             const std::vector<CurveTriangle>& triangles) {
  struct FaceOfTets {
    int count = 0;
    std::array<NodeKey, 3> keys;
    std::array<Vec3, 3> points;
    Vec3 apex;
    std::array<int, 2> regions{-1, -1};  // of its first two tets
  };
  std::map<std::array<NodeKey, 3>, FaceOfTets> faces;
  // Only columns with a curve on a model face or edge can have faces on a model face.
  auto onFace = [&](int c) {
    for (size_t k = 1; k < curves[size_t(c)].classification.size(); ++k) {
      const int dim = curves[size_t(c)].classification[k].dim;
      if (dim == 1 || dim == 2) return true;
    }
    return false;
  };
  for (const CurveTriangle& t : triangles) {
    if (!onFace(t.curves[0]) && !onFace(t.curves[1]) && !onFace(t.curves[2])) continue;
    const int n = cellCount(curves, t.curves);
    for (int l = 0; l < n; ++l)
      for (const CellTet& tet : cellTets(curves, t.curves, l))
        for (int skip = 0; skip < 4; ++skip) {
          std::array<NodeKey, 3> keys;
          std::array<Vec3, 3> pts;
          for (int i = 0, j = 0; i < 4; ++i)
            if (i != skip) keys[size_t(j)] = tet.keys[size_t(i)], pts[size_t(j++)] = tet.points[size_t(i)];
          std::array<NodeKey, 3> sorted = keys;
          std::sort(sorted.begin(), sorted.end());
          FaceOfTets& f = faces[sorted];
          if (f.count == 0) f.keys = keys, f.points = pts, f.apex = tet.points[size_t(skip)];
          if (f.count < 2) f.regions[size_t(f.count)] = t.region;
          ++f.count;
        }
  }
  std::vector<FootprintTriangle> out;
  for (const auto& [sorted, f] : faces) {
    // One layer tet, or two of different regions: a face on an interface face between two
    // regions whose layers run on across it (a shared growth curve, side 0).
    const bool shared = f.count == 2 && f.regions[0] != f.regions[1];
    if (f.count != 1 && !shared) continue;
    // The face: one around a boundary curve's node whose closure holds all three corners.
    int face = -1;
    for (const NodeKey& k : f.keys) {
      const EntityId on = classificationOfKey(m, curves, k);
      if (k.curve < 0 || face >= 0 || (on.dim != 1 && on.dim != 2)) continue;
      for (int candidate : facesAround(model, on)) {
        bool all = true;
        for (const NodeKey& q : f.keys)
          all = all && inClosureOfFace(model, classificationOfKey(m, curves, q), candidate);
        if (all) {
          face = candidate;
          break;
        }
      }
    }
    if (face < 0) continue;
    FootprintTriangle ft;
    ft.face = face;
    ft.keys = f.keys;
    std::array<Vec3, 3> p = f.points;
    const Vec3 normal = (p[1] - p[0]).cross(p[2] - p[0]);
    if (normal.dot(faceNormalAt(model, face, (p[0] + p[1] + p[2]) / 3)) < 0) {
      std::swap(ft.keys[1], ft.keys[2]);
      std::swap(p[1], p[2]);
    }
    ft.side = shared ? 0 : orient3d(p[0], p[1], p[2], f.apex) > 0 ? +1 : -1;
    out.push_back(ft);
  }
  std::sort(out.begin(), out.end(), [](const FootprintTriangle& a, const FootprintTriangle& b) {
    return std::tie(a.face, a.keys) < std::tie(b.face, b.keys);
  });
  return out;
}

RetriangulationPlans planFaceRetriangulation(const mesh::Mesh& m, const model::Model& model,
                                             const std::vector<GrowthCurve>& curves,
                                             const std::vector<FootprintTriangle>& footprint,
                                             const RetriangulationOptions& options) {
  RetriangulationPlans out;
  std::map<int, std::vector<FootprintTriangle>> byFace;
  for (const FootprintTriangle& f : footprint) byFace[f.face].push_back(f);
  std::map<int, std::string> refused;
  // A face between two regions whose layers both run onto it would be re-made twice, once
  // per side: its layers end there instead.
  for (const auto& [face, list] : byFace) {
    bool above = false, below = false;
    for (const FootprintTriangle& f : list) above = above || f.side > 0, below = below || f.side < 0;
    if (above && below) refused.emplace(face, "the layers of both its sides run onto it");
  }
  // 7.2: the model edges that boundary curves run along, re-made from each curve's base
  // through its nodes to the first old vertex clear of its top.
  std::set<int> removedAnywhere;
  // The base vertices of curves with layers: a chain may not remove one (its cells stand
  // on it), as where a curve runs along a model edge over another wall's vertices.
  std::set<int> layeredBases;
  for (const GrowthCurve& curve : curves)
    if (curve.layerCount() > 0) layeredBases.insert(curve.base.index);
  for (size_t c = 0; c < curves.size(); ++c) {
    const GrowthCurve& curve = curves[c];
    if (curve.layerCount() == 0 || curve.classification[1].dim != 1) continue;
    EdgeChain ch;
    ch.edge = curve.classification[1].tag;
    const EntityId onEdge{1, ch.edge};
    const Vec3& base = curve.nodes.front();
    const double reach = (curve.nodes.back() - base).norm();
    ch.chain.push_back(NodeKey{-1, curve.base.index});
    for (int k = 1; k <= curve.layerCount(); ++k) ch.chain.push_back(NodeKey{int(c), k});
    Entity prev = curve.base, at{};
    for (Entity e : m.up(curve.base))
      if (m.classification(e) == onEdge) at = m.vertices(e)[0] == curve.base ? m.vertices(e)[1] : m.vertices(e)[0];
    std::string why;
    for (int guard = 0; at.valid() && guard < 100000; ++guard) {
      const double d = (m.point(at) - base).norm();
      const double step = (m.point(at) - m.point(prev)).norm();
      if (d > reach + options.clearance * step) break;
      if (m.classification(at).dim == 0) {  // the edge's far end: keep it if beyond the top
        if (!(d > reach)) why = "a curve on model edge " + std::to_string(ch.edge) + " reaches its end";
        break;
      }
      if (!removedAnywhere.insert(at.index).second) {
        why = "two curves on model edge " + std::to_string(ch.edge) + " overlap";
        break;
      }
      if (layeredBases.count(at.index)) {
        why = "a curve on model edge " + std::to_string(ch.edge) + " runs over the base of other layers";
        break;
      }
      ch.removed.push_back(at);
      Entity next{};
      for (Entity e : m.up(at))
        if (m.classification(e) == onEdge) {
          const Entity other = m.vertices(e)[0] == at ? m.vertices(e)[1] : m.vertices(e)[0];
          if (other != prev) next = other;
        }
      prev = at;
      at = next;
    }
    if (!at.valid() && why.empty()) why = "the mesh of model edge " + std::to_string(ch.edge) + " ends";
    if (!why.empty()) {
      for (int f : model.upward(onEdge)) refused.emplace(f, why);
      continue;
    }
    ch.chain.push_back(NodeKey{-1, at.index});
    out.edges.push_back(std::move(ch));
  }
  // Every face on a re-made model edge is re-made, with or without a footprint of its own.
  for (const EdgeChain& ch : out.edges)
    for (int f : model.upward(EntityId{1, ch.edge})) byFace[f];
  for (const auto& [face, list] : byFace) {
    if (refused.count(face)) continue;
    std::vector<const EdgeChain*> chains;
    for (const EdgeChain& ch : out.edges)
      if (inClosureOfFace(model, EntityId{1, ch.edge}, face)) chains.push_back(&ch);
    if (list.empty() && chains.empty()) continue;
    std::set<int> drop, grow;
    Planned p;
    for (int attempt = 0;; ++attempt) {
      const bool last = attempt + 1 >= options.attempts;
      p = FacePlanner(m, model, curves, face, list, chains, drop, grow, last, layeredBases, options).run();
      if (p.refused.empty() || last) break;
      const size_t before = drop.size() + grow.size();
      drop.insert(p.drop.begin(), p.drop.end());
      grow.insert(p.grow.begin(), p.grow.end());
      if (drop.size() + grow.size() == before) {  // nothing to change: the last try decides
        p = FacePlanner(m, model, curves, face, list, chains, drop, grow, true, layeredBases, options).run();
        break;
      }
    }
    if (p.refused.empty()) out.plans.push_back(std::move(p.plan));
    else refused.emplace(face, p.refused);
  }
  // A re-made model edge needs every face it bounds re-made. Where one of them is refused
  // the plans are void: the caller peels only the refused faces and plans again, and then
  // the curves on that edge end, so its other faces are planned without the chain (they
  // are not refused with it: one bad face must not peel a whole network of interfaces).
  if (refused.empty())
    for (const EdgeChain& ch : out.edges)
      for (int f : model.upward(EntityId{1, ch.edge}))
        if (std::none_of(out.plans.begin(), out.plans.end(), [&](const FacePlan& p) { return p.face == f; }))
          refused.emplace(f, "model edge " + std::to_string(ch.edge) + " is also on a face without its layers");
  // Each face was planned in its own tangent plane: the surface they make together must
  // not cross itself (RetriangulatedSurface.h).
  if (refused.empty())
    for (const SurfaceCrossing& c : findSurfaceCrossings(m, curves, out)) {
      char at[96];
      std::snprintf(at, sizeof at, " near (%.6g, %.6g, %.6g)", c.near.x(), c.near.y(), c.near.z());
      refused.emplace(c.face, "a new triangle crosses the mesh of face " + std::to_string(c.otherFace) + at);
    }
  if (!refused.empty()) out.plans.clear(), out.edges.clear();
  for (const auto& [face, why] : refused) out.refused.emplace_back(face, why);
  return out;
}

std::vector<std::pair<Entity, int>> applyFacePlans(mesh::Mesh& m, const RetriangulationPlans& plans,
                                                   const VertexOfKey& vertexOf) {
  std::vector<std::pair<Entity, int>> made;
  std::set<Entity> edges, vertices;
  for (const FacePlan& plan : plans.plans) {
    for (Entity t : plan.removedTriangles) {
      GALM_CHECK(m.up(t).empty(), "face retriangulation: a cavity triangle has tets");
      for (Entity e : m.downs(t)) edges.insert(e);
      m.destroy(t);
    }
    vertices.insert(plan.removedVertices.begin(), plan.removedVertices.end());
  }
  // Mesh edges on model edges stay (the new triangles use them again), except the old
  // mesh of a re-made model edge under its curve.
  for (const EdgeChain& ch : plans.edges) {
    std::vector<Entity> old{vertexOf(ch.chain.front())};
    old.insert(old.end(), ch.removed.begin(), ch.removed.end());
    old.push_back(vertexOf(ch.chain.back()));
    for (size_t i = 0; i + 1 < old.size(); ++i)
      if (const Entity e = m.findEdge(old[i], old[i + 1]); e.valid() && m.up(e).empty()) m.destroy(e);
  }
  for (Entity e : edges)
    if (m.alive(e) && m.up(e).empty() && m.classification(e).dim == 2) m.destroy(e);
  for (Entity v : vertices)
    if (m.alive(v) && m.up(v).empty()) m.destroy(v);
  for (const EdgeChain& ch : plans.edges)
    for (size_t i = 0; i + 1 < ch.chain.size(); ++i) {
      const Entity vs[2] = {vertexOf(ch.chain[i]), vertexOf(ch.chain[i + 1])};
      m.buildEntity(Topo::Edge, EntityId{1, ch.edge}, vs);
    }
  for (const FacePlan& plan : plans.plans) {
    const EntityId on{2, plan.face};
    for (const FootprintTriangle& f : plan.footprint) {
      const Entity vs[3] = {vertexOf(f.keys[0]), vertexOf(f.keys[1]), vertexOf(f.keys[2])};
      made.emplace_back(m.buildEntity(Topo::Triangle, on, vs), f.side);
    }
    for (const auto& tri : plan.fill) {
      const Entity vs[3] = {vertexOf(tri[0]), vertexOf(tri[1]), vertexOf(tri[2])};
      m.buildEntity(Topo::Triangle, on, vs);
    }
  }
  return made;
}

}  // namespace galm::layers
