// Opposite vertices and deficient paths (thesis 11.1-11.2). Every search is bounded by a
// small multiple of N_t edges, so the whole detection costs O(N_t) per boundary vertex.

#include "thin/OppositeVertices.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "thin/ThinTopology.h"

namespace galm::thin {
namespace {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

// Direction-guided walk along mesh edges (the forward search's step rule, also the reverse
// search's first attempt): from `cur`, the edge best aligned with `dir` (smallest
// 1 - e.dir) to a vertex not yet on the path.
// Only edges `allowed` says may be walked.
Entity bestAligned(const Mesh& mesh, Entity cur, const Vec3& dir,
                   const std::vector<Entity>& path, Entity* viaEdge,
                   const std::function<bool(Entity)>& allowed) {
  Entity best;
  double bestScore = 1e300;
  for (Entity e : mesh.up(cur)) {
    if (!allowed(e)) continue;
    Entity j = otherVertex(mesh, e, cur);
    if (std::find(path.begin(), path.end(), j) != path.end()) continue;
    Vec3 u = mesh.point(j) - mesh.point(cur);
    double len = u.norm();
    if (len <= 0) continue;
    double score = 1.0 - u.dot(dir) / len;
    if (score < bestScore || (score == bestScore && j < best)) {
      bestScore = score;
      best = j;
      if (viaEdge) *viaEdge = e;
    }
  }
  return best;
}

struct Candidate {
  Entity vertex;
  int face = -1;
  std::vector<Entity> path;
};

class Searcher {
 public:
  Searcher(const Mesh& mesh, const model::Model& model, const OppositeOptions& options)
      : mesh_(mesh), model_(model), topo_(model), options_(options),
        cosTol_(std::cos(options.alphaDeg * std::numbers::pi / 180.0)) {}

  // Forward search (11.2.1) from v along -n (n: the outward model normal of `face`).
  std::optional<Candidate> forward(Entity v, int face, int region, const Vec3& n,
                                   const std::set<Entity>& excluded) const {
    std::vector<Entity> path{v};
    Vec3 dir = -n;
    Entity cur = v;
    for (int step = 0; step < options_.through + 1; ++step) {
      Entity via;
      Entity j = bestAligned(mesh_, cur, dir, path, &via, walk(face, region));
      if (!j.valid()) return std::nullopt;
      path.push_back(j);
      int jd = mesh_.classification(j).dim, ed = mesh_.classification(via).dim;
      if (jd != 3 && jd < ed && !excluded.count(j)) {
        // Geometric test (11.3-11.5): a model face at j whose outward normal is within
        // alpha of the reverse of n; the best opposed one is the opposite face.
        int best = -1;
        double bestDot = 0;
        for (int g : topo_.facesAt(mesh_.classification(j))) {
          if (!facesRegion(g, face, region)) continue;
          // (Seen from the region walked: an interface has a tet on either side.)
          Vec3 ng = outwardNormal(mesh_, j, g, interfaceRegion(g, walkRegion(face, region)));
          if (ng.squaredNorm() == 0) continue;
          double d = ng.dot(n);
          if (d <= -cosTol_ && (best < 0 || d < bestDot)) {
            bestDot = d;
            best = g;
          }
        }
        if (best >= 0) return Candidate{j, best, path};
      }
      cur = j;
    }
    return std::nullopt;
  }

  // Boundary search (11.2.2): descent on the distance to x over the edge- and
  // face-connected neighbours on the closure of model face g.
  Entity boundary(Entity start, int g, const Vec3& x) const {
    Entity cur = start;
    double d = (mesh_.point(cur) - x).squaredNorm();
    for (int step = 0; step < options_.maxBoundarySteps; ++step) {
      Entity best;
      double bestD = d;
      auto consider = [&](Entity j) {
        double dj = (mesh_.point(j) - x).squaredNorm();
        if (dj < bestD || (dj == bestD && best.valid() && j < best)) {
          bestD = dj;
          best = j;
        }
      };
      for (Entity e : mesh_.up(cur)) {
        if (!topo_.onClosure(mesh_.classification(e), g)) continue;
        Entity j = otherVertex(mesh_, e, cur);
        if (topo_.onClosure(mesh_.classification(j), g)) consider(j);
        // Face-connected neighbours through the faces of g on this edge.
        for (Entity f : mesh_.up(e)) {
          if (mesh_.classification(f) != EntityId{2, g}) continue;
          Entity far = thirdVertex(mesh_, f, cur, j);
          Entity opp = mesh_.findEdge(j, far);
          if (!opp.valid()) continue;
          for (Entity f2 : mesh_.up(opp)) {
            if (f2 == f || mesh_.classification(f2) != EntityId{2, g}) continue;
            Entity k = thirdVertex(mesh_, f2, j, far);
            if (k != cur) consider(k);
          }
        }
      }
      if (!best.valid()) break;
      cur = best;
      d = bestD;
    }
    return cur;
  }

  // Reverse search (11.2.3): directional from p to v, then greedy both ways. Returns the
  // vertices from v to p, or an empty path.
  std::vector<Entity> reverse(Entity v, Entity p, int face, int region) const {
    const int limit = options_.through + 1;
    const std::function<bool(Entity)> allowed = walk(face, region);
    {
      std::vector<Entity> path{p};
      Vec3 dir = (mesh_.point(v) - mesh_.point(p)).normalized();
      Entity cur = p;
      for (int step = 0; step < limit && cur != v; ++step) {
        cur = bestAligned(mesh_, cur, dir, path, nullptr, allowed);
        if (!cur.valid()) break;
        path.push_back(cur);
      }
      if (cur == v) return reversed(path);
    }
    auto greedy = [&](Entity from, Entity to) {
      std::vector<Entity> path{from};
      Entity cur = from;
      double d = (mesh_.point(cur) - mesh_.point(to)).squaredNorm();
      for (int step = 0; step < 3 * limit && cur != to; ++step) {
        Entity best;
        double bestD = d;
        for (Entity e : mesh_.up(cur)) {
          if (!allowed(e)) continue;
          Entity j = otherVertex(mesh_, e, cur);
          double dj = (mesh_.point(j) - mesh_.point(to)).squaredNorm();
          if (dj < bestD) {
            bestD = dj;
            best = j;
          }
        }
        if (!best.valid()) break;
        cur = best;
        d = bestD;
        path.push_back(cur);
      }
      if (cur != to) path.clear();
      return path;
    };
    std::vector<Entity> path = greedy(p, v);
    if (!path.empty()) return reversed(path);
    return greedy(v, p);
  }

  // The model entities a path from v to p may run on (Def. 11.3): those of the edges at v
  // that are not on the closure of the reference or the opposite face.
  // Only in the region the search walks (a vertex on the rim of a face may have edges into
  // a neighbouring solid, and a path there is no path through this one).
  std::vector<EntityId> pathEntities(Entity v, int face, int oppositeFace, int region) const {
    std::set<EntityId> out;
    const int r = walkRegion(face, region);
    for (Entity e : mesh_.up(v)) {
      EntityId c = mesh_.classification(e);
      if (c.dim < 3 && (topo_.onClosure(c, face) || topo_.onClosure(c, oppositeFace))) continue;
      if (c.dim == 3 && r >= 0 && c.tag != r) continue;
      out.insert(c);
    }
    return {out.begin(), out.end()};
  }

  // Completes one entry given its opposite vertex: the shortest path on an allowed entity
  // (at most maxEdges edges), preferring the path the searches found when equally short.
  bool complete(OppositeVertex& ov, const std::vector<Entity>& found, int maxEdges) const {
    int bestLen = maxEdges + 1;
    EntityId bestOn;
    std::vector<Entity> bestPath;
    if (!found.empty()) {
      EntityId on = mesh_.classification(mesh_.findEdge(found[0], found[1]));
      bool uniform = on.dim > 0;
      for (size_t i = 1; i + 1 < found.size() && uniform; ++i)
        uniform = mesh_.classification(mesh_.findEdge(found[i], found[i + 1])) == on;
      if (uniform && !(on.dim < 3 && (topo_.onClosure(on, ov.face) ||
                                      topo_.onClosure(on, ov.oppositeFace))) &&
          !(on.dim == 3 && walkRegion(ov.face, ov.region) >= 0 && on.tag != walkRegion(ov.face, ov.region))) {
        bestLen = int(found.size()) - 1;
        bestOn = on;
        bestPath = found;
      }
    }
    for (EntityId on : pathEntities(ov.vertex, ov.face, ov.oppositeFace, ov.region)) {
      std::vector<Entity> p = shortestPath(mesh_, ov.vertex, ov.opposite, on, bestLen - 1);
      if (!p.empty()) {
        bestLen = int(p.size()) - 1;
        bestOn = on;
        bestPath = std::move(p);
      }
    }
    if (bestPath.empty()) return false;
    ov.path = std::move(bestPath);
    ov.pathEntity = bestOn;
    ov.shortest = bestLen;
    return true;
  }

  OppositeVertex search(Entity v, int face, int region) const {
    OppositeVertex ov;
    ov.vertex = v;
    ov.face = face;
    ov.region = region;
    Vec3 n = modelNormal(v, face, region);
    if (n.squaredNorm() == 0) return ov;
    std::set<Entity> excluded;
    for (int attempt = 0; attempt <= options_.maxRetries; ++attempt) {
      std::optional<Candidate> c = forward(v, face, region, n, excluded);
      if (!c) return ov;
      Entity p = boundary(c->vertex, c->face, mesh_.point(v));
      bool spurious = p == v || (c->face != face && topo_.onClosure(mesh_.classification(p), face)) ||
                      (c->face == face && mesh_.findEdge(v, p).valid());
      if (spurious) {
        excluded.insert(c->vertex);
        continue;
      }
      ov.opposite = p;
      ov.oppositeFace = c->face;
      std::vector<Entity> found = p == c->vertex ? c->path : reverse(v, p, face, region);
      if (!complete(ov, found, options_.through + 1)) ov.opposite = Entity();
      return ov;
    }
    return ov;
  }

  // Outward model normal of `face` at v (sign from the mesh, so that it points out of the
  // meshed region whatever the face's orientation in the CAD).
  Vec3 modelNormal(Entity v, int face, int region) const {
    Vec3 discrete = outwardNormal(mesh_, v, face, region);
    if (discrete.squaredNorm() == 0) return Vec3::Zero();
    // The vertex's own parameters where they give its location (a mesh read from a file
    // may carry none), else the closest point's.
    const Vec3& x = mesh_.point(v);
    Vec2 uv = mesh_.param(v);
    if (mesh_.classification(v) != EntityId{2, face} ||
        (model_.facePoint(face, uv) - x).norm() > model_.tolerance(EntityId{2, face}))
      uv = model_.closestPointOnFace(face, x, paramGuess(mesh_, v, face)).param;
    Vec3 n = model_.normal(FaceUse{face, +1}, uv);
    if (!std::isfinite(n.x()) || n.squaredNorm() < 0.5) return discrete;
    return n.dot(discrete) < 0 ? Vec3(-n) : n;
  }

  const ModelClosure& topo() const { return topo_; }

  // The regions on the two sides of model face f, if they differ (an interface); else
  // none (one region, or an embedded face).
  std::vector<int> interfaceRegions(int f) const {
    std::optional<int> a = model_.regionOf({f, -1}), b = model_.regionOf({f, +1});
    if (a && b && *a != *b) return {std::min(*a, *b), std::max(*a, *b)};
    return {};
  }
  // The edges a search from `face` (from the side of `region` if it is an interface) may
  // walk: those in the region the face bounds, or on its boundary. (A vertex on the rim of
  // a face also has edges into a neighbouring solid; a walk there would find that solid's
  // walls.) Faces that bound no region, or one region twice, walk anywhere.
  std::function<bool(Entity)> walk(int face, int region) const {
    const int r = walkRegion(face, region);
    if (r < 0) return [](Entity) { return true; };
    return [this, r](Entity e) {
      EntityId c = mesh_.classification(e);
      if (c.dim == 3) return c.tag == r;
      if (c.dim == 2) return model_.regionOf({c.tag, -1}) == r || model_.regionOf({c.tag, +1}) == r;
      return true;
    };
  }

  // True if face g bounds the region a search from `face` (side `region`) walks in, or
  // that region is not one.
  bool facesRegion(int g, int face, int region) const {
    int r = walkRegion(face, region);
    return r < 0 || model_.regionOf({g, -1}) == r || model_.regionOf({g, +1}) == r;
  }
  // The region a search from `face` (side `region`) walks in, or -1 for anywhere.
  int walkRegion(int face, int region) const {
    if (region >= 0) return region;
    std::optional<int> a = model_.regionOf({face, -1}), b = model_.regionOf({face, +1});
    if (a && b) return -1;  // embedded (an interface has its region)
    return a ? *a : b ? *b : -1;
  }

  // `region` where face g is an interface it bounds (the side to look from), else -1.
  int interfaceRegion(int g, int region) const {
    if (region < 0) return -1;
    std::vector<int> r = interfaceRegions(g);
    return std::find(r.begin(), r.end(), region) != r.end() ? region : -1;
  }

 private:
  static std::vector<Entity> reversed(std::vector<Entity> p) {
    std::reverse(p.begin(), p.end());
    return p;
  }

  const Mesh& mesh_;
  const model::Model& model_;
  ModelClosure topo_;
  const OppositeOptions& options_;
  double cosTol_;
};

}  // namespace

OppositeSearch findOppositeVertices(const Mesh& mesh, const model::Model& model,
                                    const OppositeOptions& options) {
  Searcher searcher(mesh, model, options);
  const ModelClosure& topo = searcher.topo();
  std::set<int> wanted(options.faces.begin(), options.faces.end());
  OppositeSearch out;
  std::map<std::pair<int, int>, size_t> at;  // (vertex index, face) -> entry
  for (int i = 0; i < mesh.capacity(Topo::Vertex); ++i) {
    Entity v{Topo::Vertex, i};
    if (!mesh.alive(v) || mesh.classification(v).dim == 3) continue;
    for (int face : topo.facesAt(mesh.classification(v))) {
      if (!wanted.empty() && !wanted.count(face)) continue;
      // A face between two regions is searched from each side.
      std::vector<int> regions = searcher.interfaceRegions(face);
      if (regions.empty()) regions.push_back(-1);
      for (int region : regions) {
        if (region < 0) at[{i, face}] = out.vertices.size();
        out.vertices.push_back(searcher.search(v, face, region));
      }
    }
  }
  // Neighbour completion: a vertex without an opposite vertex whose edge neighbours on the
  // closure of the face all have one takes the closest of theirs.
  for (OppositeVertex& ov : out.vertices) {
    if (ov.opposite.valid()) continue;
    Entity best;
    int bestFace = -1;
    double bestD = 1e300;
    bool all = true;
    int neighbours = 0;
    for (Entity e : mesh.up(ov.vertex)) {
      if (!topo.onClosure(mesh.classification(e), ov.face)) continue;
      Entity j = otherVertex(mesh, e, ov.vertex);
      auto it = at.find({j.index, ov.face});
      if (it == at.end()) continue;
      const OppositeVertex& nb = out.vertices[it->second];
      ++neighbours;
      if (!nb.opposite.valid() || nb.completed) {
        all = false;
        break;
      }
      double d = (mesh.point(nb.opposite) - mesh.point(ov.vertex)).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best = nb.opposite;
        bestFace = nb.oppositeFace;
      }
    }
    if (!all || neighbours == 0 || !best.valid()) continue;
    ov.opposite = best;
    ov.oppositeFace = bestFace;
    if (searcher.complete(ov, {}, options.through + 1)) {
      ov.completed = true;
    } else {
      ov.opposite = Entity();
      ov.oppositeFace = -1;
    }
  }
  for (const OppositeVertex& ov : out.vertices) {
    if (!ov.opposite.valid()) continue;
    ++out.withOpposite;
    out.completed += ov.completed;
    out.deficient += ov.deficient(options.through);
    out.minThrough = out.withOpposite == 1 ? ov.shortest : std::min(out.minThrough, ov.shortest);
  }
  return out;
}

}  // namespace galm::thin
