#include "surface/SurfaceMesher.h"

#include <gmsh.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <unordered_map>

#include "common/Error.h"
#include "common/Normalise.h"
#include "model/Canonical.h"
#include "model/Scaled.h"
#include "surface/CurvatureSizing.h"
#include "surface/GmshNodes.h"
#include "surface/GmshSession.h"
#include "surface/SurfaceFolds.h"

namespace galm::surface {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Target sizes of the size callback. Constant sizes are precomputed per model entity: a
// face's size; on an edge its own size, else the smallest size of the faces around it; on a
// vertex the smallest size of its edges. Faces and edges with spatially varying sizes
// (SurfaceOptions::faceSizeAt / edgeSizeAt) are evaluated at the point Gmsh asks about, by
// the same rules. Curvature sizing stays a cap on every user size.
class SizeField {
 public:
  SizeField(const model::Model& model, const TagMap& map, const SurfaceOptions& opt,
            double global, double minSize)
      : model_(model), map_(map), opt_(opt), global_(global),
        curved_(computeCurvatureSizes(model, opt.elementsPerCircle, minSize, global)) {
    faceSize_ = curved_.faces;
    varyingFace_.assign(model.count(2), 0);
    for (auto& [face, h] : opt.faceSizes) {
      if (face < 0 || face >= model.count(2))
        throwInput(model.sourceName() + ": size given for face " + std::to_string(face) +
                   ", but the model has faces 0.." + std::to_string(model.count(2) - 1));
      if (!(h > 0)) throwInput(model.sourceName() + ": size for face " + std::to_string(face) +
                               " must be positive, got " + fmt(h));
      faceSize_[face] = capFace(face, h);
    }
    if (opt.faceSizeAt)
      for (int f = 0; f < model.count(2); ++f)
        varyingFace_[f] = !opt.faceSizes.count(f);
    for (auto& [edge, h] : opt.edgeSizes) {
      if (edge < 0 || edge >= model.count(1))
        throwInput(model.sourceName() + ": size given for edge " + std::to_string(edge) +
                   ", but the model has edges 0.." + std::to_string(model.count(1) - 1));
      if (!(h > 0)) throwInput(model.sourceName() + ": size for edge " + std::to_string(edge) +
                               " must be positive, got " + fmt(h));
    }
    edgeSize_.assign(model.count(1), global);
    varyingEdge_.assign(model.count(1), 0);
    for (int e = 0; e < model.count(1); ++e) {
      auto own = opt.edgeSizes.find(e);
      if (own != opt.edgeSizes.end()) {
        edgeSize_[e] = capEdge(e, own->second);
        continue;
      }
      varyingEdge_[e] = bool(opt.edgeSizeAt);
      edgeSize_[e] = curved_.edges[e];
      for (int f : model.upward(EntityId{1, e})) {
        edgeSize_[e] = std::min(edgeSize_[e], faceSize_[f]);
        varyingEdge_[e] = varyingEdge_[e] || varyingFace_[f];
      }
    }
    vertexSize_.assign(model.count(0), std::numeric_limits<double>::max());
    varyingVertex_.assign(model.count(0), 0);
    for (int v = 0; v < model.count(0); ++v) {
      for (int e : model.upward(EntityId{0, v})) {
        vertexSize_[v] = std::min(vertexSize_[v], edgeSize_[e]);
        varyingVertex_[v] = varyingVertex_[v] || varyingEdge_[e];
      }
      if (vertexSize_[v] == std::numeric_limits<double>::max()) vertexSize_[v] = global;
    }
  }

  // Gmsh's (dim, tag, x, y, z) -> size.
  double operator()(int dim, int gmshTag, const Vec3& p) const {
    if (dim < 0 || dim > 2 || gmshTag < 0 || size_t(gmshTag) >= map_.modelOfGmsh[dim].size())
      return global_;
    const int tag = map_.modelOfGmsh[dim][gmshTag];
    if (tag < 0) return global_;
    return faceCapped(dim, tag, capped(entityAt(dim, tag, p), p), p);
  }

  // Largest and smallest constant sizes (Gmsh clamps the callback to its min/max options).
  double largest() const {
    double h = global_;
    for (double v : faceSize_) h = std::max(h, v);
    for (double v : edgeSize_) h = std::max(h, v);
    return h;
  }
  double smallest() const {
    double h = global_;
    for (double v : faceSize_) h = std::min(h, v);
    for (double v : edgeSize_) h = std::min(h, v);
    return h;
  }
  bool varying() const {
    return bool(opt_.faceSizeAt) || bool(opt_.edgeSizeAt) || bool(opt_.capAt) || bool(opt_.faceCapAt);
  }

 private:
  double entityAt(int dim, int tag, const Vec3& p) const {
    if (dim == 2) return faceAt(tag, p);
    if (dim == 1) return edgeAt(tag, p);
    if (!varyingVertex_[tag]) return vertexSize_[tag];
    double h = std::numeric_limits<double>::max();
    for (int e : model_.upward(EntityId{0, tag})) h = std::min(h, edgeAt(e, p));
    return h == std::numeric_limits<double>::max() ? global_ : h;
  }
  double capped(double h, const Vec3& p) const {
    if (!opt_.capAt) return h;
    const double cap = opt_.capAt(p);
    return cap > 0 && cap < h ? cap : h;
  }
  // The faces' caps (faceCapAt) on an entity: a face's own, an edge's and a vertex's from
  // the faces around them (their mesh nodes are the faces' boundary nodes).
  double faceCapped(int dim, int tag, double h, const Vec3& p) const {
    if (!opt_.faceCapAt) return h;
    auto cap = [&](int face) {
      const double c = opt_.faceCapAt(face, p);
      if (c > 0 && c < h) h = c;
    };
    if (dim == 2) cap(tag);
    else if (dim == 1)
      for (int f : model_.upward(EntityId{1, tag})) cap(f);
    else
      for (int e : model_.upward(EntityId{0, tag}))
        for (int f : model_.upward(EntityId{1, e})) cap(f);
    return h;
  }
  // The user's size, but never coarser than the curvature asks for.
  double capFace(int face, double h) const {
    return curved_.faces[face] < global_ ? std::min(h, curved_.faces[face]) : h;
  }
  double capEdge(int edge, double h) const {
    return curved_.edges[edge] < global_ ? std::min(h, curved_.edges[edge]) : h;
  }
  double faceAt(int face, const Vec3& p) const {
    if (!varyingFace_[face]) return faceSize_[face];
    double h = opt_.faceSizeAt(face, p);
    return h > 0 ? capFace(face, h) : faceSize_[face];
  }
  double edgeAt(int edge, const Vec3& p) const {
    if (!varyingEdge_[edge]) return edgeSize_[edge];
    if (opt_.edgeSizeAt) {
      double h = opt_.edgeSizeAt(edge, p);
      if (h > 0) return capEdge(edge, h);
    }
    double h = curved_.edges[edge];
    for (int f : model_.upward(EntityId{1, edge})) h = std::min(h, faceAt(f, p));
    return h;
  }

  const model::Model& model_;
  const TagMap& map_;
  const SurfaceOptions& opt_;
  double global_;
  CurvatureSizes curved_;
  std::vector<double> faceSize_, edgeSize_, vertexSize_;
  std::vector<char> varyingFace_, varyingEdge_, varyingVertex_;
};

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

// Gmsh's number of its MeshAdapt algorithm (Mesh.Algorithm).
constexpr int kMeshAdapt = 1;

// Gmsh's 2D mesh of the entities still to mesh; a Gmsh failure as Error(Meshing).
void generateOrThrow(const model::Model& model, const GmshSession& session) {
  try {
    gmsh::model::mesh::generate(2);
  } catch (const std::exception& e) {
    throwMeshing(model.sourceName() + ": Gmsh surface meshing failed: " + e.what());
  } catch (...) {
    session.throwIfGmshFailed(model.sourceName() + ": surface meshing");
    throwMeshing(model.sourceName() + ": Gmsh surface meshing failed");
  }
  // Gmsh logs the faces it could not mesh as errors but carries on; treat any as failure.
  session.throwIfGmshFailed(model.sourceName() + ": surface meshing");
}

std::string faceList(const std::vector<int>& faces) {
  std::string out;
  for (int f : faces) out += (out.empty() ? "" : ", ") + std::to_string(f);
  return out;
}

// The model faces' +1 normals at the surface mesh's vertices, for the fold test: at a vertex
// inside the face from its parameters, at a vertex on a model edge from its closest point on
// the face (cached, as a vertex is on several triangles); none at model vertices, where the
// face may have none (a sphere's pole, a cone's apex).
class FaceNormals {
 public:
  FaceNormals(const model::Model& model, const mesh::Mesh& m)
      : model_(model), m_(m), inside_(m.capacity(mesh::Topo::Vertex), Vec3::Constant(kUnset)) {}

  FaceNormalAt function() const {
    return [this](int face, mesh::Entity v) { return at(face, v); };
  }

 private:
  static constexpr double kUnset = 1e300;
  Vec3 at(int face, mesh::Entity v) const {
    const EntityId on = m_.classification(v);
    if (on.dim == 0) return Vec3::Zero();
    if (on == EntityId{2, face}) {
      Vec3& n = inside_[v.index];
      if (n.x() == kUnset) n = model_.normal(FaceUse{face, +1}, m_.param(v));
      return n;
    }
    const auto key = (int64_t(face) << 32) | uint32_t(v.index);
    auto it = boundary_.find(key);
    if (it == boundary_.end())
      it = boundary_.emplace(key, model_.normal(FaceUse{face, +1},
                                                model_.closestPointOnFace(face, m_.point(v)).param)).first;
    return it->second;
  }

  const model::Model& model_;
  const mesh::Mesh& m_;
  mutable std::vector<Vec3> inside_;
  mutable std::unordered_map<int64_t, Vec3> boundary_;
};

// galm's surface mesh from Gmsh's current one: nodes classified on the model entities
// Gmsh put them on, back on `model` at their parameters when Gmsh meshed the canonical
// copy `meshed` (scaled by `factor`), edges on model edges, triangles oriented along each
// model face's +1 normal.
mesh::Mesh takeGmshMesh(const model::Model& model, const model::Model& meshed, const TagMap& map,
                        double factor) {
  const bool normalised = &meshed != &model;
  const double back = 1.0 / factor;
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
  // Back from the canonical copy: the parameters through OCCT's parametric transformation,
  // and the point of the model itself there (the copy's geometry is rounded, 2^-32 of its
  // size off the model's: a node stays on the model's true face or edge, consistent with
  // its parameters).
  if (normalised)
    for (mesh::Entity v : m.entities(0)) {
      const EntityId on = m.classification(v);
      if (on.dim == 0) {
        m.setPoint(v, model.vertexPoint(on.tag), m.param(v));
      } else if (on.dim == 1 || on.dim == 2) {
        const Vec2 uv = model::unscaledParam(meshed, on, m.param(v), factor);
        m.setPoint(v, on.dim == 1 ? model.edgePoint(on.tag, uv.x()) : model.facePoint(on.tag, uv), uv);
      } else {
        m.setPoint(v, back * m.point(v), m.param(v));
      }
    }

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
      // Two faces' meshes can share a triangle on coarse meshes of narrow faces; keep the
      // first: the surface check then finds the faces incompatible and has them refined.
      if (m.findEntity(mesh::Topo::Triangle, t).valid()) continue;
      m.buildEntity(mesh::Topo::Triangle, EntityId{2, face}, t);
    }
  }
  return m;
}

}  // namespace

mesh::Mesh meshSurface(const model::Model& model, const SurfaceOptions& opt, const Logger& log) {
  GmshSession session;
  // With scaleInvariant, Gmsh meshes the model's canonical copy (common/Normalise.h,
  // model/Canonical.h); the nodes come back onto the model at their parameters.
  const double factor = opt.scaleInvariant ? normalisingFactor(model.boundingBox().diagonal()) : 1.0;
  std::optional<model::Model> normalised;
  if (opt.scaleInvariant) {
    model::CanonicalCopy copy = model::canonicalModel(model, factor);
    if (!copy.unrounded.empty())
      log.warn(model.sourceName() + ": the canonical copy for Gmsh is scaled but not rounded (" + copy.unrounded +
               "): the part in other units meshes alike, not equal");
    normalised.emplace(std::move(copy.model));
  }
  const model::Model& meshed = normalised ? *normalised : model;
  TagMap map = importModel(meshed);
  session.throwIfGmshFailed(model.sourceName() + ": importing the model into Gmsh");

  double global = opt.size > 0 ? opt.size : model.boundingBox().diagonal() / 40.0;
  if (!(global > 0)) throwInput(model.sourceName() + ": the model is empty");
  // hmin bounds curvature sizing; explicit face and edge sizes may go below it.
  const double hmin = opt.minSize > 0 ? opt.minSize : global / 20.0;
  SizeField sizes(model, map, opt, global, hmin);
  // Sizes that vary in space are known only at the points Gmsh asks about: leave Gmsh's
  // clamps open then (the attribute file validated them positive and finite).
  // (Gmsh's clamps are in the normalised copy's units.)
  // Sizes in the canonical frame are rounded like its geometry (common/Normalise.h), so
  // that Gmsh sees the same numbers for the part in any units.
  const auto canonical = [&opt](double v) { return opt.scaleInvariant ? canonicalReal(v) : v; };
  const double hmax = sizes.varying() ? 1e22 : canonical(factor * sizes.largest());
  const double gmshMin = sizes.varying() ? 0.0 : canonical(factor * std::min(hmin, sizes.smallest()));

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
  // Gmsh's own remedy for a face mesh it finds folded is MeshAdapt on the whole face, which
  // takes hours on a face of 10^5-10^6 triangles; galm unfolds locally first (below).
  gmsh::option::setNumber("Mesh.AlgorithmSwitchOnFailure", 0);
  gmsh::option::setNumber("Mesh.MeshOnlyEmpty", 0);  // set below only for the MeshAdapt pass

  // Gmsh asks at points of the normalised copy; sizes are the model's, scaled alike.
  const double back = 1.0 / factor;
  gmsh::model::mesh::setSizeCallback([&sizes, &canonical, factor, back](int dim, int tag, double x, double y, double z) {
    return canonical(factor * sizes(dim, tag, back * Vec3(x, y, z)));
  });

  generateOrThrow(model, session);
  mesh::Mesh m = takeGmshMesh(model, meshed, map, factor);
  // Folded triangles (SurfaceFolds.h): unfolded by edge swaps; a face that keeps folds is
  // meshed again with MeshAdapt, Gmsh's own fallback, and must then be free of them.
  const FaceNormals normals(model, m);
  FoldStats folds = unfoldTriangles(m, normals.function(), opt.folds);
  if (folds.folded > 0)
    log.info("surface: " + std::to_string(folds.folded) + " folded triangle(s) (facing against their model face), " +
             std::to_string(folds.swaps) + " unfolded by edge swaps");
  if (!folds.facesLeft.empty()) {
    gmsh::vectorpair faces;
    for (int f : folds.facesLeft) {
      faces.emplace_back(2, map.gmshOfModel[2][f]);
      gmsh::model::mesh::setAlgorithm(2, map.gmshOfModel[2][f], kMeshAdapt);
    }
    log.info("surface: " + std::to_string(folds.left) + " folded triangle(s) left on model face(s) " +
             faceList(folds.facesLeft) + ": meshing them again with MeshAdapt");
    gmsh::model::mesh::clear(faces);
    gmsh::option::setNumber("Mesh.MeshOnlyEmpty", 1);
    generateOrThrow(model, session);
    gmsh::option::setNumber("Mesh.MeshOnlyEmpty", 0);
    m = takeGmshMesh(model, meshed, map, factor);
    const FaceNormals again(model, m);
    folds = unfoldTriangles(m, again.function(), opt.folds);
    if (!folds.facesLeft.empty())
      throwMeshing(model.sourceName() + ": the surface mesh of model face(s) " + faceList(folds.facesLeft) + " has " +
                   std::to_string(folds.left) +
                   " folded triangle(s) (facing against the face) that neither edge swaps nor MeshAdapt "
                   "removed; try a slightly different --size");
  }
  gmsh::model::mesh::setSizeCallback(nullptr);
  auto warnings = session.takeWarnings();
  if (!warnings.empty())
    log.warn("Gmsh: " + std::to_string(warnings.size()) + " warning(s) while meshing surfaces, the first: " +
             warnings.front());
  return m;
}

}  // namespace galm::surface
