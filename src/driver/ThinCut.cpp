#include "driver/ThinCut.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "thin/OppositeVertices.h"

namespace galm::driver {

namespace {

// The model vertices in the closure of a face.
std::set<int> verticesOfFace(const model::Model& m, int face) {
  std::set<int> out;
  for (int e : m.boundary({2, face}))
    for (int v : m.boundary({1, e})) out.insert(v);
  return out;
}

bool share(const std::set<int>& a, const std::set<int>& b) {
  for (int v : a)
    if (b.count(v)) return true;
  return false;
}

// Points along an edge, ends excluded.
std::vector<Vec3> samplesOf(const model::Model& m, int edge, int n = 5) {
  const model::ParamRange r = m.paramRange({1, edge});
  std::vector<Vec3> out;
  for (int i = 1; i <= n; ++i)
    out.push_back(m.edgePoint(edge, r.lo.x() + (r.hi.x() - r.lo.x()) * double(i) / double(n + 1)));
  return out;
}

// Statistics of one face of one region in the opposite-vertex search.
struct FaceStats {
  int entries = 0, deficient = 0;
  std::map<int, int> opposites;  // opposite face -> deficient entries
  std::vector<double> distances;  // of the deficient entries' ends
  int majorityOpposite() const {
    int best = -1, n = 0;
    for (auto [f, c] : opposites)
      if (c > n) best = f, n = c;
    return best;
  }
  double thickness() const {
    std::vector<double> d = distances;
    std::sort(d.begin(), d.end());
    return d.empty() ? 0 : d[d.size() / 2];
  }
};

}  // namespace

std::vector<WallCut> findWallCuts(const mesh::Mesh& mesh, const model::Model& model,
                                  const std::vector<int>& faces, int through,
                                  std::vector<std::string>& notes, const WallCutOptions& o) {
  thin::OppositeOptions so;
  so.through = through;
  so.faces = faces;
  const thin::OppositeSearch search = thin::findOppositeVertices(mesh, model, so);
  std::map<std::pair<int, int>, FaceStats> stats;  // (region, face)
  for (const thin::OppositeVertex& ov : search.vertices) {
    int region = ov.region;
    if (region < 0)
      for (int side : {-1, +1})
        if (auto r = model.regionOf({ov.face, side})) region = *r;
    if (region < 0) continue;
    FaceStats& s = stats[{region, ov.face}];
    ++s.entries;
    if (!ov.deficient(through)) continue;
    ++s.deficient;
    ++s.opposites[ov.oppositeFace];
    s.distances.push_back((mesh.point(ov.opposite) - mesh.point(ov.vertex)).norm());
  }
  std::map<int, std::set<int>> thinFaces;  // region -> its thin walls
  for (const auto& [key, s] : stats)
    if (s.entries > 0 && s.deficient >= o.thinShare * double(s.entries)) thinFaces[key.first].insert(key.second);

  std::vector<WallCut> cuts;
  std::set<std::pair<int, int>> used;  // edge pairs, smaller first
  for (const auto& [region, walls] : thinFaces) {
    std::set<int> facesOfRegion;
    for (FaceUse u : model.usesOfRegion(region)) facesOfRegion.insert(u.face);
    // A region whose every face is a thin wall or spans between two is a thin body already.
    for (int a : walls) {
      const FaceStats& sa = stats[{region, a}];
      const int b = sa.majorityOpposite();
      if (b < 0 || b == a || !facesOfRegion.count(b)) continue;
      const double thickness = sa.thickness();
      const std::set<int> aVertices = verticesOfFace(model, a), bVertices = verticesOfFace(model, b);
      // Where A ends at a thick part: an edge to a face of the region that is no thin wall
      // and does not reach across to B (a side strip, or a cap spanning both, is part of the
      // wall's body).
      auto endsAtThickPart = [&](int edge, int wall, const std::set<int>& otherSide) {
        for (int f : model.upward({1, edge}))
          if (f != wall && facesOfRegion.count(f) && !walls.count(f) &&
              !share(verticesOfFace(model, f), otherSide))
            return true;
        return false;
      };
      for (int e : model.boundary({2, a})) {
        if (!endsAtThickPart(e, a, bVertices)) continue;
        const double length = model.measure({1, e});
        const std::vector<Vec3> samples = samplesOf(model, e);
        int best = -1;
        double bestReach = std::numeric_limits<double>::infinity();
        for (int f : model.boundary({2, b})) {
          if (!endsAtThickPart(f, b, aVertices)) continue;
          if (std::abs(model.measure({1, f}) - length) > o.lengthTolerance * length) continue;
          double far = 0;
          for (const Vec3& p : samples) far = std::max(far, model.closestPointOnEdge(f, p).distance);
          if (far < bestReach) best = f, bestReach = far;
        }
        if (best >= 0 && bestReach <= o.reach * thickness) {
          if (!used.insert({std::min(e, best), std::max(e, best)}).second) continue;
          cuts.push_back(WallCut{region, a, e, b, best, {}});
          continue;
        }
        // No edge of B faces it: B runs on past the wall's end (an L-bracket's outer face,
        // flush with its base's side). The cut ends on B, along the edge's image there.
        std::vector<Vec3> image;
        const model::ParamRange range = model.paramRange({1, e});
        bool onB = true;
        for (int i = 0; i <= o.imageSamples && onB; ++i) {
          const Vec3 p = model.edgePoint(e, range.lo.x() + (range.hi.x() - range.lo.x()) * i / o.imageSamples);
          const model::ClosestPoint c = model.closestPointOnFace(b, p);
          onB = c.distance <= o.reach * thickness;
          image.push_back(c.point);
        }
        if (!onB) {
          notes.push_back("the thin wall " + std::to_string(a) + " of region " + std::to_string(region) +
                          " ends at a thick part along edge " + std::to_string(e) +
                          ", but neither an edge nor the face of its opposite wall " + std::to_string(b) +
                          " faces it within " + std::to_string(o.reach) + " wall thicknesses: it is not cut out");
          continue;
        }
        cuts.push_back(WallCut{region, a, e, b, -1, std::move(image)});
      }
    }
  }
  return cuts;
}

surface::SurfaceOptions surfaceOptionsOnCut(const surface::SurfaceOptions& o,
                                            const model::SplitModel& split) {
  surface::SurfaceOptions out = o;
  out.faceSizes.clear();
  out.edgeSizes.clear();
  const auto& faceOrigin = split.origin[2];
  const auto& edgeOrigin = split.origin[1];
  for (size_t f = 0; f < faceOrigin.size(); ++f)
    if (faceOrigin[f].dim == 2)
      if (auto it = o.faceSizes.find(faceOrigin[f].tag); it != o.faceSizes.end()) out.faceSizes[int(f)] = it->second;
  for (size_t e = 0; e < edgeOrigin.size(); ++e)
    if (edgeOrigin[e].dim == 1)
      if (auto it = o.edgeSizes.find(edgeOrigin[e].tag); it != o.edgeSizes.end()) out.edgeSizes[int(e)] = it->second;
  if (o.faceSizeAt)
    out.faceSizeAt = [at = o.faceSizeAt, faceOrigin](int face, const Vec3& p) {
      const EntityId on = faceOrigin[size_t(face)];
      return on.dim == 2 ? at(on.tag, p) : -1.0;
    };
  if (o.edgeSizeAt)
    out.edgeSizeAt = [at = o.edgeSizeAt, edgeOrigin](int edge, const Vec3& p) {
      const EntityId on = edgeOrigin[size_t(edge)];
      return on.dim == 1 ? at(on.tag, p) : -1.0;
    };
  return out;
}

void classifyBack(mesh::Mesh& mesh, const model::SplitModel& split, const model::Model& model) {
  for (int d = 0; d <= 3; ++d)
    for (mesh::Entity e : mesh.entities(d)) {
      const EntityId on = mesh.classification(e);
      if (on.dim < 0 || on.dim > 3 || on.tag < 0 || size_t(on.tag) >= split.origin[size_t(on.dim)].size()) continue;
      const EntityId to = split.origin[size_t(on.dim)][size_t(on.tag)];
      if (d == 0 && to.dim != on.dim && (to.dim == 1 || to.dim == 2)) {
        // A vertex now inside a face or an edge it was on the boundary of: its parameters
        // there (a piece keeps its face's or edge's parameters, so only these change).
        const Vec3 x = mesh.point(e);
        const model::ClosestPoint c = to.dim == 1 ? model.closestPointOnEdge(to.tag, x)
                                                  : model.closestPointOnFace(to.tag, x);
        mesh.setPoint(e, x, c.param);
      }
      mesh.reclassify(e, to);
    }
}

}  // namespace galm::driver
