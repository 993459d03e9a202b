#include "layers/FillSizing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "layers/MeshFaceUse.h"

namespace galm::layers {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace {

using Point = bg::model::point<double, 3, bg::cs::cartesian>;
using Box = bg::model::box<Point>;
using Value = std::pair<Point, int>;

Point toPoint(const Vec3& p) { return Point(p.x(), p.y(), p.z()); }

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

struct FillSizes::Index {
  bgi::rtree<Value, bgi::rstar<16>> tree;
};

FillSizes::FillSizes(std::vector<Vec3> points, std::vector<double> sizes, double grading,
                     double ceiling)
    : points_(std::move(points)), sizes_(std::move(sizes)), grading_(grading), ceiling_(ceiling),
      index_(std::make_unique<Index>()) {
  smallest_ = kInfinity;
  std::vector<Value> values;
  for (size_t i = 0; i < points_.size(); ++i) {
    values.emplace_back(toPoint(points_[i]), int(i));
    smallest_ = std::min(smallest_, sizes_[i]);
  }
  index_->tree = bgi::rtree<Value, bgi::rstar<16>>(values.begin(), values.end());  // packed
}

FillSizes::~FillSizes() = default;
FillSizes::FillSizes(FillSizes&&) noexcept = default;
FillSizes& FillSizes::operator=(FillSizes&&) noexcept = default;

double FillSizes::smallest() const { return smallest_; }

double FillSizes::at(const Vec3& p) const {
  if (sizes_.empty()) return kInfinity;
  // The nearest point bounds the answer; only points closer than (bound - smallest) /
  // grading can lower it.
  std::vector<Value> near;
  index_->tree.query(bgi::nearest(toPoint(p), 1), std::back_inserter(near));
  double best = kInfinity;
  for (const Value& v : near)
    best = std::min(best, sizes_[size_t(v.second)] + grading_ * (points_[size_t(v.second)] - p).norm());
  if (!(grading_ > 0)) return best;
  const double reach = (std::min(best, ceiling_) - smallest_) / grading_;
  if (!(reach > 0)) return best <= ceiling_ ? best : kInfinity;
  const Box box(Point(p.x() - reach, p.y() - reach, p.z() - reach),
                Point(p.x() + reach, p.y() + reach, p.z() + reach));
  near.clear();
  index_->tree.query(bgi::intersects(box), std::back_inserter(near));
  for (const Value& v : near)
    best = std::min(best, sizes_[size_t(v.second)] + grading_ * (points_[size_t(v.second)] - p).norm());
  return best <= ceiling_ ? best : kInfinity;
}

FillSizes fillSizes(const mesh::Mesh& m, const model::Model& model, const LayerTotalAt& totalAt,
                    const ProximityOptions& proximity, const FillSizingOptions& o) {
  if (!(o.maxSlabAspect > 0)) return FillSizes({}, {}, o.grading);
  // Per wall vertex and region it grows into: the sum of its layered uses' normals and
  // the smallest total height asked there (the layers the growth will try to build).
  struct Wall {
    Vec3 normal = Vec3::Zero();
    double total = kInfinity;
    double gapShare = 0;  // of a thin wall's stack (the largest asked there)
  };
  std::map<std::pair<int, int>, Wall> walls;  // (vertex, region) -> wall
  std::map<std::pair<int, FaceUse>, std::optional<LayerHeight>> totals;
  for (mesh::Entity t : m.entities(2)) {
    const EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    const auto vs = m.vertices(t);
    for (int side : {-1, +1}) {
      const FaceUse use{on.tag, side};
      const std::optional<int> region = model.regionOf(use);
      if (!region) continue;
      const Vec3 n = normalOf(m, MeshFaceUse{t, side});
      for (mesh::Entity v : vs) {
        auto [it, fresh] = totals.try_emplace({v.index, use});
        if (fresh) it->second = totalAt(use, m.point(v));
        if (!it->second || !(it->second->total > 0)) continue;
        Wall& w = walls[{v.index, *region}];
        w.normal += n;
        w.total = std::min(w.total, it->second->total);
        w.gapShare = std::max(w.gapShare, it->second->gapShare);
      }
    }
  }
  std::vector<WallRay> rays;
  std::vector<double> totalOf, shareOf;
  for (const auto& [key, w] : walls) {
    if (!(w.normal.norm() > 0)) continue;
    const mesh::Entity v{mesh::Topo::Vertex, key.first};
    rays.push_back(WallRay{v, m.point(v), w.normal.normalized(), 0.0});
    totalOf.push_back(w.total);
    shareOf.push_back(w.gapShare);
  }
  const std::vector<double> gaps = distancesToWalls(m, rays);
  std::vector<Vec3> points;
  std::vector<double> sizes;
  std::map<int, size_t> sampleOf;  // vertex -> its sample (one per vertex: the smallest size)
  double coarsest = 0;             // the largest local mesh size of the vertices that ask
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!std::isfinite(gaps[i])) continue;
    // The local mesh size: the mean length of the surface edges at the vertex.
    double sum = 0;
    int n = 0;
    for (mesh::Entity e : m.up(rays[i].base))
      if (m.classification(e).dim < 3)
        sum += (m.point(m.down(e, 0)) - m.point(m.down(e, 1))).norm(), ++n;
    if (n == 0) continue;
    const double h = sum / n;
    // A thin wall's stack fills its share of the gap: under half, it is one of two walls'
    // (L / (2L + 1) each, driver/ThinWallLayers.h), over it, a wall's alone ((N - 1) / N).
    // Boundary layers keep to what the proximity rule leaves them.
    const double slab =
        shareOf[i] > 0
            ? gaps[i] - (shareOf[i] < 0.5 ? 2.0 : 1.0) * std::min(totalOf[i], shareOf[i] * gaps[i])
            : gaps[i] - std::min(totalOf[i], proximityLimit(gaps[i], h, proximity));
    const double want = std::max(o.maxSlabAspect * slab, h / o.maxRefinement);
    if (!(want * o.minGain < h)) continue;
    coarsest = std::max(coarsest, h);
    auto [it, fresh] = sampleOf.try_emplace(rays[i].base.index, points.size());
    if (fresh) {
      points.push_back(rays[i].origin);
      sizes.push_back(want);
    } else {
      sizes[it->second] = std::min(sizes[it->second], want);
    }
  }
  return FillSizes(std::move(points), std::move(sizes), o.grading, o.reachFactor * coarsest);
}

}  // namespace galm::layers
