#include "layers/LayerGrowth.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "common/Check.h"
#include "common/Error.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

std::string pointText(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

std::string facesText(const std::set<int>& faces) {
  std::string s;
  for (int f : faces) s += (s.empty() ? "" : ", ") + std::to_string(f);
  return s;
}

// The model face uses that get layers: decided once per use at its face's centroid (a use
// bounding no region cannot grow layers anywhere).
std::set<FaceUse> layeredUsesOf(const model::Model& model, const LayerSpecSource& specs) {
  std::set<FaceUse> uses;
  if (!specs) return uses;
  for (int f = 0; f < model.count(2); ++f) {
    const Vec3 c = model.centroid(EntityId{2, f});
    for (int side : {-1, +1}) {
      FaceUse use{f, side};
      if (model.regionOf(use) && specs(use, c)) uses.insert(use);
    }
  }
  return uses;
}

// One boundary layer face use, ready to be stacked: its three growth curves in the face
// use's counter-clockwise order seen from the side the layers grow to.
struct PlannedStack {
  std::array<int, 3> curve;  // indices into LayerResult::curves
  std::array<int, 3> ids;    // base vertex indices: the IDs of the diagonal rule (7.3)
  int region = -1;
  int face = -1;             // model face, for messages
};

}  // namespace

LayerSpecSource layerSpecsOf(const attrib::AttributeSet& attributes) {
  return [&attributes](FaceUse use, const Vec3& p) -> std::optional<attrib::LayerStack> {
    const attrib::UseLayers* layers = attributes.layersOf(use);
    if (!layers) return std::nullopt;
    return attributes.stackAt(*layers, p);
  };
}

bool anyLayeredUse(const model::Model& model, const LayerSpecSource& specs) {
  return !layeredUsesOf(model, specs).empty();
}

LayerResult growLayers(mesh::Mesh& m, const model::Model& model, const LayerSpecSource& specs,
                       const LayerOptions& options) {
  LayerResult result;
  const std::set<FaceUse> layered = layeredUsesOf(model, specs);
  result.layeredUses.assign(layered.begin(), layered.end());
  if (layered.empty()) return result;
  const UsablePredicate usable = [&layered](FaceUse u) { return layered.count(u) > 0; };

  // Face-use subsets per vertex (5.4-5.5), grouped by vertex (the list is by vertex index).
  const std::vector<FaceUseSubset> subsets =
      growthCurveSubsetsOfMesh(m, model, usable, options.subsets);
  std::map<int, std::vector<const FaceUseSubset*>> subsetsOfVertex;
  for (const FaceUseSubset& s : subsets) subsetsOfVertex[s.vertex.index].push_back(&s);

  // Phase 1: growth curves and prism checks, without touching the mesh, so that a stage
  // that cannot finish leaves the surface mesh as it was.
  std::vector<int> curveOfVertex(m.capacity(Topo::Vertex), -1);
  for (const auto& [vi, list] : subsetsOfVertex) {
    const Entity v{Topo::Vertex, vi};
    const Vec3& x = m.point(v);
    std::set<int> faces;
    for (const FaceUseSubset* s : list)
      for (MeshFaceUse u : s->uses) faces.insert(modelUseOf(m, u).face);
    if (list.size() != 1)
      throwMeshing("layers: the layered face uses at the vertex " + pointText(x) +
                   " (model faces " + facesText(faces) + ") need " +
                   std::to_string(list.size()) +
                   " growth curves (a convex edge or corner): not implemented yet: blends");
    const FaceUseSubset& subset = *list.front();

    // The region the layers grow into, the same for every use of the subset.
    const int region = *model.regionOf(modelUseOf(m, subset.uses.front()));
    for (MeshFaceUse u : subset.uses)
      GALM_CHECK(*model.regionOf(modelUseOf(m, u)) == region,
                 "a face-use subset spans two regions");
    // Every boundary triangle at the vertex that bounds this region must be layered: a
    // neighbour without layers needs a boundary growth curve on it (5.6).
    for (Entity t : m.computeAdjacent(v, 2)) {
      EntityId on = m.classification(t);
      if (on.dim != 2) continue;
      for (int side : {-1, +1}) {
        FaceUse use{on.tag, side};
        auto r = model.regionOf(use);
        if (r && *r == region && !layered.count(use))
          throwMeshing("layers: model face " + std::to_string(on.tag) +
                       " has no layers but touches layered model faces " + facesText(faces) +
                       " at " + pointText(x) +
                       ": not implemented yet: boundary growth curves (layered next to "
                       "unlayered faces)");
      }
    }

    std::vector<Vec3> normals;
    for (MeshFaceUse u : subset.uses) normals.push_back(normalOf(m, u));
    const GrowthDirection dir = growthDirection(normals, options.direction);
    if (!dir.visible)
      throwMeshing("layers: no growth direction is visible from every face use at " +
                   pointText(x) + " (model faces " + facesText(faces) + ")");

    // The layer stack at the vertex: the same count from every face around it.
    std::optional<attrib::LayerStack> stack;
    for (MeshFaceUse u : subset.uses) {
      const FaceUse mu = modelUseOf(m, u);
      std::optional<attrib::LayerStack> s = specs(mu, x);
      if (!s || s->count < 1)
        throwMeshing("layers: model face " + std::to_string(mu.face) +
                     " has layers but none are given at " + pointText(x));
      if (!stack) stack = std::move(s);
      else if (s->count != stack->count)
        throwMeshing("layers: the faces around " + pointText(x) + " (model faces " +
                     facesText(faces) + ") ask for " + std::to_string(stack->count) +
                     " and " + std::to_string(s->count) +
                     " layers: transitions are not implemented yet (issue 4)");
    }
    curveOfVertex[vi] = int(result.curves.size());
    result.curves.push_back(makeInteriorGrowthCurve(v, x, m.classification(v), 0,
                                                    dir.direction, *stack,
                                                    EntityId{3, region}));
  }

  // One prism stack per layered mesh face use, checked layer by layer (6.2.3).
  std::vector<PlannedStack> stacks;
  for (Entity t : m.entities(2)) {
    const EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    for (int side : {-1, +1}) {
      const FaceUse mu = modelUseOf(m, MeshFaceUse{t, side});
      if (!layered.count(mu)) continue;
      const auto vs = m.vertices(t);
      // Counter-clockwise seen from the layers' side: the stored order for the +1 use.
      const std::array<Entity, 3> base =
          side > 0 ? std::array<Entity, 3>{vs[0], vs[1], vs[2]}
                   : std::array<Entity, 3>{vs[0], vs[2], vs[1]};
      PlannedStack ps;
      ps.region = *model.regionOf(mu);
      ps.face = on.tag;
      for (int i = 0; i < 3; ++i) {
        ps.curve[i] = curveOfVertex[base[i].index];
        GALM_CHECK(ps.curve[i] >= 0, "a vertex of a layered triangle has no growth curve");
        ps.ids[i] = base[i].index;
      }
      const int n = result.curves[ps.curve[0]].layerCount();
      for (int i = 1; i < 3; ++i)
        if (result.curves[ps.curve[i]].layerCount() != n)
          throwMeshing("layers: a triangle of model face " + std::to_string(on.tag) +
                       " has growth curves with different layer counts: transitions are "
                       "not implemented yet (issue 4)");
      for (int k = 0; k < n; ++k) {
        std::array<Vec3, 6> pts;
        for (int i = 0; i < 3; ++i) {
          pts[i] = result.curves[ps.curve[i]].nodes[k];
          pts[i + 3] = result.curves[ps.curve[i]].nodes[k + 1];
        }
        const PrismCheck check = checkPrism(pts, ps.ids, options.prisms);
        if (!check.valid) {
          const bool inverted =
              std::find(check.positive.begin(), check.positive.end(), false) !=
              check.positive.end();
          char detail[96];
          std::snprintf(detail, sizeof detail, "%s (largest dihedral %.1f deg)",
                        inverted ? "an inverted tet" : "a flat tet", check.maxDihedralDeg);
          throwMeshing("layers: the prism of layer " + std::to_string(k) +
                       " on a triangle of model face " + std::to_string(on.tag) + " near " +
                       pointText(pts[0]) + " has " + detail +
                       ": smoothing and shrinking of growth curves are not implemented yet");
        }
      }
      stacks.push_back(ps);
      result.faceUses.push_back(LayeredFaceUse{mu, t, ps.curve});
    }
  }
  result.layeredTriangles = int(stacks.size());

  for (const GrowthCurve& c : result.curves) result.requested.push_back(c.layers);
  result.curvesAtBase.assign(result.curves.size(), 1);
  result.isBlendCurve.assign(result.curves.size(), 0);
  result.counts.growthCurves = int(result.curves.size());

  // Phase 2: node vertices (node 0 is the base vertex) and the tets of every prism.
  result.nodeVertices.resize(result.curves.size());
  for (size_t c = 0; c < result.curves.size(); ++c) {
    const GrowthCurve& curve = result.curves[c];
    auto& nodes = result.nodeVertices[c];
    nodes.push_back(curve.base);
    for (size_t k = 1; k < curve.nodes.size(); ++k)
      nodes.push_back(m.createVertex(curve.nodes[k], curve.classification[k]));
  }
  for (const PlannedStack& ps : stacks) {
    const PrismTets tets = splitPrism(ps.ids);  // the same split for every layer (7.7)
    const int n = result.curves[ps.curve[0]].layerCount();
    for (int k = 0; k < n; ++k) {
      std::array<Entity, 6> corner;
      for (int i = 0; i < 3; ++i) {
        corner[i] = result.nodeVertices[ps.curve[i]][k];
        corner[i + 3] = result.nodeVertices[ps.curve[i]][k + 1];
      }
      for (const auto& tet : tets) {
        const Entity vs[4] = {corner[tet[0]], corner[tet[1]], corner[tet[2]], corner[tet[3]]};
        const Entity r = m.buildEntity(Topo::Tet, EntityId{3, ps.region}, vs);
        if (int(result.layerOfTet.size()) <= r.index) result.layerOfTet.resize(r.index + 1, -1);
        result.layerOfTet[r.index] = k;
        ++result.layerTets;
      }
      ++result.prisms;
    }
    // The top of the last layer faces the cavity; its stored order may be either way round.
    std::array<Entity, 3> top;
    for (int i = 0; i < 3; ++i) top[i] = result.nodeVertices[ps.curve[i]][n];
    const Entity f = m.findEntity(Topo::Triangle, top);
    GALM_CHECK(f.valid(), "the top of a layer prism is not a mesh triangle");
    const auto sv = m.vertices(f);
    int rot = 0;
    while (rot < 3 && sv[rot] != top[0]) ++rot;
    GALM_CHECK(rot < 3, "the top triangle lost a vertex");
    const bool same = sv[(rot + 1) % 3] == top[1];
    result.exposed.push_back(ExposedFace{f, ps.region, same ? +1 : -1});
  }
  result.layerOfTet.resize(m.capacity(Topo::Tet), -1);
  return result;
}

}  // namespace galm::layers
