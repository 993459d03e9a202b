#include "thin/Waves.h"

#include <set>

namespace galm::thin {
namespace {

class Router {
 public:
  Router(const WaveGraph& g, int maxColumns) : g_(g), maxColumns_(maxColumns) {
    out_.steps.resize(g.columns.size());
  }

  WaveRouting run() {
    for (size_t ci = 0; ci < g_.columns.size(); ++ci) {
      const WaveGraph::Column& c = g_.columns[ci];
      if (!c.open || out_.steps[ci].wave >= 0) continue;
      std::vector<int> fixed;
      for (int s = 0; s < 3; ++s)
        if (c.type[s] == SideType::Constrained) fixed.push_back(s);
      if (fixed.empty()) continue;
      if (fixed.size() == 3 || !route(int(ci), fixed)) out_.failed.push_back(int(ci));
      else ++out_.waves;
    }
    return std::move(out_);
  }

 private:
  // The column across side s of c, if that side is shared ({-1, -1} if not).
  std::pair<int, int> across(int c, int s) const {
    if (g_.columns[c].type[s] != SideType::Shared) return {-1, -1};
    return g_.across(c, s);
  }

  // True if column n may join a wave: open, on no wave, and no side of it borders a
  // column already on a wave except through `via`.
  bool joinable(int n, int via) const {
    if (!g_.columns[n].open || out_.steps[n].wave >= 0) return false;
    for (int s = 0; s < 3; ++s) {
      int o = across(n, s).first;
      if (o >= 0 && o != via && out_.steps[o].wave >= 0) return false;
    }
    return true;
  }

  bool route(int start, const std::vector<int>& fixed) {
    // Breadth-first over (column, entry side); the first column's entry is a fixed side.
    struct Step {
      int column, entry, from, fromSide;  // fromSide: the side of `from` that led here
    };
    std::vector<Step> steps{{start, fixed[0], -1, -1}};
    std::set<int> seen{start};
    for (size_t i = 0; i < steps.size() && int(i) < maxColumns_; ++i) {
      const Step st = steps[i];
      const WaveGraph::Column& c = g_.columns[st.column];
      for (int e = 0; e < 3; ++e) {
        if (e == st.entry) continue;
        if (st.column == start && fixed.size() == 2 && e == fixed[1]) continue;
        if (c.type[e] == SideType::Constrained) continue;
        if (c.type[e] == SideType::Boundary) {
          // Found: mark the chain back to the start.
          int at = int(i), exitSide = e, nextColumn = -1;
          while (at >= 0) {
            WaveStep& w = out_.steps[steps[at].column];
            w = {out_.waves, steps[at].entry, exitSide, nextColumn};
            nextColumn = steps[at].column;
            exitSide = steps[at].fromSide;
            at = steps[at].from;
          }
          return true;
        }
        auto [n, entryOfN] = across(st.column, e);
        if (n < 0 || entryOfN < 0 || seen.count(n) || !joinable(n, st.column)) continue;
        seen.insert(n);
        steps.push_back({n, entryOfN, int(i), e});
      }
    }
    return false;
  }

  const WaveGraph& g_;
  const int maxColumns_;
  WaveRouting out_;
};

}  // namespace

WaveRouting routeWaves(const WaveGraph& graph, int maxColumns) {
  return Router(graph, maxColumns).run();
}

}  // namespace galm::thin
