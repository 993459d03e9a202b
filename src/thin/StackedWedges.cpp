// Refinement through the thickness: the steps of ColumnRefiner in order, and the node
// levels along a path. Each step lives in the file of its concept (ColumnRefiner.h).

#include "thin/StackedWedges.h"

#include <algorithm>
#include <cmath>

#include "thin/ColumnRefiner.h"

namespace galm::thin {

using mesh::Mesh;

StackResult ColumnRefiner::run() {
  findCandidates();
  collectColumns(false);
  routeWaves();
  reposition();
  splitPaths();
  collectColumns(true);
  plan();
  rebuild();
  for (const Column& c : columns_)
    if (c.keep && !c.dropped && c.why)
      for (int id : c.path) result_.columnReason[paths_[id].front().index] = c.why;
  return result_;
}

std::vector<double> pathLevels(int n, double wallRatio) {
  // Heights grow geometrically from each wall to the middle with ratio r per element, so
  // that the middle element is wallRatio times the wall element.
  std::vector<double> h(n, 1.0);
  int half = n / 2;
  double r = half > 0 && wallRatio > 0 ? std::pow(wallRatio, 1.0 / std::max(1, (n - 1) / 2)) : 1;
  for (int i = 0; i < n; ++i) {
    int fromWall = std::min(i, n - 1 - i);
    h[i] = std::pow(r, fromWall);
  }
  std::vector<double> s(n + 1, 0.0);
  for (int i = 0; i < n; ++i) s[i + 1] = s[i] + h[i];
  for (double& x : s) x /= s[n];
  return s;
}

StackResult refineThroughThickness(Mesh& mesh, const model::Model& model,
                                   const OppositeSearch& search, const StackOptions& options) {
  return ColumnRefiner(mesh, model, search, options).run();
}

}  // namespace galm::thin
