#include "thin/CentroidSplit.h"

#include <cstdlib>
#include <limits>
#include <set>
#include <utility>

namespace galm::thin {
namespace {

// The states (steps of x, steps of y) a side order passes through.
std::set<std::pair<int, int>> statesOf(const SideOrder& side) {
  std::set<std::pair<int, int>> s{{0, 0}};
  int x = 0, y = 0;
  for (uint8_t step : side) {
    (step == 0 ? x : y)++;
    s.insert({x, y});
  }
  return s;
}

// The order of the side between path P (0 in the order when pathFirst) and Z, given how
// many steps P has made before each of Z's.
SideOrder sideTowardsZ(const std::vector<int>& before, int n, bool pathFirst) {
  const uint8_t p = pathFirst ? 0 : 1, z = pathFirst ? 1 : 0;
  SideOrder s;
  int done = 0;
  for (int k = 0; k < n; ++k) {
    for (; done < before[k]; ++done) s.push_back(p);
    s.push_back(z);
  }
  for (; done < n; ++done) s.push_back(p);
  return s;
}

}  // namespace

std::optional<CentroidSplitSides> centroidSplitSides(const std::array<SideOrder, 3>& outer, int n) {
  for (const SideOrder& s : outer)
    if (int(s.size()) != 2 * n) return std::nullopt;
  std::array<std::set<std::pair<int, int>>, 3> states;
  for (int i = 0; i < 3; ++i) states[i] = statesOf(outer[i]);
  // Every triple (c0, c1, c2) of steps made that all three old sides pass through.
  std::vector<std::array<int, 3>> triples;
  for (auto [c0, c1] : states[0])
    for (int c2 = 0; c2 <= n; ++c2)
      if (states[1].count({c1, c2}) && states[2].count({c2, c0})) triples.push_back({c0, c1, c2});
  const int m = int(triples.size());
  // cost[k][t]: the least sum over levels 0..k of how far each path is from the middle of
  // its step at Z's step (in half steps), with Z's step k at triple t.
  const long inf = std::numeric_limits<long>::max() / 4;
  std::vector<std::vector<long>> cost(n, std::vector<long>(m, inf));
  std::vector<std::vector<int>> from(n, std::vector<int>(m, -1));
  auto away = [&](int k, const std::array<int, 3>& t) {
    long d = 0;
    for (int c : t) d += std::labs(2L * c - (2L * k + 1));
    return d;
  };
  for (int k = 0; k < n; ++k)
    for (int t = 0; t < m; ++t) {
      if (k == 0) {
        cost[0][t] = away(0, triples[t]);
        continue;
      }
      for (int u = 0; u < m; ++u) {
        const auto& a = triples[u];
        const auto& b = triples[t];
        if (cost[k - 1][u] >= inf || a[0] > b[0] || a[1] > b[1] || a[2] > b[2]) continue;
        long c = cost[k - 1][u] + away(k, b);
        if (c < cost[k][t]) {
          cost[k][t] = c;
          from[k][t] = u;
        }
      }
    }
  int best = -1;
  for (int t = 0; t < m; ++t)
    if (cost[n - 1][t] < inf && (best < 0 || cost[n - 1][t] < cost[n - 1][best])) best = t;
  if (best < 0) return std::nullopt;
  CentroidSplitSides out;
  for (auto& b : out.before) b.assign(n, 0);
  for (int k = n - 1, t = best; k >= 0; t = from[k][t], --k)
    for (int j = 0; j < 3; ++j) out.before[j][k] = triples[t][j];
  for (int i = 0; i < 3; ++i) {
    const int next = (i + 1) % 3;
    out.sides[i] = {outer[i], sideTowardsZ(out.before[next], n, true),
                    sideTowardsZ(out.before[i], n, false)};
  }
  return out;
}

}  // namespace galm::thin
