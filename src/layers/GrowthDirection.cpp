#include "layers/GrowthDirection.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include "common/Error.h"

namespace galm::layers {

namespace {

// Normalised copies of the input: the candidates below are equidistant only from unit
// vectors, and callers' normals carry round-off.
std::vector<Vec3> unitNormals(std::span<const Vec3> faceNormals) {
  if (faceNormals.empty())
    throw Error(ErrorKind::Internal, "growth direction: no face-use normals");
  std::vector<Vec3> units;
  units.reserve(faceNormals.size());
  for (size_t i = 0; i < faceNormals.size(); ++i) {
    const double len = faceNormals[i].norm();
    if (!std::isfinite(len) || len == 0.0)
      throw Error(ErrorKind::Internal, "growth direction: normal " + std::to_string(i) +
                                  " is zero or not finite");
    units.push_back(faceNormals[i] / len);
  }
  return units;
}

Vec3 averageOf(const std::vector<Vec3>& units) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& n : units) sum += n;
  return sum;
}

// Any unit vector perpendicular to the unit vector n (for antipodal pairs, whose
// equidistant set is the whole great circle normal to them).
Vec3 anyPerpendicular(const Vec3& n) {
  const Vec3 axis = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(axis).normalized();
}

// Keeps the best candidate: larger min dot, ties (within tolerance) broken towards the
// average normal so that symmetric inputs give the symmetric answer. The closeness to the
// average is compared within the tolerance too: candidates a round-off apart in it (the
// average and a triple's circumcentre over three nearly equal normals, 1e-8 apart) would
// otherwise be chosen by round-off, and the same part in other units would grow its
// curves 1e-8 apart; the earlier candidate (the average first) stays.
struct Best {
  const std::vector<Vec3>& units;
  Vec3 average;  // unit average normal, or zero
  double tie;
  GrowthDirection result{};
  double closeness = -std::numeric_limits<double>::infinity();

  void offer(const Vec3& raw) {
    const double len = raw.norm();
    if (!(len > 1e-300) || !std::isfinite(len)) return;
    const Vec3 d = raw / len;
    const double score = minDotWith(d, units);
    const double close = d.dot(average);
    if (score > result.minDot + tie ||
        (score >= result.minDot - tie && close > closeness + tie)) {
      result.direction = d;
      result.minDot = score;
      closeness = close;
    }
  }
  void offerBothSigns(const Vec3& raw) {
    offer(raw);
    offer(-raw);
  }
};

}  // namespace

double minDotWith(const Vec3& direction, std::span<const Vec3> faceNormals) {
  double worst = std::numeric_limits<double>::infinity();
  for (const Vec3& n : faceNormals) worst = std::min(worst, direction.dot(n));
  return worst;
}

GrowthDirection growthDirection(std::span<const Vec3> faceNormals,
                                const GrowthDirectionOptions& options) {
  const std::vector<Vec3> units = unitNormals(faceNormals);
  const size_t n = units.size();
  const Vec3 sum = averageOf(units);
  const double sumLen = sum.norm();
  Best best{units, sumLen > 1e-12 ? Vec3(sum / sumLen) : Vec3(Vec3::Zero()),
            options.tieTolerance};
  best.result.minDot = -std::numeric_limits<double>::infinity();

  // Start from the average normal (the thesis' choice, 5.7): it is the answer whenever it
  // is already equidistant from the active normals, and it is a safe fallback.
  best.offer(sum);
  // At the optimum d of max min_i d.n_i on the sphere, KKT gives sum_i l_i n_i = 2 mu d with
  // l_i >= 0 on the active normals (those attaining the min); by Caratheodory at most 3
  // of them are needed, and all active ones are equidistant from d. So d is a normal itself,
  // the equidistant direction of a pair, or of a triple; enumerate all of them.
  for (size_t i = 0; i < n; ++i) {
    best.offer(units[i]);
    for (size_t j = i + 1; j < n; ++j) {
      // On the great circle equidistant from n_i and n_j the dot is largest at the
      // normalised bisector; its opposite is the stationary point with mu < 0.
      const Vec3 pairSum = units[i] + units[j];
      if (pairSum.norm() > 1e-12) {
        best.offerBothSigns(pairSum);
      } else {
        best.offerBothSigns(anyPerpendicular(units[i]));  // antipodal pair: all tied at 0
      }
      for (size_t k = j + 1; k < n; ++k) {
        // d.n_i = d.n_j = d.n_k means d is normal to the plane through the three tips:
        // (n_j - n_i) x (n_k - n_i). This also covers three normals on one great circle
        // (equal dots of 0 along that circle's axis) without a singular solve.
        best.offerBothSigns((units[j] - units[i]).cross(units[k] - units[i]));
      }
    }
  }
  best.result.visible = best.result.minDot > 0.0;
  return best.result;
}

GrowthDirection averageNormalDirection(std::span<const Vec3> faceNormals) {
  const std::vector<Vec3> units = unitNormals(faceNormals);
  const Vec3 sum = averageOf(units);
  GrowthDirection result;
  const double len = sum.norm();
  if (!(len > 1e-12)) return result;  // normals cancel: no average direction
  result.direction = sum / len;
  result.minDot = minDotWith(result.direction, units);
  result.visible = result.minDot > 0.0;
  return result;
}

}  // namespace galm::layers
