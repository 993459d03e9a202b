#include "layers/GrowthCurve.h"

#include <cmath>
#include <stdexcept>
#include "common/Error.h"

namespace galm::layers {

bool GrowthCurve::isInterior() const {
  if (nodes.size() < 2 || classification.size() != nodes.size()) return false;
  for (size_t k = 1; k < classification.size(); ++k)
    if (classification[k].dim != 3) return false;
  return true;
}

bool GrowthCurve::isBoundary() const {
  if (nodes.empty() || classification.size() != nodes.size()) return false;
  for (const EntityId& on : classification)
    if (!on.valid() || on.dim > 2) return false;
  return true;
}

Vec3 GrowthCurve::span() const {
  if (nodes.size() < 2) return Vec3::Zero();
  return nodes.back() - nodes.front();
}

std::vector<Vec3> placeStraightNodes(const Vec3& base, const Vec3& direction,
                                     const attrib::LayerStack& layers) {
  const double len = direction.norm();
  if (!std::isfinite(len) || len == 0.0)
    throw Error(ErrorKind::Internal, "growth curve: direction is zero or not finite");
  const Vec3 unit = direction / len;
  // Heights are cumulative sums of the thicknesses: placing each node from the base (not
  // from the previous node) keeps round-off from accumulating along the curve.
  const std::vector<double> heights = layers.heights();
  std::vector<Vec3> nodes;
  nodes.reserve(heights.size() + 1);
  nodes.push_back(base);
  for (double h : heights) nodes.push_back(base + h * unit);
  return nodes;
}

GrowthCurve makeInteriorGrowthCurve(mesh::Entity base, const Vec3& basePoint, EntityId baseOn,
                                    int subset, const Vec3& direction,
                                    const attrib::LayerStack& layers, EntityId region) {
  if (region.dim != 3 || !region.valid())
    throw Error(ErrorKind::Internal, "growth curve: interior nodes need a model region, got " +
                                toString(region));
  GrowthCurve curve;
  curve.base = base;
  curve.subset = subset;
  curve.layers = layers;
  curve.nodes = placeStraightNodes(basePoint, direction, layers);
  curve.classification.assign(curve.nodes.size(), region);
  curve.classification[0] = baseOn;  // the first node is the base vertex itself
  return curve;
}

attrib::LayerStack limitTotal(const attrib::LayerStack& s, double limit) {
  if (s.count == 0 || s.total <= limit) return s;
  attrib::LayerStack out = s;
  if (s.gapShare > 0) {
    // A thin wall's stack keeps its count: every layer scales alike.
    for (double& x : out.thickness) x *= limit / s.total;
    out.first = out.thickness.front();
    out.total = limit;
    return out;
  }
  if (s.count * s.first <= limit) {
    // Keep the first height and the count; the ratio falls, thinning the upper layers.
    out.ratio = attrib::solveGeometricRatio(s.first, limit, s.count);
    out.thickness.clear();
    double t = s.first, sum = 0;
    for (int k = 0; k < s.count; ++k, t *= out.ratio) out.thickness.push_back(t), sum += t;
    // Scale away the solver's rounding so that the total is exactly the limit.
    for (double& x : out.thickness) x *= limit / sum;
    out.first = out.thickness.front();
    out.total = limit;
    return out;
  }
  int count = int(std::floor(limit / s.first));
  double first = s.first;
  if (count == 0) {
    if (limit < 0.5 * s.first) return attrib::LayerStack{};
    count = 1, first = limit;
  }
  out.count = count;
  out.first = first;
  out.ratio = 1;
  out.thickness.assign(count, first);
  out.total = count * first;
  return out;
}

void thinGrowthCurve(GrowthCurve& c, double total) {
  if (c.layerCount() == 0) return;
  attrib::LayerStack s;
  s.gapShare = c.layers.gapShare;
  for (size_t k = 1; k < c.nodes.size(); ++k)
    s.thickness.push_back((c.nodes[k] - c.nodes[k - 1]).norm());
  s.count = int(s.thickness.size());
  s.first = s.thickness.front();
  for (double t : s.thickness) s.total += t;
  if (s.total <= total) return;
  const Vec3 direction = (c.nodes.back() - c.nodes.front()).normalized();
  const attrib::LayerStack thin = limitTotal(s, total);
  const EntityId region = c.classification.back(), baseOn = c.classification.front();
  c.layers = thin;
  c.nodes = placeStraightNodes(c.nodes.front(), direction, thin);
  c.classification.assign(c.nodes.size(), region);
  c.classification[0] = baseOn;
}

}  // namespace galm::layers
