#include "layers/GrowthCurve.h"

#include <cmath>
#include <stdexcept>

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
    throw std::invalid_argument("growth curve: direction is zero or not finite");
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
    throw std::invalid_argument("growth curve: interior nodes need a model region, got " +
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

}  // namespace galm::layers
