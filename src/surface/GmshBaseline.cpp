#include "surface/GmshBaseline.h"

#include <gmsh.h>

#include <chrono>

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

}  // namespace galm::surface
