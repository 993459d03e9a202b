#include "surface/SurfaceMesher.h"

#include <gmsh.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "common/Error.h"
#include "surface/CurvatureSizing.h"
#include "surface/GmshNodes.h"
#include "surface/GmshSession.h"

namespace galm::surface {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Per-Gmsh-entity target sizes (dims 0..2) for the size callback: a face's size, and on its
// edges and vertices the smallest size of the faces around them.
std::array<std::vector<double>, 3> sizesByGmshTag(const model::Model& model, const TagMap& map,
                                                  const SurfaceOptions& opt, double global,
                                                  double minSize) {
  std::array<std::vector<double>, 3> sizes;
  CurvatureSizes curved = computeCurvatureSizes(model, opt.elementsPerCircle, minSize, global);
  std::vector<double> faceSize = curved.faces;
  for (auto& [face, h] : opt.faceSizes) {
    if (face < 0 || face >= model.count(2))
      throwInput(model.sourceName() + ": size given for face " + std::to_string(face) +
                 ", but the model has faces 0.." + std::to_string(model.count(2) - 1));
    if (!(h > 0)) throwInput(model.sourceName() + ": size for face " + std::to_string(face) +
                             " must be positive, got " + fmt(h));
    // The user's size, but never coarser than the curvature asks for.
    faceSize[face] = curved.faces[face] < global ? std::min(h, curved.faces[face]) : h;
  }
  std::vector<double> edgeSize = curved.edges;
  for (int e = 0; e < model.count(1); ++e)
    for (int f : model.upward(EntityId{1, e})) edgeSize[e] = std::min(edgeSize[e], faceSize[f]);
  std::vector<double> vertexSize(model.count(0), std::numeric_limits<double>::max());
  for (int v = 0; v < model.count(0); ++v) {
    for (int e : model.upward(EntityId{0, v})) vertexSize[v] = std::min(vertexSize[v], edgeSize[e]);
    if (vertexSize[v] == std::numeric_limits<double>::max()) vertexSize[v] = global;
  }
  const std::vector<double>* byModel[3] = {&vertexSize, &edgeSize, &faceSize};
  for (int dim = 0; dim < 3; ++dim) {
    sizes[dim].assign(map.modelOfGmsh[dim].size(), global);
    for (size_t g = 0; g < map.modelOfGmsh[dim].size(); ++g)
      if (map.modelOfGmsh[dim][g] >= 0) sizes[dim][g] = (*byModel[dim])[map.modelOfGmsh[dim][g]];
  }
  return sizes;
}

// Gmsh orients each face's triangles by its own convention; galm's invariant is that a
// boundary triangle's right-hand normal is the model face's +1 normal. Decide per face by
// a vote over triangles, comparing with the model normal at a node's parameters.
bool faceNeedsFlip(const model::Model& model, const mesh::Mesh& m, int face,
                   const std::vector<std::array<mesh::Entity, 3>>& tris) {
  double vote = 0.0;
  for (const auto& t : tris) {
    const Vec3 &a = m.point(t[0]), &b = m.point(t[1]), &c = m.point(t[2]);
    Vec3 n = (b - a).cross(c - a);
    if (n.squaredNorm() == 0.0) continue;
    // Prefer a node that lies inside the face: its (u, v) are Gmsh's own parameters.
    Vec2 uv;
    bool haveUv = false;
    for (auto v : t)
      if (m.classification(v) == EntityId{2, face}) {
        uv = m.param(v);
        haveUv = true;
        break;
      }
    if (!haveUv) uv = model.closestPointOnFace(face, (a + b + c) / 3.0).param;
    vote += n.normalized().dot(model.normal(FaceUse{face, +1}, uv));
  }
  return vote < 0.0;
}

}  // namespace

mesh::Mesh meshSurface(const model::Model& model, const SurfaceOptions& opt, const Logger& log) {
  GmshSession session;
  TagMap map = importModel(model);
  session.throwIfGmshFailed(model.sourceName() + ": importing the model into Gmsh");

  double global = opt.size > 0 ? opt.size : model.boundingBox().diagonal() / 40.0;
  if (!(global > 0)) throwInput(model.sourceName() + ": the model is empty");
  double hmax = global;
  for (auto& [f, h] : opt.faceSizes) hmax = std::max(hmax, h);
  // hmin bounds curvature sizing; explicit face sizes may go below it.
  const double hmin = opt.minSize > 0 ? opt.minSize : global / 20.0;
  double gmshMin = hmin;
  for (auto& [f, h] : opt.faceSizes) gmshMin = std::min(gmshMin, h);

  gmsh::option::setNumber("Mesh.MeshSizeMax", hmax);
  gmsh::option::setNumber("Mesh.MeshSizeMin", gmshMin);
  // Curvature sizing is galm's own (CurvatureSizing.h), passed through the size callback.
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  // Interior sizes come from the callback alone: extending boundary sizes inwards would
  // spread the small size of one tightly curved edge over the whole of a large face.
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.Algorithm", opt.algorithm);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);

  auto sizes = sizesByGmshTag(model, map, opt, global, hmin);
  gmsh::model::mesh::setSizeCallback([&sizes](int dim, int tag, double, double, double) {
    if (dim >= 0 && dim < 3 && tag >= 0 && size_t(tag) < sizes[dim].size()) return sizes[dim][tag];
    return sizes[2].empty() ? 1e22 : sizes[2][0];
  });

  try {
    gmsh::model::mesh::generate(2);
  } catch (const std::exception& e) {
    throwMeshing(model.sourceName() + ": Gmsh surface meshing failed: " + e.what());
  } catch (...) {
    session.throwIfGmshFailed(model.sourceName() + ": surface meshing");
    throwMeshing(model.sourceName() + ": Gmsh surface meshing failed");
  }
  gmsh::model::mesh::setSizeCallback(nullptr);
  // Gmsh logs the faces it could not mesh as errors but carries on; treat any as failure.
  session.throwIfGmshFailed(model.sourceName() + ": surface meshing");

  mesh::Mesh m;
  std::vector<mesh::Entity> vertexOfNode;
  auto vertexOf = [&](size_t node) -> mesh::Entity {
    if (node >= vertexOfNode.size() || !vertexOfNode[node].valid())
      throwMeshing(model.sourceName() + ": Gmsh element refers to unknown node " +
                   std::to_string(node));
    return vertexOfNode[node];
  };

  // Nodes, entity by entity, so that each vertex is classified on the entity Gmsh put it
  // on, with its parameters there.
  for (int dim = 0; dim <= 2; ++dim)
    for (int tag = 0; tag < model.count(dim); ++tag)
      copyEntityNodes(dim, map.gmshOfModel[dim][tag], EntityId{dim, tag}, m, vertexOfNode);

  // Edges on model edges.
  for (int tag = 0; tag < model.count(1); ++tag) {
    std::vector<int> types;
    std::vector<std::vector<size_t>> elems, nodes;
    gmsh::model::mesh::getElements(types, elems, nodes, 1, map.gmshOfModel[1][tag]);
    for (size_t k = 0; k < types.size(); ++k) {
      if (types[k] != 1) continue;
      for (size_t i = 0; i + 1 < nodes[k].size(); i += 2) {
        mesh::Entity ab[2] = {vertexOf(nodes[k][i]), vertexOf(nodes[k][i + 1])};
        if (ab[0] == ab[1]) continue;  // degenerate segment on a degenerated edge
        m.buildEntity(mesh::Topo::Edge, EntityId{1, tag}, ab);
      }
    }
  }

  // Triangles, oriented along the model face's +1 normal.
  for (int face = 0; face < model.count(2); ++face) {
    std::vector<int> types;
    std::vector<std::vector<size_t>> elems, nodes;
    gmsh::model::mesh::getElements(types, elems, nodes, 2, map.gmshOfModel[2][face]);
    std::vector<std::array<mesh::Entity, 3>> tris;
    for (size_t k = 0; k < types.size(); ++k) {
      if (types[k] != 2)
        throwMeshing(model.sourceName() + ": Gmsh made non-triangular elements on face " +
                     std::to_string(face));
      for (size_t i = 0; i + 2 < nodes[k].size(); i += 3)
        tris.push_back({vertexOf(nodes[k][i]), vertexOf(nodes[k][i + 1]), vertexOf(nodes[k][i + 2])});
    }
    if (tris.empty())
      throwMeshing(model.sourceName() + ": Gmsh made no triangles on model face " +
                   std::to_string(face) +
                   (model.name(EntityId{2, face}).empty() ? "" : " '" + model.name(EntityId{2, face}) + "'") +
                   "; try a smaller --size");
    bool flip = faceNeedsFlip(model, m, face, tris);
    for (auto& t : tris) {
      if (flip) std::swap(t[1], t[2]);
      m.buildEntity(mesh::Topo::Triangle, EntityId{2, face}, t);
    }
  }
  auto warnings = session.takeWarnings();
  if (!warnings.empty())
    log.warn("Gmsh: " + std::to_string(warnings.size()) + " warning(s) while meshing surfaces, the first: " +
             warnings.front());
  return m;
}

}  // namespace galm::surface
