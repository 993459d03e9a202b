// Mapping Gmsh's entity tags to the model's tags. Gmsh binds the imported TopoDS_Shape with
// its own traversal; on a simple solid that equals TopExp::MapShapes order, but nothing
// promises it for compounds of solids, so the map is made from geometry (each entity's
// exact CAD measure and centre of mass, computed by OCCT's BRepGProp on the same shape on
// both sides; bounding boxes are not used: their enlargement differs between callers) and
// checked to be a bijection.
#include <gmsh.h>

#include <cmath>
#include <limits>

#include "common/Error.h"
#include "surface/SurfaceMesher.h"

namespace galm::surface {

namespace {

struct Signature {
  Vec3 centre = Vec3::Zero();
  double measure = 0.0;
};

Signature gmshSignature(int dim, int tag) {
  Signature s;
  if (dim == 0) {
    std::vector<double> xyz;
    gmsh::model::getValue(0, tag, {}, xyz);
    s.centre = Vec3(xyz[0], xyz[1], xyz[2]);
    return s;
  }
  double x, y, z;
  gmsh::model::occ::getCenterOfMass(dim, tag, x, y, z);
  s.centre = Vec3(x, y, z);
  gmsh::model::occ::getMass(dim, tag, s.measure);
  if (!(s.measure > 0.0) || !s.centre.allFinite()) {
    // A degenerated edge (a pole) has no centre of mass (Gmsh gives the origin); its
    // bounding box is its point.
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::occ::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
    s.centre = 0.5 * Vec3(x0 + x1, y0 + y1, z0 + z1);
  }
  return s;
}

Signature modelSignature(const model::Model& model, int dim, int tag) {
  Signature s;
  if (dim == 0) {
    s.centre = model.vertexPoint(tag);
    return s;
  }
  s.centre = model.centroid(EntityId{dim, tag});
  s.measure = model.measure(EntityId{dim, tag});
  return s;
}

}  // namespace

TagMap importModel(const model::Model& model) {
  gmsh::vectorpair out;
  try {
    gmsh::model::occ::importShapesNativePointer(model.nativeShape(), out, false);
    gmsh::model::occ::synchronize();
  } catch (const std::exception& e) {
    throwMeshing(model.sourceName() + ": Gmsh could not import the model: " + e.what());
  } catch (...) {
    throwMeshing(model.sourceName() + ": Gmsh could not import the model");
  }
  const double diag = std::max(model.boundingBox().diagonal(), 1e-300);
  TagMap map;
  for (int dim = 0; dim <= 3; ++dim) {
    gmsh::vectorpair ents;
    gmsh::model::getEntities(ents, dim);
    const int n = model.count(dim);
    if (int(ents.size()) != n)
      throwMeshing(model.sourceName() + ": Gmsh sees " + std::to_string(ents.size()) +
                   " entities of dimension " + std::to_string(dim) + ", the model " +
                   std::to_string(n));
    std::vector<Signature> mine(n);
    for (int t = 0; t < n; ++t) mine[t] = modelSignature(model, dim, t);
    int maxTag = 0;
    for (auto& [d, tag] : ents) maxTag = std::max(maxTag, tag);
    map.modelOfGmsh[dim].assign(maxTag + 1, -1);
    map.gmshOfModel[dim].assign(n, -1);
    for (auto& [d, gtag] : ents) {
      Signature g = gmshSignature(dim, gtag);
      // Try the conventional 1-based order first: it is right almost always and O(1).
      auto cost = [&](int t) {
        double scale = dim == 1 ? diag : dim == 2 ? diag * diag : diag * diag * diag;
        return (g.centre - mine[t].centre).norm() / diag +
               std::abs(g.measure - mine[t].measure) / scale;
      };
      int best = -1;
      if (gtag - 1 < n && map.gmshOfModel[dim][gtag - 1] < 0 && cost(gtag - 1) < 1e-7) {
        best = gtag - 1;
      } else {
        double bestCost = std::numeric_limits<double>::max();
        for (int t = 0; t < n; ++t) {
          if (map.gmshOfModel[dim][t] >= 0) continue;  // coincident entities: next one
          double c = cost(t);
          if (c < bestCost) bestCost = c, best = t;
        }
        if (bestCost > 1e-4) best = -1;
      }
      if (best < 0 || map.gmshOfModel[dim][best] >= 0)
        throwMeshing(model.sourceName() + ": cannot match Gmsh entity (" + std::to_string(dim) +
                     ", " + std::to_string(gtag) + ") to a model entity");
      map.modelOfGmsh[dim][gtag] = best;
      map.gmshOfModel[dim][best] = gtag;
    }
  }
  return map;
}

}  // namespace galm::surface
