#include "surface/GmshBaseline.h"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <map>
#include <utility>

#include "common/Error.h"
#include "surface/GmshSession.h"
#include "surface/SurfaceMesher.h"

namespace galm::surface {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

size_t countElements(int dim, int type) {
  std::vector<int> types;
  std::vector<std::vector<size_t>> tags, nodes;
  gmsh::model::mesh::getElements(types, tags, nodes, dim, -1);
  size_t n = 0;
  for (size_t k = 0; k < types.size(); ++k)
    if (types[k] == type) n += tags[k].size();
  return n;
}

size_t countElementsOf(int dim, int tag) {
  std::vector<int> types;
  std::vector<std::vector<size_t>> tags, nodes;
  gmsh::model::mesh::getElements(types, tags, nodes, dim, tag);
  size_t n = 0;
  for (const auto& t : tags) n += t.size();
  return n;
}

// Sum of the absolute volumes of the tets of the current model (overlapping or inverted
// layers show as a total that differs from the region's).
double tetVolume() {
  std::vector<size_t> nodeTags;
  std::vector<double> xyz, uv;
  gmsh::model::mesh::getNodes(nodeTags, xyz, uv, -1, -1, true, false);
  std::map<size_t, size_t> at;
  for (size_t i = 0; i < nodeTags.size(); ++i) at[nodeTags[i]] = i;
  auto point = [&](size_t tag) {
    const size_t i = at.at(tag);
    return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  };
  std::vector<size_t> tags, nodes;
  gmsh::model::mesh::getElementsByType(4, tags, nodes, -1);
  double v = 0;
  for (size_t k = 0; k + 3 < nodes.size(); k += 4) {
    const Vec3 a = point(nodes[k]);
    const Vec3 b = point(nodes[k + 1]) - a, c = point(nodes[k + 2]) - a,
               d = point(nodes[k + 3]) - a;
    v += std::abs(b.dot(c.cross(d)));
  }
  return v / 6;
}

using Triangle = std::array<int, 3>;

// Orients each connected sheet of triangles consistently across shared edges, then so
// that the signed volume it encloses is positive: normals point away from the enclosed
// body, i.e. into the fluid around it (Gmsh extrudes along the normals).
void orientOutwards(std::vector<Triangle>& tris, const mesh::Mesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> edge2tris;  // undirected edge
  for (int t = 0; t < int(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = tris[t][k], b = tris[t][(k + 1) % 3];
      edge2tris[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  auto hasDirected = [&](const Triangle& t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int> sheet(tris.size(), -1);
  for (int seed = 0; seed < int(tris.size()); ++seed) {
    if (sheet[seed] >= 0) continue;
    std::vector<int> members;
    std::deque<int> queue{seed};
    sheet[seed] = seed;
    while (!queue.empty()) {
      int t = queue.front();
      queue.pop_front();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        int a = tris[t][k], b = tris[t][(k + 1) % 3];
        for (int n : edge2tris[{std::min(a, b), std::max(a, b)}]) {
          if (sheet[n] >= 0) continue;
          // A consistent neighbour runs the shared edge the other way.
          if (hasDirected(tris[n], a, b)) std::swap(tris[n][1], tris[n][2]);
          sheet[n] = seed;
          queue.push_back(n);
        }
      }
    }
    double volume = 0;
    for (int t : members) {
      const Vec3 &p = mesh.point({mesh::Topo::Vertex, tris[t][0]}),
                 &q = mesh.point({mesh::Topo::Vertex, tris[t][1]}),
                 &r = mesh.point({mesh::Topo::Vertex, tris[t][2]});
      volume += p.dot(q.cross(r));
    }
    if (volume < 0)
      for (int t : members) std::swap(tris[t][1], tris[t][2]);
  }
}

// Adds one discrete surface holding `tris` and the nodes of theirs not added yet.
void addDiscreteSurface(int tag, const std::vector<Triangle>& tris, const mesh::Mesh& mesh,
                        std::vector<bool>& added) {
  gmsh::model::addDiscreteEntity(2, tag);
  std::vector<size_t> nodeTags, elementNodes, elementTags;
  std::vector<double> coords;
  for (const Triangle& t : tris)
    for (int v : t) {
      elementNodes.push_back(size_t(v) + 1);
      if (added[v]) continue;
      added[v] = true;
      nodeTags.push_back(size_t(v) + 1);
      const Vec3& p = mesh.point({mesh::Topo::Vertex, v});
      coords.insert(coords.end(), {p.x(), p.y(), p.z()});
    }
  gmsh::model::mesh::addNodes(2, tag, nodeTags, coords);
  gmsh::model::mesh::addElementsByType(tag, 2, elementTags, elementNodes);
}

// Options this baseline changes, put back when it ends (later sessions mesh from scratch).
struct LayerOptionsGuard {
  ~LayerOptionsGuard() {
    try {
      gmsh::option::setNumber("Mesh.MeshOnlyEmpty", 0);
      gmsh::option::setNumber("Geometry.ExtrudeReturnLateralEntities", 1);
    } catch (...) {
    }
  }
};
}  // namespace

BaselineResult meshWithGmshAlone(const model::Model& model, double size) {
  GmshSession session;
  importModel(model);
  gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", size / 20.0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  BaselineResult r;
  auto t0 = std::chrono::steady_clock::now();
  gmsh::model::mesh::generate(2);
  r.surfaceSeconds = since(t0);
  session.throwIfGmshFailed(model.sourceName() + ": Gmsh baseline surface mesh");
  t0 = std::chrono::steady_clock::now();
  gmsh::model::mesh::generate(3);
  r.volumeSeconds = since(t0);
  session.throwIfGmshFailed(model.sourceName() + ": Gmsh baseline volume mesh");
  r.triangles = countElements(2, 2);
  r.tets = countElements(3, 4);
  return r;
}

LayerBaselineResult layersWithGmsh(const mesh::Mesh& mesh, const std::set<int>& wallFaces,
                                   const std::vector<double>& heights, bool withFill) {
  if (heights.empty()) throwMeshing("Gmsh layer baseline: no layer heights");
  std::vector<Triangle> wall, rest;
  for (mesh::Entity t : mesh.entities(2)) {
    const EntityId on = mesh.classification(t);
    if (on.dim != 2) continue;
    auto v = mesh.vertices(t);
    if (v.size() != 3) continue;
    (wallFaces.count(on.tag) ? wall : rest).push_back({v[0].index, v[1].index, v[2].index});
  }
  if (wall.empty()) throwMeshing("Gmsh layer baseline: no triangle on the wall faces");
  orientOutwards(wall, mesh);

  GmshSession session;
  LayerOptionsGuard restore;
  LayerBaselineResult r;
  r.wallTriangles = wall.size();
  constexpr int kWall = 1, kRest = 2;
  try {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<bool> added(mesh.capacity(mesh::Topo::Vertex), false);
    addDiscreteSurface(kWall, wall, mesh, added);
    if (!rest.empty()) addDiscreteSurface(kRest, rest, mesh, added);
    // Keep the given surface mesh: mesh only the entities the extrusion and fill create.
    gmsh::option::setNumber("Mesh.MeshOnlyEmpty", 1);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.ElementOrder", 1);
    gmsh::option::setNumber("Mesh.RecombineAll", 0);
    gmsh::option::setNumber("Geometry.ExtrudeReturnLateralEntities", 0);
    r.transferSeconds = since(t0);
    session.throwIfGmshFailed("Gmsh layer baseline: discrete surfaces");

    // The boundary layer alone: Gmsh's extrusion along averaged normals, one element per
    // layer, prisms split into tets (recombine = false), then its 2D and 3D meshing.
    t0 = std::chrono::steady_clock::now();
    gmsh::vectorpair out;
    gmsh::model::geo::extrudeBoundaryLayer({{2, kWall}}, out,
                                           std::vector<int>(heights.size(), 1), heights,
                                           /*recombine=*/false);
    gmsh::model::geo::synchronize();
    int top = -1, layerVolume = -1;
    for (const auto& [dim, tag] : out) {
      if (dim == 2 && top < 0) top = tag;
      if (dim == 3 && layerVolume < 0) layerVolume = tag;
    }
    if (top < 0 || layerVolume < 0)
      throwMeshing("Gmsh layer baseline: extrudeBoundaryLayer returned no layer volume");
    gmsh::model::mesh::generate(3);
    r.extrusionSeconds = since(t0);
    session.throwIfGmshFailed("Gmsh layer baseline: extrudeBoundaryLayer");
    r.layerElements = countElementsOf(3, layerVolume);
    if (r.layerElements == 0) throwMeshing("Gmsh layer baseline: the layer volume has no elements");

    // The volume between the layer top and the other faces, Gmsh's default 3D mesher.
    if (!rest.empty() && withFill) {
      t0 = std::chrono::steady_clock::now();
      const int outer = gmsh::model::geo::addSurfaceLoop({kRest});
      const int inner = gmsh::model::geo::addSurfaceLoop({top});
      const int fill = gmsh::model::geo::addVolume({outer, inner});
      gmsh::model::geo::synchronize();
      gmsh::model::mesh::generate(3);
      r.fillSeconds = since(t0);
      session.throwIfGmshFailed("Gmsh layer baseline: volume fill");
      r.fillTets = countElementsOf(3, fill);
      if (countElementsOf(3, layerVolume) != r.layerElements)
        throwMeshing("Gmsh layer baseline: the volume fill changed the layer mesh");
    }
    r.tetVolume = tetVolume();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    session.throwIfGmshFailed("Gmsh layer baseline");
    throwMeshing(std::string("Gmsh layer baseline: ") + e.what());
  } catch (...) {
    session.throwIfGmshFailed("Gmsh layer baseline");
    throwMeshing("Gmsh layer baseline: Gmsh failed");
  }
  return r;
}

}  // namespace galm::surface
