#include "layers/PrismTemplates.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/Predicates.h"
#include "mesh/Quality.h"
#include "common/Error.h"

namespace galm::layers {

namespace {

void requireDistinct(const std::array<int, 3>& ids) {
  if (ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0])
    throw Error(ErrorKind::Internal, "prism template: base vertex IDs must be distinct, got " +
                                std::to_string(ids[0]) + " " + std::to_string(ids[1]) + " " +
                                std::to_string(ids[2]));
}

// Templates of Fig. 7.8 with reference vertex 0 (p1 = 1, p2 = 2), each tet positive for a
// right prism. The top tet at r's edge is common; the pyramid (r; p1 p2 p2' p1') that
// remains is cut along the p1-p2 quad's diagonal, which is all that tells A from B.
constexpr PrismTets kTemplateA = {{{0, 4, 5, 3}, {0, 1, 2, 5}, {0, 1, 5, 4}}};
constexpr PrismTets kTemplateB = {{{0, 4, 5, 3}, {0, 1, 2, 4}, {0, 4, 2, 5}}};

}  // namespace

std::array<int, 2> quadDiagonal(int idA, int idB) {
  if (idA == idB)
    throw Error(ErrorKind::Internal, "quad diagonal: base vertex IDs must differ, got " +
                                std::to_string(idA) + " twice");
  // 7.3: node l of the lower-ID vertex to node l + 1 of the other.
  return idA < idB ? std::array<int, 2>{0, 2} : std::array<int, 2>{1, 3};
}

std::array<int, 2> prismQuadDiagonal(const std::array<int, 3>& baseIds, int side) {
  if (side < 0 || side > 2)
    throw Error(ErrorKind::Internal, "prism quad diagonal: side must be 0..2");
  const int a = side, b = (side + 1) % 3;
  return baseIds[a] < baseIds[b] ? std::array<int, 2>{a, b + 3}
         : baseIds[b] < baseIds[a] ? std::array<int, 2>{b, a + 3}
                                   : quadDiagonal(baseIds[a], baseIds[b]);  // throws
}

const PrismTets& templateTets(PrismTemplate kind) {
  return kind == PrismTemplate::A ? kTemplateA : kTemplateB;
}

int rotatePrismIndex(int i, int r) { return (i % 3 + r) % 3 + 3 * (i / 3); }

PrismSplit splitPrismByTemplate(const std::array<int, 3>& baseIds) {
  requireDistinct(baseIds);
  PrismSplit split;
  // The reference is the lowest-ID base vertex: both of its quads have their diagonal
  // starting at its bottom node, exactly the two diagonals the common top tet (r, p1',
  // p2', r') needs. Rotation is cyclic, so orientation (and positivity) is preserved.
  split.reference = int(std::min_element(baseIds.begin(), baseIds.end()) - baseIds.begin());
  const int p1 = (split.reference + 1) % 3, p2 = (split.reference + 2) % 3;
  split.kind = baseIds[p1] < baseIds[p2] ? PrismTemplate::A : PrismTemplate::B;
  const PrismTets& canonical = templateTets(split.kind);
  for (int t = 0; t < 3; ++t)
    for (int v = 0; v < 4; ++v)
      split.tets[t][v] = rotatePrismIndex(canonical[t][v], split.reference);
  return split;
}

PrismTets splitPrism(const std::array<int, 3>& baseIds) {
  return splitPrismByTemplate(baseIds).tets;
}

PrismTets splitPrism(const std::array<int, 6>& globalIds) {
  return splitPrism(std::array<int, 3>{globalIds[0], globalIds[1], globalIds[2]});
}

PrismCheck checkPrismTets(const std::array<Vec3, 6>& points, const PrismTets& tets,
                          const PrismCheckOptions& options) {
  PrismCheck check;
  bool allPositive = true;
  for (int t = 0; t < 3; ++t) {
    const Vec3& a = points[tets[t][0]];
    const Vec3& b = points[tets[t][1]];
    const Vec3& c = points[tets[t][2]];
    const Vec3& d = points[tets[t][3]];
    // Positivity by the exact predicate: a nearly flat tet in a thin first layer is the
    // normal case here, and a floating-point determinant can get its sign wrong.
    check.positive[t] = orient3d(a, b, c, d) > 0;
    allPositive = allPositive && check.positive[t];
    double angles[6];
    mesh::tetDihedralAngles(a, b, c, d, angles);
    check.maxDihedralPerTet[t] = *std::max_element(angles, angles + 6);
    if (check.worstTet < 0 || check.maxDihedralPerTet[t] > check.maxDihedralDeg) {
      check.maxDihedralDeg = check.maxDihedralPerTet[t];
      check.worstTet = t;
    }
  }
  // A positive tet can still be a sliver or a needle that fails later (6.2.3): the dihedral
  // bound is what keeps prisms whose growth curves lean far from the face normal out.
  check.valid = allPositive && check.maxDihedralDeg < options.maxDihedralDeg;
  return check;
}

PrismCheck checkPrism(const std::array<Vec3, 6>& points, const std::array<int, 3>& baseIds,
                      const PrismCheckOptions& options) {
  return checkPrismTets(points, splitPrism(baseIds), options);
}

PrismStackCheck checkPrismStack(const std::array<std::span<const Vec3>, 3>& curves,
                                const std::array<int, 3>& baseIds,
                                const PrismCheckOptions& options) {
  const PrismTets tets = splitPrism(baseIds);  // one template for the whole stack
  PrismStackCheck stack;
  const size_t nodes = std::min({curves[0].size(), curves[1].size(), curves[2].size()});
  for (size_t l = 0; l + 1 < nodes; ++l) {
    const std::array<Vec3, 6> points = {curves[0][l],     curves[1][l],     curves[2][l],
                                        curves[0][l + 1], curves[1][l + 1], curves[2][l + 1]};
    PrismCheck check = checkPrismTets(points, tets, options);
    stack.maxDihedralDeg = std::max(stack.maxDihedralDeg, check.maxDihedralDeg);
    if (!check.valid && stack.firstInvalid < 0) stack.firstInvalid = int(l);
    stack.valid = stack.valid && check.valid;
    stack.layers.push_back(check);
  }
  return stack;
}

}  // namespace galm::layers
