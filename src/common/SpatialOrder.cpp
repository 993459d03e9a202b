// Morton order of points (SpatialOrder.h).
#include "common/SpatialOrder.h"

#include <algorithm>
#include <cstdint>

namespace galm {

namespace {

// The 21 low bits of x spread to every third bit of a 63-bit word.
uint64_t spreadBits(uint64_t x) {
  x &= 0x1FFFFF;
  x = (x | x << 32) & 0x1F00000000FFFFULL;
  x = (x | x << 16) & 0x1F0000FF0000FFULL;
  x = (x | x << 8) & 0x100F00F00F00F00FULL;
  x = (x | x << 4) & 0x10C30C30C30C30C3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<size_t> mortonOrder(std::span<const Vec3> points) {
  std::vector<size_t> order(points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (points.empty()) return order;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double cells = double((1 << 21) - 1);
  std::vector<uint64_t> code(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      const double span = hi[a] - lo[a];
      const double t = span > 0 ? (points[i][a] - lo[a]) / span : 0.0;
      c |= spreadBits(uint64_t(std::clamp(t, 0.0, 1.0) * cells)) << a;
    }
    code[i] = c;
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
  return order;
}

}  // namespace galm
