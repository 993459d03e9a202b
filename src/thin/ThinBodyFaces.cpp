// The pairs of opposite walls of a thin body: which faces are reference walls, which
// opposite walls and which side strips between them.

#include "thin/BodyRemesher.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

std::string BodyRemesher::classifyFaces(int region, BodyRemesh& out) {
  if (layered_.count(region)) return "the region has boundary layers, which stay as they are";
  std::map<int, int> uses;
  for (FaceUse u : model_.usesOfRegion(region)) ++uses[u.face];
  std::map<int, int> shared;  // face -> the other region it bounds
  for (auto [f, count] : uses) {
    if (count > 1) return "face " + std::to_string(f) + " lies inside the region";
    for (int side : {-1, +1}) {
      auto r = model_.regionOf({f, side});
      if (r && *r != region) shared[f] = *r;
    }
    walls_.faces.insert(f);
  }
  std::vector<double> thickness;
  std::map<int, std::set<int>> opposites;
  for (int f : walls_.faces) {
    const auto& entries = entriesOf_[f];
    int with = 0;
    for (int i : entries) {
      const OppositeVertex& ov = search_.vertices[i];
      // A wall is thin where its paths are deficient (a face that sees its opposite
      // across N or more edges already has what was asked for).
      if (!ov.deficient(n_)) continue;
      ++with;
      opposites[f].insert(ov.oppositeFace);
      thickness.push_back((mesh_.point(ov.opposite) - mesh_.point(ov.vertex)).norm());
    }
    // Most of a wall's vertices have a deficient path; those that do not (near fillets
    // and edges, where the forward search runs out) get their image by projection.
    if (!entries.empty() && with >= 0.5 * double(entries.size())) thin_.insert(f);
  }
  if (thin_.empty()) return "no wall of the region has opposite vertices";
  // A robust thickness: the 90th percentile of the opposite-vertex distances (a few
  // searches end far away).
  std::sort(thickness.begin(), thickness.end());
  const double tmax = thickness[size_t(0.9 * double(thickness.size() - 1))];
  walls_.thickness = tmax;
  for (int f : walls_.faces) {
    if (thin_.count(f)) continue;
    double perimeter = 0;
    for (int e : model_.boundary({2, f})) perimeter += model_.measure({1, e});
    if (model_.measure({2, f}) > 0.75 * perimeter * tmax) {
      int with = 0;
      for (int i : entriesOf_[f]) with += search_.vertices[i].opposite.valid();
      std::ostringstream o;
      o << "face " << f << " is neither a thin wall (" << with << " of "
        << entriesOf_[f].size() << " vertices have an opposite vertex) nor a narrow side strip (area "
        << model_.measure({2, f}) << ", perimeter " << perimeter << ", thickness up to " << tmax << ")";
      return o.str();
    }
    walls_.sides.insert(f);
  }
  // Two sides: opposite walls differ, walls that meet at a model edge agree.
  std::map<int, int> colour;
  for (int seed : thin_) {
    if (colour.count(seed)) continue;
    colour[seed] = 0;
    std::vector<int> stack{seed};
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      auto visit = [&](int g, int c) -> bool {
        if (!thin_.count(g)) return true;
        auto it = colour.find(g);
        if (it == colour.end()) {
          colour[g] = c;
          stack.push_back(g);
          return true;
        }
        return it->second == c;
      };
      for (int g : opposites[f])
        if (g == f || !walls_.faces.count(g) || !visit(g, 1 - colour[f]))
          return "walls " + std::to_string(f) + " and " + std::to_string(g) +
                 " do not fall on two sides";
      for (int e : model_.boundary({2, f}))
        for (int g : model_.upward({1, e}))
          if (g != f && thin_.count(g) && !opposites[f].count(g) && !visit(g, colour[f]))
            return "walls " + std::to_string(f) + " and " + std::to_string(g) +
                   " do not fall on two sides";
    }
  }
  // The reference side is the one with more model faces: its extra model edges and
  // vertices then land inside faces of the other side, while every edge and vertex of
  // the other side has a counterpart to map onto. Ties: the side with more vertices.
  int faceCount[2] = {0, 0}, vertexCount[2] = {0, 0};
  for (auto [f, c] : colour) {
    ++faceCount[c];
    vertexCount[c] += int(entriesOf_[f].size());
  }
  int refColour = faceCount[1] != faceCount[0] ? (faceCount[1] > faceCount[0] ? 1 : 0)
                                               : (vertexCount[1] > vertexCount[0] ? 1 : 0);
  if (otherSide_) refColour = 1 - refColour;
  // A shared wall keeps its triangles (the other region's tets stand on them): it must be
  // on the reference wall, which the rebuild keeps. A shared side strip is re-made, and
  // the neighbour's tets on it are filled again (not those of a region rebuilt before:
  // its wedges would be lost).
  std::set<int> sharedColours;
  for (auto [f, other] : shared) {
    auto c = colour.find(f);
    if (c == colour.end()) {
      if (layered_.count(other))
        return "face " + std::to_string(f) + " is shared with region " + std::to_string(other) +
               ", which has boundary layers, and is not a thin wall of this region";
      if (rebuilt_.count(other))
        return "face " + std::to_string(f) + " is shared with region " + std::to_string(other) +
               ", which is rebuilt already, and is not a thin wall of this region";
      refill_.insert(f);
      continue;
    }
    sharedColours.insert(c->second);
  }
  if (sharedColours.size() > 1)
    return "both walls have faces shared with other regions (the opposite wall is re-made)";
  if (!sharedColours.empty()) {
    if (otherSide_) return "the wall shared with another region must be the reference";
    refColour = *sharedColours.begin();
  }
  for (auto [f, c] : colour) (c == refColour ? walls_.ref : walls_.opp).insert(f);
  if (walls_.opp.empty()) return "no opposite wall";
  out.reference.assign(walls_.ref.begin(), walls_.ref.end());
  out.opposite.assign(walls_.opp.begin(), walls_.opp.end());
  out.sides.assign(walls_.sides.begin(), walls_.sides.end());
  for (int f : walls_.ref) walls_.oppositesOfRef[f] = opposites[f];
  return "";
}
}  // namespace galm::thin
