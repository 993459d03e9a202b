#include "thin/WedgeSweep.h"

namespace galm::thin {

SideOrder zigzagSide(const std::vector<bool>& xFirst) {
  SideOrder s;
  for (bool x : xFirst) {
    s.push_back(x ? 0 : 1);
    s.push_back(x ? 1 : 0);
  }
  return s;
}

SideOrder diagonalSide(int n, bool xFirst) {
  SideOrder s(2 * n, xFirst ? 1 : 0);
  for (int i = 0; i < n; ++i) s[i] = xFirst ? 0 : 1;
  return s;
}

SideKind kindOf(const SideOrder& side) {
  int n = int(side.size()) / 2, x = 0;
  bool zigzag = true;
  for (size_t i = 0; i < side.size(); ++i) {
    x += side[i] == 0;
    if (i % 2 == 1 && x != int(i + 1) / 2) zigzag = false;
  }
  if (zigzag) return SideKind::Zigzag;
  if (side == diagonalSide(n, true) || side == diagonalSide(n, false)) return SideKind::Diagonal;
  return SideKind::General;
}

std::optional<std::vector<int>> sweepOrder(const SideOrder& ab, const SideOrder& bc,
                                           const SideOrder& ca, const std::array<int, 3>& n) {
  if (int(ab.size()) != n[0] + n[1] || int(bc.size()) != n[1] + n[2] ||
      int(ca.size()) != n[2] + n[0])
    return std::nullopt;
  // side[p] holds the two paths it joins: (first, second) = (0, 1), (1, 2), (2, 0).
  const SideOrder* side[3] = {&ab, &bc, &ca};
  std::array<int, 3> at{0, 0, 0};  // vertices climbed on each path
  std::vector<int> out;
  const int total = n[0] + n[1] + n[2];
  while (int(out.size()) < total) {
    int step = -1;
    for (int p = 0; p < 3 && step < 0; ++p) {
      if (at[p] >= n[p]) continue;
      // Path p is the first path of side p and the second of side (p + 2) % 3.
      const SideOrder& s1 = *side[p];
      const SideOrder& s2 = *side[(p + 2) % 3];
      int q1 = (p + 1) % 3, q2 = (p + 2) % 3;
      bool ok1 = s1[at[p] + at[q1]] == 0;
      bool ok2 = s2[at[q2] + at[p]] == 1;
      if (ok1 && ok2) step = p;
    }
    if (step < 0) return std::nullopt;
    out.push_back(step);
    ++at[step];
  }
  return out;
}

SideOrder sideOf(const std::vector<int>& sweep, int x, int y) {
  SideOrder s;
  for (int p : sweep) {
    if (p == x) s.push_back(0);
    else if (p == y) s.push_back(1);
  }
  return s;
}

std::vector<std::array<std::array<int, 2>, 4>> sweepTets(const std::vector<int>& sweep) {
  std::vector<std::array<std::array<int, 2>, 4>> out;
  std::array<int, 3> at{0, 0, 0};
  for (int p : sweep) {
    out.push_back({{{0, at[0]}, {1, at[1]}, {2, at[2]}, {p, at[p] + 1}}});
    ++at[p];
  }
  return out;
}

}  // namespace galm::thin
