#include "driver/ThinWallLayers.h"

#include <algorithm>
#include <map>
#include <iterator>
#include <memory>

#include "driver/Pipeline.h"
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
  return out;
}

ThinWallStack stackFor(int through, bool bothWalls, int spare) {
  ThinWallStack s;
  // Two walls: L + 1 + L >= N with L = ceil((N - 1) / 2) = floor(N / 2); one: L + 1 = N.
  s.layers = (bothWalls ? std::max(1, through / 2) : std::max(1, through - 1)) + std::max(0, spare);
  s.elements = bothWalls ? 2 * s.layers + 1 : s.layers + 1;
  return s;
}

layers::LayerSpecSource thinWallSpecs(const ThinWalls& walls, const std::vector<double>& faceSize) {
  struct Use {
    ThinWallStack stack;
    double h = 0;
    std::shared_ptr<layers::FillSizes> thickness;
  };
  auto uses = std::make_shared<std::map<FaceUse, Use>>();
  for (const auto& [use, stack] : walls.stacks) {
    auto it = walls.thickness.find(use);
    if (it == walls.thickness.end() || use.face >= int(faceSize.size()) || !(faceSize[size_t(use.face)] > 0))
      continue;
    const double h = faceSize[size_t(use.face)];
    // The thickness field: slope 1 from the samples, asking nothing (the mesh size rules)
    // where it exceeds `elements` mesh sizes.
    (*uses)[use] = Use{stack, h,
                       std::make_shared<layers::FillSizes>(it->second.first, it->second.second, 1.0,
                                                           stack.elements * h)};
  }
  return [uses](FaceUse use, const Vec3& x) -> std::optional<attrib::LayerStack> {
    auto it = uses->find(use);
    if (it == uses->end()) return std::nullopt;
    const Use& u = it->second;
    const double h = std::min(u.h, u.thickness->at(x) / u.stack.elements);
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
