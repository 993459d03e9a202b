#include "thin/PathSplits.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "thin/ModelGeometry.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Topo;

std::vector<Entity> shortPath(const mesh::Mesh& mesh, Entity from, Entity to, int limit) {
  std::map<Entity, Entity> parent{{from, Entity{}}};
  std::vector<Entity> frontier{from};
  for (int depth = 0; depth + 1 < limit && !frontier.empty() && !parent.count(to); ++depth) {
    std::vector<Entity> next;
    for (Entity v : frontier)
      for (Entity e : mesh.up(v)) {
        const Entity w = otherVertex(mesh, e, v);
        if (parent.emplace(w, v).second) next.push_back(w);
      }
    frontier = std::move(next);
  }
  if (!parent.count(to)) return {};
  std::vector<Entity> path;
  for (Entity v = to; v.valid(); v = parent.at(v)) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

namespace {

// Where a split of `edge` puts its new vertex: the midpoint, on a model edge or face its
// closest point there. Empty if the edge may not be split there.
std::optional<std::pair<Vec3, Vec2>> splitPoint(const mesh::Mesh& mesh, const model::Model& model, Entity edge,
                                                const PathSplitOptions& o) {
  const Vec3 pa = mesh.point(mesh.down(edge, 0)), pb = mesh.point(mesh.down(edge, 1));
  const Vec3 m = 0.5 * (pa + pb);
  const EntityId on = mesh.classification(edge);
  if (on.dim == 3) return std::pair{m, Vec2(Vec2::Zero())};
  if (!o.onBoundary || (on.dim != 1 && on.dim != 2)) return std::nullopt;
  auto [x, param] = closestOnEntity(model, on, m);
  // A projection gone astray (a periodic seam, a face folded near the edge).
  if ((x - m).norm() > 0.25 * (pb - pa).norm()) return std::nullopt;
  return std::pair{x, param};
}

// True if splitting `edge` at x makes no tet over the bound and touches no fixed tet.
bool splitAllowed(const mesh::Mesh& mesh, Entity edge, const Vec3& x, const PathSplitOptions& o) {
  const Entity a = mesh.down(edge, 0), b = mesh.down(edge, 1);
  const Vec3 pa = mesh.point(a), pb = mesh.point(b);
  double before = 0, after = 0;
  for (Entity t : mesh.computeAdjacent(edge, 3)) {
    if (o.isFixed && o.isFixed(t)) return false;
    std::vector<Vec3> others;
    for (Entity v : mesh.vertices(t))
      if (v != a && v != b) others.push_back(mesh.point(v));
    if (others.size() != 2) return false;
    before = std::max(before, mesh::tetMaxDihedralAngle(pa, pb, others[0], others[1]));
    after = std::max({after, mesh::tetMaxDihedralAngle(pa, x, others[0], others[1]),
                      mesh::tetMaxDihedralAngle(x, pb, others[0], others[1])});
  }
  return after <= std::max(o.maxDihedralDeg, before);
}

// The two vertices of tet t other than a and b (or than v), as a sorted index pair.
std::pair<int, int> otherPair(const mesh::Mesh& mesh, Entity t, Entity a, Entity b) {
  std::vector<int> k;
  for (Entity v : mesh.vertices(t))
    if (v != a && v != b) k.push_back(v.index);
  if (k.size() != 2) return {-1, -1};
  return {std::min(k[0], k[1]), std::max(k[0], k[1])};
}

// Splits `edge` at x, carrying the tets' values to the tets the split makes. Returns the
// new vertex.
std::optional<Entity> split(mesh::Mesh& mesh, Entity edge, const Vec3& x, const Vec2& param,
                            const PathSplitOptions& o) {
  const Entity a = mesh.down(edge, 0), b = mesh.down(edge, 1);
  std::map<std::pair<int, int>, int> valueOf;  // by the pair of vertices off the edge
  if (o.tetValues)
    for (Entity t : mesh.computeAdjacent(edge, 3))
      valueOf[otherPair(mesh, t, a, b)] = size_t(t.index) < o.tetValues->size() ? (*o.tetValues)[t.index] : -1;
  const std::optional<Entity> v = mesh::splitEdge(mesh, edge, x, param);
  if (!v) return v;
  if (o.tetValues) {
    o.tetValues->resize(mesh.capacity(Topo::Tet), -1);
    for (Entity t : mesh.computeAdjacent(*v, 3)) {
      // A tet made by the split has the new vertex and one end of the edge.
      Entity end = a;
      for (Entity w : mesh.vertices(t))
        if (w == b) end = b;
      (*o.tetValues)[t.index] = valueOf.at(otherPair(mesh, t, *v, end));
    }
  }
  return v;
}

}  // namespace

PathSplitStats splitDeficientPaths(mesh::Mesh& mesh, const model::Model& model,
                                   const OppositeOptions& so, const PathSplitOptions& o) {
  PathSplitStats stats;
  int made = 0;  // splits of the last round
  // After the first round only the faces where something changed are searched again (the
  // search over the whole mesh is most of the cost): the faces whose paths are still
  // deficient, the faces of the new vertices, and the faces whose opposite faces got them.
  // (A split only lengthens paths through its edge; a new vertex on an opposite face may
  // become an opposite vertex.) Callers measure the whole mesh afterwards.
  OppositeOptions searched = so;
  std::map<int, std::set<int>> referencesOf;  // opposite face -> the faces whose paths end on it
  auto wanted = [&so](int f) { return so.faces.empty() || std::count(so.faces.begin(), so.faces.end(), f) > 0; };
  OppositeSearch search;
  for (int round = 0; round < o.rounds; ++round) {
    search = findOppositeVertices(mesh, model, searched);
    if (round == 0)
      for (const OppositeVertex& ov : search.vertices)
        if (ov.opposite.valid()) referencesOf[ov.oppositeFace].insert(ov.face);
    stats.left = search.deficient;
    if (search.deficient == 0) break;
    // Every deficient path's edges that may be split, the longest first (as vertex pairs,
    // ties in index order, so that the result does not depend on the order of entries).
    std::vector<std::vector<std::pair<int, int>>> candidates;
    std::set<int> faces;  // the faces to search next round
    for (const OppositeVertex& ov : search.vertices) {
      if (!ov.deficient(so.through)) continue;
      faces.insert(ov.face);
      if (o.include && !o.include(ov.vertex)) continue;
      const std::vector<Entity> path = shortPath(mesh, ov.vertex, ov.opposite, so.through);
      std::vector<std::tuple<double, int, int>> edges;
      for (size_t i = 0; i + 1 < path.size(); ++i) {
        const Entity e = mesh.findEdge(path[i], path[i + 1]);
        if (!e.valid() || (mesh.classification(e).dim != 3 && !o.onBoundary)) continue;
        const int u = path[i].index, w = path[i + 1].index;
        edges.emplace_back(-(mesh.point(path[i + 1]) - mesh.point(path[i])).norm(), std::min(u, w), std::max(u, w));
      }
      std::sort(edges.begin(), edges.end());
      std::vector<std::pair<int, int>> list;
      for (auto [l, u, w] : edges) list.emplace_back(u, w);
      if (!list.empty()) candidates.push_back(std::move(list));
    }
    ++stats.rounds;
    made = 0;
    stats.refused = 0;
    for (const std::vector<std::pair<int, int>>& list : candidates) {
      // A path one of whose edges was split this round is longer already.
      bool longer = false;
      for (auto [u, w] : list) longer = longer || !mesh.findEdge(Entity{Topo::Vertex, u}, Entity{Topo::Vertex, w}).valid();
      if (longer) continue;
      std::optional<Entity> v;
      for (auto [u, w] : list) {
        const Entity e = mesh.findEdge(Entity{Topo::Vertex, u}, Entity{Topo::Vertex, w});
        const std::optional<std::pair<Vec3, Vec2>> at = splitPoint(mesh, model, e, o);
        if (!at || !splitAllowed(mesh, e, at->first, o)) continue;
        if ((v = split(mesh, e, at->first, at->second, o))) break;
      }
      if (!v) {
        ++stats.refused;
        continue;
      }
      ++made;
      const EntityId on = mesh.classification(*v);
      std::vector<int> touched;
      if (on.dim == 2) touched.push_back(on.tag);
      if (on.dim == 1) touched = model.upward(on);
      for (int f : touched) {
        faces.insert(f);
        if (auto it = referencesOf.find(f); it != referencesOf.end()) faces.insert(it->second.begin(), it->second.end());
      }
    }
    stats.splits += made;
    if (made == 0) break;
    searched.faces.clear();
    for (int f : faces)
      if (wanted(f)) searched.faces.push_back(f);
    if (searched.faces.empty()) break;  // (empty would mean every face)
  }
  if (stats.rounds == o.rounds && made > 0) {
    stats.left = findOppositeVertices(mesh, model, searched).deficient;
    stats.exhausted = stats.left > 0;
  }
  return stats;
}

}  // namespace galm::thin
