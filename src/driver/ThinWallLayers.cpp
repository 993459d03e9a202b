#include "driver/ThinWallLayers.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <map>
#include <iterator>
#include <memory>

#include "driver/Pipeline.h"
#include "attrib/Diagnostics.h"
#include "layers/FillSizing.h"
#include "thin/OppositeVertices.h"

namespace galm::driver {

namespace {

// What the opposite vertex search found on one face use.
struct UseStats {
  int withOpposite = 0, deficient = 0;
  std::map<int, int> opposites;   // opposite face -> entries that reach it
  std::vector<double> thickness;  // distances to the opposite vertices
  int majorityOpposite() const {
    int best = -1, n = 0;
    for (auto [f, c] : opposites)
      if (c > n) best = f, n = c;
    return best;
  }
  double medianThickness() const {
    std::vector<double> t = thickness;
    std::sort(t.begin(), t.end());
    return t.empty() ? 0 : t[t.size() / 2];
  }
};

}  // namespace

ThinWalls findThinWalls(const mesh::Mesh& mesh, const model::Model& model, const std::vector<int>& faces,
                        int through, const std::set<int>& exclude, const ThinWallOptions& o,
                        const std::set<int>& thin) {
  thin::OppositeOptions so;
  so.through = through;
  so.faces = faces;
  const thin::OppositeSearch search = thin::findOppositeVertices(mesh, model, so);
  std::map<FaceUse, UseStats> stats;
  ThinWalls out;
  for (const thin::OppositeVertex& ov : search.vertices) {
    if (!ov.opposite.valid()) continue;
    // The use of the face into the region searched (a boundary face has one).
    std::optional<FaceUse> use;
    for (int side : {-1, +1}) {
      const std::optional<int> r = model.regionOf(FaceUse{ov.face, side});
      if (r && (ov.region < 0 || *r == ov.region)) use = FaceUse{ov.face, side};
    }
    if (!use) continue;
    UseStats& s = stats[*use];
    const double t = (mesh.point(ov.opposite) - mesh.point(ov.vertex)).norm();
    ++s.withOpposite;
    s.deficient += ov.deficient(through);
    ++s.opposites[ov.oppositeFace];
    s.thickness.push_back(t);
    auto& samples = out.thickness[*use];
    samples.first.push_back(mesh.point(ov.vertex));
    samples.second.push_back(t);
  }
  std::set<FaceUse> uses;
  for (const auto& [use, s] : stats) {
    const int region = *model.regionOf(use);
    if (exclude.count(region)) continue;  // rebuilt whole as stacked wedges
    if (!thin.count(region)) {            // (a body thin everywhere: every use)
      if (s.deficient == 0) continue;
      if (s.deficient <= o.thinShare * double(s.withOpposite) && o.thinShare > 0) {
        out.notes.push_back("face " + std::to_string(use.face) + ": " + std::to_string(s.deficient) + " of " +
                            std::to_string(s.withOpposite) +
                            " vertices with an opposite vertex have a deficient path, under the thin-wall "
                            "share; it grows no thin-wall layers");
        continue;
      }
    }
    uses.insert(use);
    out.deficient += s.deficient;
  }
  // Both walls grow where the wall across is a thin wall use of the same region too; one
  // wall grows all the layers where it is not.
  for (FaceUse u : uses) {
    const int opposite = stats[u].majorityOpposite();
    const int region = *model.regionOf(u);
    bool across = false;
    for (int side : {-1, +1})
      across = across || (uses.count(FaceUse{opposite, side}) && model.regionOf(FaceUse{opposite, side}) == region);
    out.stacks[u] = stackFor(through, across, o.spareLayers);
  }
  // Junctions: a face beside a thin wall (sharing one of its model edges, into the same
  // region) grows the wall's layers too, graded from the wall's heights (thinWallSpecs), so
  // that the wall's layers meet layers there instead of ending with Fig. 7.15's slope, one
  // element short at every junction. Their own ends lie one face further out, where the
  // heights are the mesh size again.
  if (o.junctionLayers) {
    std::map<FaceUse, ThinWallStack> added;
    for (const auto& [u, stack] : out.stacks) {
      const std::optional<int> region = model.regionOf(u);
      for (int e : model.boundary({2, u.face}))
        for (int f : model.upward({1, e}))
          for (int side : {-1, +1}) {
            const FaceUse w{f, side};
            if (f == u.face || out.stacks.count(w) || model.regionOf(w) != region) continue;
            auto [it, fresh] = added.try_emplace(w, stack);
            if (!fresh && stack.elements > it->second.elements) it->second = stack;
          }
    }
    for (const auto& [w, stack] : added) {
      out.stacks[w] = stack;
      out.junctionUses.insert(w);
    }
  }
  // Side strips: a narrow face that shares a model edge with a thin wall and one with the
  // wall opposite it spans the thickness.
  // A strip that is a thin wall itself grows layers of its own, which meet the walls' at its
  // edges: in a body thin in two directions (the top of a short ring) it is refined where
  // fewer than `wallStripTriangles` of its triangles span its width; elsewhere (a casting's
  // narrow walls, a duct's) not, as that would refine whole walls.
  std::set<int> wallFaces;
  for (FaceUse u : uses) wallFaces.insert(u.face);
  const std::vector<double> meshSize = meanEdgeLengthOnFaces(mesh, model);
  auto width = [&](int f) {
    double perimeter = 0;
    for (int e : model.boundary({2, f})) perimeter += model.measure({1, e});
    return perimeter > 0 ? 2 * model.measure({2, f}) / perimeter : 0.0;
  };
  // A body thin in two directions: a region every face of which is a thin wall.
  std::set<int> thinBodies;
  for (FaceUse u : uses) thinBodies.insert(*model.regionOf(u));
  for (auto it = thinBodies.begin(); it != thinBodies.end();) {
    bool all = true;
    for (FaceUse u : model.usesOfRegion(*it)) all = all && uses.count(u);
    it = all ? std::next(it) : thinBodies.erase(it);
  }
  auto inThinBody = [&](int f) {
    for (int side : {-1, +1})
      if (auto r = model.regionOf(FaceUse{f, side}); r && thinBodies.count(*r)) return true;
    return false;
  };
  auto narrow = [&](int f, double t) {
    const double w = width(f);
    return w <= o.stripWidth * t &&
           (!wallFaces.count(f) || (inThinBody(f) && meshSize[size_t(f)] * o.wallStripTriangles > w));
  };
  auto touches = [&](int f, int g) {
    const std::vector<int> eg = model.boundary({2, g});
    for (int e : model.boundary({2, f}))
      if (std::find(eg.begin(), eg.end(), e) != eg.end()) return true;
    return false;
  };
  for (FaceUse u : uses) {
    const UseStats& s = stats[u];
    const int opposite = s.majorityOpposite();
    if (opposite < 0 || opposite == u.face || s.thickness.empty()) continue;
    const double size = s.medianThickness() / (out.stacks[u].elements * o.stripTrianglesPerElement);
    for (int e : model.boundary({2, u.face}))
      for (int f : model.upward({1, e})) {
        if (f == u.face || f == opposite || !touches(f, opposite) || !narrow(f, s.medianThickness())) continue;
        auto [it, fresh] = out.stripSizes.try_emplace(f, size);
        if (!fresh) it->second = std::min(it->second, size);
      }
  }
  // End sections: a deficient path that runs along a face other than the wall and its
  // opposite (both its ends on that face's edges) crosses the wall's end there. Neither the
  // layers nor the fill can add elements along a boundary edge, so the face is meshed
  // finer around the path and along the wall's edges on it, at the size the strips get.
  for (const thin::OppositeVertex& ov : search.vertices) {
    if (!ov.deficient(through) || ov.pathEntity.dim != 2 || ov.pathEntity.tag == ov.face ||
        ov.pathEntity.tag == ov.oppositeFace || ov.path.size() < 2)
      continue;
    std::optional<ThinWallStack> stack;
    for (int side : {-1, +1})
      if (auto it = out.stacks.find(FaceUse{ov.face, side}); it != out.stacks.end()) stack = it->second;
    if (!stack) continue;
    const int f = ov.pathEntity.tag;
    const Vec3 a = mesh.point(ov.vertex), b = mesh.point(ov.opposite);
    const double size = (b - a).norm() / (stack->elements * o.stripTrianglesPerElement);
    if (!(size > 0)) continue;
    auto& [points, sizes] = out.endSections[f];
    auto sample = [&](const Vec3& p, const Vec3& q) {
      const int n = std::max(1, int(std::ceil((q - p).norm() / size)));
      for (int k = 0; k <= n; ++k) {
        points.push_back(p + (double(k) / n) * (q - p));
        sizes.push_back(size);
      }
    };
    sample(a, b);
    out.endWalls[ov.face].insert(f);
    out.endWalls[ov.oppositeFace].insert(f);
    // The wall's edges on the face, from both ends of the path to their neighbours there.
    const std::vector<int> onFace = model.boundary({2, f});
    for (mesh::Entity end : {ov.vertex, ov.opposite})
      for (mesh::Entity e : mesh.up(end)) {
        const EntityId on = mesh.classification(e);
        if (on.dim != 1 || std::find(onFace.begin(), onFace.end(), on.tag) == onFace.end()) continue;
        const mesh::EntityList ev = mesh.vertices(e);
        sample(mesh.point(end), mesh.point(ev[0] == end ? ev[1] : ev[0]));
      }
  }
  return out;
}

ThinWallStack stackFor(int through, bool bothWalls, int spare) {
  ThinWallStack s;
  // Two walls: L + 1 + L >= N with L = ceil((N - 1) / 2) = floor(N / 2); one: L + 1 = N.
  s.layers = (bothWalls ? std::max(1, through / 2) : std::max(1, through - 1)) + std::max(0, spare);
  s.elements = bothWalls ? 2 * s.layers + 1 : s.layers + 1;
  return s;
}

namespace {

// Where the layers left the path (thinWallReason without the splits).
std::string whyLayersLeft(const thin::RemainingPath& p, bool grows) {
  if (!grows) return "its face grows no thin-wall layers (it had no deficient path on the first mesh)";
  if (p.pathOn.dim == 2 && p.pathOn.tag != p.face)
    return "its shortest path runs along face " + std::to_string(p.pathOn.tag) +
           ", where the wall ends: the face is meshed coarser there than a triangle per element across the wall";
  if (p.pathOn.dim == 1)
    return "its shortest path runs along model edge " + std::to_string(p.pathOn.tag) + " across the wall";
  if (p.vertexOn.dim == 0 || p.vertexOn.dim == 1)
    return std::string("it lies on model ") + (p.vertexOn.dim == 0 ? "vertex " : "edge ") +
           std::to_string(p.vertexOn.tag) +
           ", where the layers of the faces that meet there are lowered or end (a junction or corner)";
  return "the thin-wall layers on its face are lowered here (where they collide with the layers across or "
         "converge: the layer report says where, per face)";
}

}  // namespace

std::string thinWallReason(const thin::RemainingPath& p, bool grows, const thin::PathSplitStats& splits,
                           double boundDeg) {
  std::string why = whyLayersLeft(p, grows);
  if (splits.rounds == 0) return why;
  if (splits.exhausted)
    return why + "; still short after " + std::to_string(splits.rounds) + " rounds of splits along the paths left";
  return why + "; no edge of its path could be split without a tet over " + attrib::formatNumber(boundDeg) +
         " degrees";
}

layers::LayerSpecSource thinWallSpecs(const ThinWalls& walls, const std::vector<double>& faceSize) {
  struct Use {
    ThinWallStack stack;
    double h = 0;
  };
  auto uses = std::make_shared<std::map<FaceUse, Use>>();
  // One thickness field over every wall's samples: slope 1 from each, so that a face
  // beside a thinner wall (a floor at a rib's root, the end of a block where a web ends)
  // grades its layers from that wall's heights instead of standing on its own thick ones.
  std::vector<Vec3> points;
  std::vector<double> thickness;
  double ceiling = 0;
  for (const auto& [use, stack] : walls.stacks) {
    if (use.face >= int(faceSize.size()) || !(faceSize[size_t(use.face)] > 0)) continue;
    const double h = faceSize[size_t(use.face)];
    (*uses)[use] = Use{stack, h};
    // It asks nothing (the mesh size rules) where it exceeds `elements` mesh sizes.
    ceiling = std::max(ceiling, stack.elements * h);
    if (auto it = walls.thickness.find(use); it != walls.thickness.end()) {
      points.insert(points.end(), it->second.first.begin(), it->second.first.end());
      thickness.insert(thickness.end(), it->second.second.begin(), it->second.second.end());
    }
  }
  auto field = std::make_shared<layers::FillSizes>(std::move(points), std::move(thickness), 1.0, ceiling);
  return [uses, field](FaceUse use, const Vec3& x) -> std::optional<attrib::LayerStack> {
    auto it = uses->find(use);
    if (it == uses->end()) return std::nullopt;
    const Use& u = it->second;
    const double h = std::min(u.h, field->at(x) / u.stack.elements);
    attrib::LayerStack s;
    s.count = u.stack.layers;
    s.first = h;
    s.ratio = 1;
    s.thickness.assign(size_t(s.count), h);
    s.total = s.count * h;
    s.gapShare = double(s.count) / double(u.stack.elements);
    return s;
  };
}

}  // namespace galm::driver
