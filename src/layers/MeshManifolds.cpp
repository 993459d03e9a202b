#include "layers/MeshManifolds.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/Check.h"
#include "common/Parallel.h"

namespace galm::layers {

using mesh::Entity;
using mesh::Topo;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Position (0..2) of `vertex` in the triangle's canonical vertex order, or -1.
int slotOf(const mesh::EntityList& verts, Entity vertex) {
  for (int i = 0; i < 3; ++i) {
    if (verts[i] == vertex) return i;
  }
  return -1;
}

/// The loop of a face use read from `vertex` (5.4 step 4): [vertex, after, before]. Side
/// +1 follows the canonical order, side -1 runs against it.
struct UseLoop {
  Entity after;   ///< end of M_0 (the edge the use leaves the vertex by)
  Entity before;  ///< start of M_2 (the edge the use arrives at the vertex by)
};

UseLoop loopAt(const mesh::Mesh& mesh, Entity vertex, MeshFaceUse use) {
  auto verts = mesh.vertices(use.face);
  int k = slotOf(verts, vertex);
  GALM_CHECK(k >= 0, "face use does not contain the vertex");
  Entity next = verts[(k + 1) % 3];
  Entity prev = verts[(k + 2) % 3];
  return use.side > 0 ? UseLoop{next, prev} : UseLoop{prev, next};
}

/// The side from which `tri` runs along the directed edge from -> to.
int sideTraversing(const mesh::Mesh& mesh, Entity tri, Entity from, Entity to) {
  auto verts = mesh.vertices(tri);
  int k = slotOf(verts, from);
  GALM_CHECK(k >= 0 && slotOf(verts, to) >= 0, "triangle does not contain the edge");
  return verts[(k + 1) % 3] == to ? +1 : -1;
}

/// Triangles classified on model faces around an edge (in a volume mesh, up(edge) also
/// holds interior triangles, which are no face uses).
std::vector<Entity> boundaryTrianglesOf(const mesh::Mesh& mesh, Entity edge) {
  std::vector<Entity> result;
  for (Entity f : mesh.up(edge)) {
    if (f.topo == Topo::Triangle && mesh.classification(f).dim == 2) result.push_back(f);
  }
  std::sort(result.begin(), result.end());
  return result;
}

/// The use adjacent to `use` across its edge {vertex, other}, which `use` runs along as
/// `arrive ? other -> vertex : vertex -> other`. The adjacent use must run along it the
/// other way (5.4: adjacent uses use the common edge in opposite directions). The cases of
/// Fig. 5.6 are told apart by the number of other boundary triangles on the edge rather
/// than by the edge's classification, which gives the same answer on a valid mesh (one on a
/// model face or a 2-manifold model edge, several on a non-manifold edge, none on a free
/// edge) and also handles seams, where a model edge is used twice by one face.
MeshFaceUse adjacentUse(const mesh::Mesh& mesh, Entity vertex, MeshFaceUse use, Entity other,
                        bool arrive) {
  Entity edge = mesh.findEdge(vertex, other);
  GALM_CHECK(edge.valid(), "face use edge missing from the mesh");
  Entity from = arrive ? vertex : other;  // direction the adjacent use must run along
  Entity to = arrive ? other : vertex;
  // The cases of none or one other boundary triangle (nearly every edge) without building
  // the sorted list below: this runs for every edge of the layered surface.
  Entity only;
  int others = 0;
  for (Entity f : mesh.up(edge))
    if (f.topo == Topo::Triangle && f != use.face && mesh.classification(f).dim == 2) only = f, ++others;
  if (others == 0) return {use.face, -use.side};
  if (others == 1) return {only, sideTraversing(mesh, only, from, to)};
  std::vector<MeshFaceUse> choices;
  for (Entity tri : boundaryTrianglesOf(mesh, edge)) {
    if (tri == use.face) continue;
    choices.push_back({tri, sideTraversing(mesh, tri, from, to)});
  }
  // Fig. 5.6d: a free edge of an embedded face; the manifold wraps round to the use mate.
  if (choices.empty()) return {use.face, -use.side};
  // Fig. 5.6b: on a model face or a 2-manifold model edge there is exactly one choice.
  if (choices.size() == 1) return choices.front();
  // Fig. 5.6c: a non-manifold model edge. The radially closest use on the region side of
  // the current one bounds the same wedge of space; the dihedral angle from the current use
  // (not the angle between the faces' natural normals) orders the uses radially.
  MeshFaceUse best{};
  double bestAngle = 1e300;
  for (const MeshFaceUse& c : choices) {
    double a = faceUseDihedral(mesh, vertex, use, c);
    if (a < bestAngle) {  // strict: ties keep the smaller (triangle, side)
      bestAngle = a;
      best = c;
    }
  }
  return best;
}

/// Corner angle of a triangle at one of its vertices (for the bisection of 5.5).
double cornerAngle(const mesh::Mesh& mesh, Entity vertex, Entity tri) {
  auto verts = mesh.vertices(tri);
  int k = slotOf(verts, vertex);
  Vec3 a = mesh.point(verts[(k + 1) % 3]) - mesh.point(vertex);
  Vec3 b = mesh.point(verts[(k + 2) % 3]) - mesh.point(vertex);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

FaceUseSubset makeSubset(const MeshManifold& manifold, int manifoldIndex) {
  FaceUseSubset s;
  s.vertex = manifold.vertex;
  s.manifold = manifoldIndex;
  return s;
}

}  // namespace

FaceUse modelUseOf(const mesh::Mesh& mesh, MeshFaceUse use) {
  EntityId on = mesh.classification(use.face);
  GALM_CHECK(on.dim == 2, "mesh face use not classified on a model face");
  return FaceUse{on.tag, use.side};
}

bool isCandidateUse(const mesh::Mesh& mesh, const model::Model& model, MeshFaceUse use,
                    const UsablePredicate& usable) {
  if (!use.face.valid() || use.face.topo != Topo::Triangle) return false;
  if (mesh.classification(use.face).dim != 2) return false;
  FaceUse m = modelUseOf(mesh, use);
  if (!model.regionOf(m)) return false;  // 5.4 step 1: the side must bound a region
  return !usable || usable(m);
}

double faceUseDihedral(const mesh::Mesh& mesh, Entity vertex, MeshFaceUse a, MeshFaceUse b) {
  // A use and its mate are folded back onto each other: the region wraps all the way round
  // (the free edge of an embedded face), which makes the edge maximally convex.
  if (a.face == b.face) return kTwoPi;
  auto va = mesh.vertices(a.face);
  auto vb = mesh.vertices(b.face);
  int ka = slotOf(va, vertex);
  GALM_CHECK(ka >= 0 && slotOf(vb, vertex) >= 0, "face uses do not share the vertex");
  Entity shared{}, thirdA{}, thirdB{};
  for (int i = 1; i < 3; ++i) {
    Entity w = va[(ka + i) % 3];
    if (slotOf(vb, w) >= 0) shared = w;
  }
  GALM_CHECK(shared.valid(), "face uses share no edge at the vertex");
  for (Entity w : va) {
    if (w != vertex && w != shared) thirdA = w;
  }
  for (Entity w : vb) {
    if (w != vertex && w != shared) thirdB = w;
  }
  // Work in the plane normal to the edge: a's half-plane is the direction pa, the region
  // side of a is its use normal na (perpendicular to both the edge and pa). The angle from
  // pa turning towards na until b's half-plane is the unique angle of Fig. 5.7. atan2 gives
  // it without the acos ill-conditioning near 0 and pi.
  const Vec3& x0 = mesh.point(vertex);
  Vec3 t = (mesh.point(shared) - x0).normalized();
  auto halfPlane = [&](Entity third) {
    Vec3 p = mesh.point(third) - x0;
    return Vec3(p - p.dot(t) * t);
  };
  Vec3 pa = halfPlane(thirdA);
  Vec3 pb = halfPlane(thirdB);
  Vec3 na = normalOf(mesh, a);
  double angle = std::atan2(pb.dot(na), pb.dot(pa.normalized()));
  if (angle <= 0.0) angle += kTwoPi;  // (0, 2pi]: coincident half-planes count as folded
  return angle;
}

Entity nextEdgeOf(const mesh::Mesh& mesh, Entity vertex, MeshFaceUse use) {
  return mesh.findEdge(loopAt(mesh, vertex, use).before, vertex);
}

MeshFaceUse nextUseOf(const mesh::Mesh& mesh, Entity vertex, MeshFaceUse use) {
  return adjacentUse(mesh, vertex, use, loopAt(mesh, vertex, use).before, /*arrive=*/true);
}

std::vector<MeshManifold> findMeshManifolds(const mesh::Mesh& mesh, const model::Model& model,
                                            Entity vertex, const UsablePredicate& usable) {
  // Step 1: candidate uses, sorted by (triangle, side) so that step 2's choice is the
  // smallest unassigned one.
  std::vector<MeshFaceUse> candidates;
  for (Entity tri : mesh.computeAdjacent(vertex, 2)) {
    if (tri.topo != Topo::Triangle || mesh.classification(tri).dim != 2) continue;
    for (int side : {-1, +1}) {
      MeshFaceUse u{tri, side};
      if (isCandidateUse(mesh, model, u, usable)) candidates.push_back(u);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> assigned(candidates.size(), 0);
  auto indexOf = [&](const MeshFaceUse& u) -> int {
    auto it = std::lower_bound(candidates.begin(), candidates.end(), u);
    return it != candidates.end() && *it == u ? int(it - candidates.begin()) : -1;
  };
  // A use may join the manifold being built only if it is a free candidate; anything else
  // (no layers, no region, or already taken, which a valid mesh never produces) ends an
  // open run rather than looping or stealing a use from another manifold.
  auto takeable = [&](const MeshFaceUse& u) {
    if (!u.face.valid()) return false;
    int i = indexOf(u);
    return i >= 0 && !assigned[i];
  };

  std::vector<MeshManifold> manifolds;
  for (size_t s = 0; s < candidates.size(); ++s) {
    if (assigned[s]) continue;
    // Steps 2-3.
    MeshManifold m;
    m.vertex = vertex;
    m.closed = false;
    const MeshFaceUse start = candidates[s];
    assigned[s] = 1;
    m.uses.push_back(start);
    // Steps 4-7: walk forward until back at the start.
    MeshFaceUse cur = start;
    for (size_t guard = 0; guard <= candidates.size(); ++guard) {
      MeshFaceUse nxt = nextUseOf(mesh, vertex, cur);
      if (nxt == start) {
        m.closed = true;
        break;
      }
      if (!takeable(nxt)) break;
      assigned[indexOf(nxt)] = 1;
      m.uses.push_back(nxt);
      cur = nxt;
    }
    if (!m.closed) {
      // The run is open: walk backward from the start too, so that the manifold is the
      // whole run and its order does not depend on where inside the run it was entered.
      std::vector<MeshFaceUse> back;
      cur = start;
      for (size_t guard = 0; guard <= candidates.size(); ++guard) {
        MeshFaceUse prv =
            adjacentUse(mesh, vertex, cur, loopAt(mesh, vertex, cur).after, /*arrive=*/false);
        if (!takeable(prv)) break;
        assigned[indexOf(prv)] = 1;
        back.push_back(prv);
        cur = prv;
      }
      m.uses.insert(m.uses.begin(), back.rbegin(), back.rend());
    }
    manifolds.push_back(std::move(m));
  }
  return manifolds;
}

std::vector<double> manifoldDihedrals(const mesh::Mesh& mesh, const MeshManifold& manifold) {
  std::vector<double> angles;
  const auto& u = manifold.uses;
  for (size_t i = 0; i + 1 < u.size(); ++i) {
    angles.push_back(faceUseDihedral(mesh, manifold.vertex, u[i], u[i + 1]));
  }
  if (manifold.closed && u.size() >= 2) {
    angles.push_back(faceUseDihedral(mesh, manifold.vertex, u.back(), u.front()));
  }
  return angles;
}

std::vector<FaceUseSubset> findFaceUseSubsets(const mesh::Mesh& mesh,
                                              const MeshManifold& manifold, int manifoldIndex,
                                              const SubsetOptions& options) {
  const auto& uses = manifold.uses;
  const int n = int(uses.size());
  std::vector<FaceUseSubset> subsets;
  if (n == 0) return subsets;
  std::vector<double> angles = manifoldDihedrals(mesh, manifold);
  std::vector<int> convex;  // i: the edge between uses i and i+1 (mod n) is convex
  for (int i = 0; i < int(angles.size()); ++i) {
    if (angles[i] > options.convexEpsilon) convex.push_back(i);
  }
  // Appends uses first..last (cyclically, inclusive) as one subset.
  auto addRun = [&](int first, int count) {
    FaceUseSubset s = makeSubset(manifold, manifoldIndex);
    for (int k = 0; k < count; ++k) s.uses.push_back(uses[(first + k) % n]);
    subsets.push_back(std::move(s));
  };

  if (!manifold.closed || angles.size() < size_t(n)) {
    // An open run: its two ends already bound subsets; each convex edge adds a split.
    int first = 0;
    for (int c : convex) {
      addRun(first, c + 1 - first);
      first = c + 1;
    }
    addRun(first, n - first);
    return subsets;
  }
  if (convex.empty()) {  // Fig. 5.8a: one growth curve sees every use
    addRun(0, n);
    return subsets;
  }
  if (convex.size() == 1) {
    // Fig. 5.8d: one convex edge cannot be split on its own, so the manifold is bisected:
    // the uses on either side of the convex edge. Halving the angle the uses subtend at the
    // vertex (rather than their count) keeps each growth curve near the middle of its
    // faces on graded meshes.
    int first = (convex[0] + 1) % n;
    if (n == 1) {
      addRun(first, 1);
      return subsets;
    }
    std::vector<double> cumulative(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
      cumulative[k + 1] =
          cumulative[k] + cornerAngle(mesh, manifold.vertex, uses[(first + k) % n].face);
    }
    const double half = 0.5 * cumulative[n];
    int split = 1;
    for (int m = 2; m < n; ++m) {
      if (std::abs(cumulative[m] - half) < std::abs(cumulative[split] - half)) split = m;
    }
    addRun(first, split);
    addRun((first + split) % n, n - split);
    return subsets;
  }
  // Fig. 5.8b,c: the uses between consecutive convex edges share one growth curve.
  for (size_t j = 0; j < convex.size(); ++j) {
    int from = convex[j];
    int to = convex[(j + 1) % convex.size()];
    int count = ((to - from) % n + n) % n;
    addRun((from + 1) % n, count);
  }
  return subsets;
}

std::vector<FaceUseSubset> growthCurveSubsets(const mesh::Mesh& mesh, const model::Model& model,
                                              Entity vertex, const UsablePredicate& usable,
                                              const SubsetOptions& options) {
  std::vector<FaceUseSubset> result;
  auto manifolds = findMeshManifolds(mesh, model, vertex, usable);
  for (int i = 0; i < int(manifolds.size()); ++i) {
    auto subsets = findFaceUseSubsets(mesh, manifolds[i], i, options);
    result.insert(result.end(), subsets.begin(), subsets.end());
  }
  return result;
}

std::vector<FaceUseSubset> growthCurveSubsetsOfMesh(const mesh::Mesh& mesh,
                                                    const model::Model& model,
                                                    const UsablePredicate& usable,
                                                    const SubsetOptions& options) {
  // Mark the vertices of candidate uses first, then visit them by index, so the output
  // order does not depend on the triangle order. Both passes in parallel chunks (the
  // model's queries are thread-safe; Model.h), each chunk's subsets joined in order.
  const std::vector<Entity> triangles = mesh.entities(2);
  std::vector<char> candidate(triangles.size(), 0);
  parallelFor(triangles.size(), 4096, [&](size_t i) {
    const Entity tri = triangles[i];
    candidate[i] = tri.topo == Topo::Triangle && mesh.classification(tri).dim == 2 &&
                   (isCandidateUse(mesh, model, {tri, +1}, usable) || isCandidateUse(mesh, model, {tri, -1}, usable));
  });
  std::vector<char> layered(size_t(mesh.capacity(Topo::Vertex)), 0);
  for (size_t i = 0; i < triangles.size(); ++i)
    if (candidate[i])
      for (Entity v : mesh.vertices(triangles[i])) layered[size_t(v.index)] = 1;
  constexpr size_t kVerticesPerChunk = 2048;
  std::vector<std::vector<FaceUseSubset>> subsetsOfChunk((layered.size() + kVerticesPerChunk - 1) / kVerticesPerChunk);
  parallelChunks(layered.size(), kVerticesPerChunk, [&](size_t begin, size_t end) {
    std::vector<FaceUseSubset>& out = subsetsOfChunk[begin / kVerticesPerChunk];
    for (size_t i = begin; i < end; ++i) {
      if (!layered[i]) continue;
      auto subsets = growthCurveSubsets(mesh, model, Entity{Topo::Vertex, int(i)}, usable, options);
      out.insert(out.end(), std::make_move_iterator(subsets.begin()), std::make_move_iterator(subsets.end()));
    }
  });
  std::vector<FaceUseSubset> result;
  size_t total = 0;
  for (const auto& chunk : subsetsOfChunk) total += chunk.size();
  result.reserve(total);
  for (auto& chunk : subsetsOfChunk) result.insert(result.end(), std::make_move_iterator(chunk.begin()), std::make_move_iterator(chunk.end()));
  return result;
}

}  // namespace galm::layers
