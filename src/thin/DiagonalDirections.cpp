#include "thin/DiagonalDirections.h"

#include <cstddef>
#include <deque>
#include <map>

namespace galm::thin {

bool isCyclic(const DirectionProblem& p, int w) {
  const DirectionProblem::Wedge& wedge = p.wedges[w];
  bool first[3];
  for (int s = 0; s < 3; ++s) first[s] = p.quads[wedge.quad[s]].value == wedge.sameSense[s];
  return first[0] == first[1] && first[1] == first[2];
}

DirectionResult resolveDirections(DirectionProblem& p) {
  DirectionResult out;
  // The wedges on each quad (one or two).
  std::vector<std::vector<int>> wedgesOf(p.quads.size());
  for (size_t w = 0; w < p.wedges.size(); ++w)
    for (int q : p.wedges[w].quad) wedgesOf[q].push_back(int(w));
  auto flip = [&](int q) {
    p.quads[q].value = !p.quads[q].value;
    ++out.flips;
  };
  for (size_t start = 0; start < p.wedges.size(); ++start) {
    if (!isCyclic(p, int(start))) continue;
    struct Visit {
      int from;
      int via;
    };
    std::map<int, Visit> visited{{int(start), {-1, -1}}};
    std::deque<int> queue{int(start)};
    bool fixed = false;
    // Flips the last quad and the chain back to the start.
    auto flipBack = [&](int at, int last) {
      flip(last);
      for (; visited[at].via >= 0; at = visited[at].from) flip(visited[at].via);
      fixed = true;
    };
    while (!queue.empty() && !fixed) {
      int w = queue.front();
      queue.pop_front();
      for (int s = 0; s < 3 && !fixed; ++s) {
        int q = p.wedges[w].quad[s];
        if (p.quads[q].fixed || q == visited[w].via) continue;
        int other = -1;
        for (int x : wedgesOf[q])
          if (x != w) other = x;
        if (other < 0) {
          if (p.quads[q].boundary) flipBack(w, q);  // (c): out of the set
          continue;
        }
        if (visited.count(other)) continue;
        bool was = isCyclic(p, other);
        p.quads[q].value = !p.quads[q].value;
        bool now = isCyclic(p, other);
        p.quads[q].value = !p.quads[q].value;
        if (was || !now) {
          flipBack(w, q);  // (b) both valid, or (a) the neighbour stays valid
          continue;
        }
        visited[other] = {w, q};  // the flip would make it invalid: pass through it
        queue.push_back(other);
      }
    }
    if (!fixed) out.unresolved.push_back(int(start));
  }
  return out;
}

}  // namespace galm::thin
