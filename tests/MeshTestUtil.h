#pragma once
/// \file MeshTestUtil.h
/// Small hand-built meshes shared by the mesh database tests.

#include <algorithm>
#include <vector>

#include "mesh/Mesh.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"

namespace galm::mesh::test {

inline constexpr EntityId kR0{3, 0};  ///< the model region
inline constexpr EntityId kR1{3, 1};  ///< a second model region
inline constexpr EntityId kF0{2, 0};  ///< the closed boundary face
inline constexpr EntityId kF1{2, 1};  ///< a second model face
inline constexpr EntityId kE0{1, 0};  ///< a model edge
inline constexpr EntityId kE1{1, 1};  ///< a second model edge

/// Vertex handles of a list, by creation order.
inline std::vector<Entity> makeVertices(Mesh& mesh, const std::vector<Vec3>& points,
                                        EntityId on) {
  std::vector<Entity> out;
  for (const Vec3& p : points) out.push_back(mesh.createVertex(p, on));
  return out;
}

/// Builds tets (4 vertex indices each) inside `region`, then classifies every face with one
/// region on `face`, with its edges and vertices (a closed 2-manifold boundary is assumed).
inline std::vector<Entity> buildClosedTets(Mesh& mesh, const std::vector<Entity>& v,
                                           const std::vector<std::array<int, 4>>& tets,
                                           EntityId region = kR0, EntityId face = kF0) {
  std::vector<Entity> out;
  for (auto& t : tets) {
    Entity vs[4] = {v[t[0]], v[t[1]], v[t[2]], v[t[3]]};
    out.push_back(mesh.buildEntity(Topo::Tet, region, vs));
  }
  for (Entity f : mesh.entities(2)) {
    if (mesh.up(f).size() != 1) continue;
    mesh.reclassify(f, face);
    for (Entity e : mesh.downs(f)) mesh.reclassify(e, face);
    for (Entity x : mesh.vertices(f)) mesh.reclassify(x, face);
  }
  return out;
}

/// A mesh snapshot for "unchanged" checks: counts, connectivity, classification, points.
struct Snapshot {
  std::vector<std::vector<int32_t>> data;
  std::vector<double> coords;
  bool operator==(const Snapshot&) const = default;
};

/// Records everything observable about a mesh.
inline Snapshot snapshot(const Mesh& mesh) {
  Snapshot s;
  for (int t = 0; t < kTopoCount; ++t) {
    Topo topo = Topo(t);
    std::vector<int32_t> d{mesh.count(topo), mesh.capacity(topo)};
    for (int32_t i = 0; i < mesh.capacity(topo); ++i) {
      Entity e{topo, i};
      d.push_back(mesh.alive(e));
      if (!mesh.alive(e)) continue;
      EntityId on = mesh.classification(e);
      d.push_back(on.dim);
      d.push_back(on.tag);
      for (Entity v : mesh.vertices(e)) d.push_back(v.index);
      if (t > 0)
        for (Entity x : mesh.downs(e)) d.push_back(x.index);
      std::vector<Entity> up(mesh.up(e).begin(), mesh.up(e).end());
      for (Entity u : up) {
        d.push_back(int(u.topo));
        d.push_back(u.index);
      }
      if (topo == Topo::Vertex) {
        for (int k = 0; k < 3; ++k) s.coords.push_back(mesh.point(e)[k]);
        for (int k = 0; k < 2; ++k) s.coords.push_back(mesh.param(e)[k]);
      }
    }
    s.data.push_back(d);
  }
  return s;
}

/// The largest dihedral angle (degrees) over the mesh's tets.
inline double maxDihedral(const Mesh& m) {
  double worst = 0;
  for (Entity t : m.entities(3)) {
    auto v = m.vertices(t);
    double a[6];
    tetDihedralAngles(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]), a);
    worst = std::max(worst, *std::max_element(a, a + 6));
  }
  return worst;
}

}  // namespace galm::mesh::test
