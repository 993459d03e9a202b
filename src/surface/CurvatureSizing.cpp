#include "surface/CurvatureSizing.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace galm::surface {

double robustFaceCurvature(const model::Model& model, int face) {
  constexpr int kGrid = 12;
  model::ParamRange r = model.paramRange(EntityId{2, face});
  std::vector<double> k;
  k.reserve(kGrid * kGrid);
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      Vec2 uv(r.lo.x() + (r.hi.x() - r.lo.x()) * (i + 0.5) / kGrid,
              r.lo.y() + (r.hi.y() - r.lo.y()) * (j + 0.5) / kGrid);
      if (!model.faceContains(face, uv)) continue;
      model::Curvature c = model.curvature(face, uv);
      double kmax = std::max(std::abs(c.kmin), std::abs(c.kmax));
      if (std::isfinite(kmax)) k.push_back(kmax);
    }
  if (k.empty()) return 0.0;
  std::sort(k.begin(), k.end());
  return k[std::min(k.size() - 1, size_t(0.9 * double(k.size())))];
}

double edgeCurvature(const model::Model& model, int edge) {
  constexpr int kSamples = 16;
  model::ParamRange r = model.paramRange(EntityId{1, edge});
  const double t0 = r.lo.x(), t1 = r.hi.x();
  if (!(t1 > t0) || model.measure(EntityId{1, edge}) <= 0.0) return 0.0;
  double kmax = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    double a = t0 + (t1 - t0) * i / kSamples, b = t0 + (t1 - t0) * (i + 1) / kSamples;
    double ds = (model.edgePoint(edge, b) - model.edgePoint(edge, a)).norm();
    if (ds <= 0.0) continue;
    double k = (model.edgeTangent(edge, b) - model.edgeTangent(edge, a)).norm() / ds;
    if (std::isfinite(k)) kmax = std::max(kmax, k);
  }
  return kmax;
}

CurvatureSizes computeCurvatureSizes(const model::Model& model, int elementsPerCircle,
                                     double minSize, double maxSize) {
  CurvatureSizes s;
  s.faces.assign(model.count(2), maxSize);
  s.edges.assign(model.count(1), maxSize);
  if (elementsPerCircle <= 0) return s;
  auto sizeOf = [&](double k) {
    if (k <= 0.0) return maxSize;
    return std::clamp(2.0 * std::numbers::pi / (elementsPerCircle * k), minSize, maxSize);
  };
  for (int f = 0; f < model.count(2); ++f) s.faces[f] = sizeOf(robustFaceCurvature(model, f));
  for (int e = 0; e < model.count(1); ++e) s.edges[e] = sizeOf(edgeCurvature(model, e));
  return s;
}

}  // namespace galm::surface
