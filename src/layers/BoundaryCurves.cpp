#include "layers/BoundaryCurves.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "layers/GrowthDirection.h"
#include "layers/MeshManifolds.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

// The unlayered mesh face uses of `region` next to the subset in the traversal around its
// vertex: a use w with w -> u or u -> w for some use u of the subset (nextUseOf, 5.4).
std::vector<MeshFaceUse> borderingUses(const mesh::Mesh& m, const model::Model& model,
                                       const FaceUseSubset& subset, int region,
                                       const std::set<FaceUse>& layered) {
  std::vector<MeshFaceUse> out;
  auto isUnlayeredOfRegion = [&](MeshFaceUse w) {
    if (!w.face.valid() || m.classification(w.face).dim != 2) return false;
    const FaceUse mu = modelUseOf(m, w);
    const auto r = model.regionOf(mu);
    return r && *r == region && !layered.count(mu);
  };
  auto inSubset = [&](MeshFaceUse w) {
    return std::find(subset.uses.begin(), subset.uses.end(), w) != subset.uses.end();
  };
  for (MeshFaceUse u : subset.uses) {
    const MeshFaceUse after = nextUseOf(m, subset.vertex, u);
    if (!inSubset(after) && isUnlayeredOfRegion(after)) out.push_back(after);
  }
  for (Entity t : m.computeAdjacent(subset.vertex, 2)) {
    if (t.topo != Topo::Triangle || m.classification(t).dim != 2) continue;
    for (int side : {-1, +1}) {
      const MeshFaceUse w{t, side};
      if (!isUnlayeredOfRegion(w)) continue;
      if (inSubset(nextUseOf(m, subset.vertex, w))) out.push_back(w);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

const char* nameOf(JunctionCheck check) {
  switch (check) {
    case JunctionCheck::Accepted: return "accepted";
    case JunctionCheck::Disabled: return "disabled";
    case JunctionCheck::VertexOnly: return "touches the face only at a vertex";
    case JunctionCheck::TwoFaces: return "borders two faces without layers and no edge of both";
    case JunctionCheck::AlongFace: return "(b) no direction along the face";
    case JunctionCheck::Angle: return "(e) dihedral angle too wide or not visible";
    case JunctionCheck::OffFace: return "(f) top node off the face";
    case JunctionCheck::Retriangulation: return "peeled (the face retriangulation or a layer cell on it failed)";
    case JunctionCheck::CurvedEdge: return "(f) the model edge turns under the curve";
    case JunctionCheck::Interference: return "(g) the layers across the interface face end or turn away here";
    case JunctionCheck::WideAngle: return "(e) dihedral angle too wide: an interior curve, its layers stand on the face";
  }
  return "?";
}

bool inClosureOfFace(const model::Model& model, EntityId on, int face) {
  if (on.dim == 2) return on.tag == face;
  if (on.dim == 1) {
    const std::vector<int>& faces = model.upward(on);
    return std::binary_search(faces.begin(), faces.end(), face);
  }
  if (on.dim == 0) {
    for (int e : model.upward(on)) {
      const std::vector<int>& faces = model.upward(EntityId{1, e});
      if (std::binary_search(faces.begin(), faces.end(), face)) return true;
    }
  }
  return false;
}

std::vector<int> facesAround(const model::Model& model, EntityId on) {
  std::vector<int> faces;
  if (on.dim == 2) faces.push_back(on.tag);
  if (on.dim == 1) faces = model.upward(on);
  if (on.dim == 0)
    for (int e : model.upward(on))
      for (int f : model.upward(EntityId{1, e})) faces.push_back(f);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

std::vector<int> borderingUnlayeredFaces(const mesh::Mesh& m, const model::Model& model,
                                         const FaceUseSubset& subset, int region,
                                         const std::set<FaceUse>& layered) {
  std::vector<int> faces;
  for (MeshFaceUse w : borderingUses(m, model, subset, region, layered))
    faces.push_back(m.classification(w.face).tag);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

JunctionChoice chooseBoundaryCurve(const mesh::Mesh& m, const model::Model& model,
                                   const FaceUseSubset& subset, int region,
                                   const std::set<FaceUse>& layered, const Vec3& growth,
                                   const attrib::LayerStack& stack,
                                   const BoundaryCurveOptions& options) {
  JunctionChoice choice;
  if (!options.enabled) {
    choice.check = JunctionCheck::Disabled;
    return choice;
  }
  const std::vector<MeshFaceUse> uses = borderingUses(m, model, subset, region, layered);
  std::vector<int> faces;
  for (MeshFaceUse w : uses) faces.push_back(m.classification(w.face).tag);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  if (faces.empty()) return choice;  // VertexOnly
  choice.face = faces.front();
  choice.faces = faces;
  const Vec3& x = m.point(subset.vertex);
  // The lowest-order entity: a face, or the model edge of two faces at a model vertex.
  Vec3 d;
  std::vector<std::pair<FaceUse, Vec3>> planes;  // the faces' uses and normals at the base
  for (int f : faces) {
    FaceUse use{f, +1};
    for (MeshFaceUse w : uses)
      if (m.classification(w.face).tag == f) use = modelUseOf(m, w);
    const model::ClosestPoint foot = model.closestPointOnFace(f, x);
    planes.emplace_back(use, model.normal(use, foot.param).normalized());
  }
  const EntityId baseOn = m.classification(subset.vertex);
  if (faces.size() == 1) {
    // (b) the growth direction projected onto the face's tangent plane.
    const Vec3& nF = planes.front().second;
    d = growth - growth.dot(nF) * nF;
    if (!(d.norm() > 1e-3 * growth.norm())) {
      // The face continues the wall in its plane (180 degrees, where growth and the
      // face's normal into the region agree): the widest case of (e).
      choice.check = growth.dot(nF) > 0 && baseOn.dim == 1 ? JunctionCheck::WideAngle
                                                           : JunctionCheck::AlongFace;
      choice.dihedralDeg = 180;
      return choice;
    }
    d.normalize();
  } else {
    // A model edge at the base's model vertex that both faces (all of them) bound.
    if (faces.size() > 2 || baseOn.dim != 0) {
      choice.check = JunctionCheck::TwoFaces;
      return choice;
    }
    for (int e : model.upward(baseOn)) {
      const std::vector<int>& on = model.upward(EntityId{1, e});
      if (std::binary_search(on.begin(), on.end(), faces[0]) &&
          std::binary_search(on.begin(), on.end(), faces[1]))
        choice.edge = e;
    }
    const std::vector<int>& ends = choice.edge >= 0 ? model.boundary(EntityId{1, choice.edge})
                                                    : std::vector<int>{};
    if (choice.edge < 0 || ends.size() != 2) {  // none, or a closed edge
      choice.check = JunctionCheck::TwoFaces;
      return choice;
    }
    // Along the edge's tangent, away from the base.
    const model::ClosestPoint at = model.closestPointOnEdge(choice.edge, x);
    d = model.edgeTangent(choice.edge, at.param.x());
    if (ends[1] == baseOn.tag) d = -d;
    if (!(d.dot(growth) > 0)) {
      choice.check = JunctionCheck::AlongFace;
      return choice;
    }
  }
  choice.direction = d;
  // (e) the dihedral angle inside the region between the subset's half-plane and each
  // face's half tangent plane (Fig. 5.9): in the section across the junction, with t = d
  // along the face and n_L the use's normal, the angle is atan2(n_L . t, -n_L . n_F).
  double worst = 0;
  double seen = INFINITY;
  for (MeshFaceUse u : subset.uses) {
    const Vec3 nL = normalOf(m, u);
    seen = std::min(seen, nL.dot(d));
    if (!(nL.norm() > 0)) continue;
    for (const auto& [use, nF] : planes)
      worst = std::max(worst, std::atan2(nL.dot(d), -nL.dot(nF)) * kDeg);
  }
  choice.dihedralDeg = worst;
  if (worst > options.maxDihedralDeg && faces.size() == 1 && baseOn.dim == 1) {
    choice.check = JunctionCheck::WideAngle;
    return choice;
  }
  if (worst > options.maxDihedralDeg || !(seen > options.minVisibility)) {
    choice.check = JunctionCheck::Angle;
    return choice;
  }
  // (f) the top node stays on the trimmed face (or on the edge, short of its far end).
  const double top = stack.total > 0 ? stack.total : 0;
  if (top > 0) {
    const Vec3 p = x + top * d;
    const model::ClosestPoint c = choice.edge >= 0
                                      ? model.closestPointOnEdge(choice.edge, p)
                                      : model.closestPointOnFace(choice.face, p);
    const bool shortOfEnd = choice.edge < 0 || top < 0.5 * model.measure(EntityId{1, choice.edge});
    if (!(c.distance <= options.offFaceFraction * top) || !shortOfEnd) {
      choice.check = JunctionCheck::OffFace;
      return choice;
    }
    if (choice.edge >= 0) {
      const Vec3 t0 = model.edgeTangent(choice.edge, model.closestPointOnEdge(choice.edge, x).param.x());
      const Vec3 t1 = model.edgeTangent(choice.edge, c.param.x());
      if (!(std::abs(t0.dot(t1)) >= std::cos(options.maxEdgeTurnDeg * std::numbers::pi / 180))) {
        choice.check = JunctionCheck::CurvedEdge;
        return choice;
      }
    }
  }
  choice.check = JunctionCheck::Accepted;
  return choice;
}

}  // namespace galm::layers
