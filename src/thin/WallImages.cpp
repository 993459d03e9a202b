// The image of a reference vertex on the opposite wall of a thin body, and the model entity
// its path runs on.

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

std::optional<Located> BodyRemesher::image(Entity v) const {
  if (auto r = reused_.find(v); r != reused_.end())
    return Located{mesh_.point(r->second), mesh_.param(r->second), mesh_.classification(r->second)};
  auto f = forced_.find(v);
  const EntityId forced = f == forced_.end() ? EntityId{} : f->second;
  auto it = images_.find(v);
  if (it != images_.end() && it->second.first == forced) return it->second.second;
  std::optional<Located> img = forced.valid() ? forcedImage(v, forced) : freeImage(v);
  images_[v] = {forced, img};
  return img;
}

std::optional<Located> BodyRemesher::forcedImage(Entity v, EntityId on) const {
  if (on.dim == 0) return Located{model_.vertexPoint(on.tag), Vec2::Zero(), on};
  model::ClosestPoint c = model_.closestPointOnEdge(on.tag, mesh_.point(v));
  return Located{c.point, c.param, on};
}

std::optional<Located> BodyRemesher::freeImage(Entity v) const {
  const Vec3& x = mesh_.point(v);
  EntityId on = mesh_.classification(v);
  std::optional<Located> best;
  double bestD = 1e300;
  auto offer = [&](const Located& l) {
    double d = (l.point - x).norm();
    if (d < bestD) {
      bestD = d;
      best = l;
    }
  };
  auto good = [&] { return best && bestD <= 1.5 * walls_.thickness && bestD > 0; };
  if (on.dim == 0) {
    for (int w = 0; w < model_.count(0); ++w) {
      EntityId W{0, w};
      if (!onOpp(W) || onRef(W) || cornerOwner(w) != on.tag) continue;
      offer({model_.vertexPoint(w), Vec2::Zero(), W});
    }
    if (good()) return best;
  }
  // A ref model edge inside the walls maps onto an opposite edge only if all of it does
  // (a crease on both walls); one that runs beside a narrow opposite face, or across
  // faces, maps onto the faces, and the opposite edges it passes are imprinted.
  // A corner with no opposite corner: onto an opposite edge next to the same side strip,
  // or onto the edge that a ref edge at the corner maps onto.
  if (!sideFacesAt(on).empty() || (on.dim == 1 && matchedEdge(on.tag) >= 0)) {
    if (std::optional<Located> l = nearestOppositeEdge(x, on)) return l;
  } else if (on.dim == 0) {
    for (int e : model_.upward(on))
      if (int m = onRef({1, e}) ? matchedEdge(e) : -1; m >= 0) {
        model::ClosestPoint c = model_.closestPointOnEdge(m, x);
        return Located{c.point, c.param, {1, m}};
      }
  }
  best = faceImage(v);
  bestD = best ? (best->point - x).norm() : 1e300;
  lastImageDistance_ = bestD;
  if (best && bestD <= 2.5 * walls_.thickness && bestD > 0) return best;
  return std::nullopt;
}

bool BodyRemesher::facesCorner(EntityId ref, EntityId opp) const {
  std::set<int> seen;
  for (int f : closure_.facesAt(ref))
    if (auto it = walls_.oppositesOfRef.find(f); it != walls_.oppositesOfRef.end())
      seen.insert(it->second.begin(), it->second.end());
  for (int g : closure_.facesAt(opp))
    if (walls_.opp.count(g) && !seen.count(g)) return false;
  return true;
}

int BodyRemesher::cornerOwner(int w) const {
  if (auto it = owner_.find(w); it != owner_.end()) return it->second;
  int best = -1;
  double bestD = 1e300;
  for (int r = 0; r < model_.count(0); ++r) {
    if (!onRef({0, r}) || onOpp({0, r}) || !facesCorner({0, r}, {0, w})) continue;
    if (double d = (model_.vertexPoint(r) - model_.vertexPoint(w)).norm(); d < bestD) {
      bestD = d;
      best = r;
    }
  }
  return owner_[w] = best;
}

std::optional<Located> BodyRemesher::faceImage(Entity v) const {
  const Vec3& x = mesh_.point(v);
  std::optional<Located> best;
  double bestD = 1e300;
  for (int g : walls_.candidatesFor(mesh_.classification(v))) {
    if (!walls_.opp.count(g)) continue;
    model::ClosestPoint c = model_.closestPointOnFace(g, x, guessOn(v, g));
    if (double d = (c.point - x).norm(); d < bestD) {
      bestD = d;
      best = Located{c.point, c.param, {2, g}};
    }
  }
  return best;
}

std::optional<Located> BodyRemesher::nearestOppositeEdge(const Vec3& x, EntityId on) const {
  std::set<int> sides = sideFacesAt(on);
  std::optional<Located> best;
  double bestD = 1e300;
  for (int e = 0; e < model_.count(1); ++e) {
    EntityId E{1, e};
    if (!onOpp(E) || onRef(E)) continue;
    std::set<int> s = sideFacesAt(E);
    bool ok = on.dim == 1 ? s == sides : std::includes(sides.begin(), sides.end(), s.begin(), s.end());
    if (!ok) continue;
    model::ClosestPoint c = model_.closestPointOnEdge(e, x);
    if (c.distance < bestD) {
      bestD = c.distance;
      best = Located{c.point, c.param, E};
    }
  }
  if (best && bestD <= walls_.reach(!sides.empty()) && bestD > 0) return best;
  return std::nullopt;
}

int BodyRemesher::matchedEdge(int e) const {
  auto it = matched_.find(e);
  if (it != matched_.end()) return it->second;
  int match = -2;
  for (Entity v : mesh_.entities(0)) {
    if (mesh_.classification(v) != EntityId{1, e}) continue;
    std::optional<Located> l = nearestOppositeEdge(mesh_.point(v), {1, e});
    int m = l ? l->on.tag : -1;
    // (Only where the walls are offsets of each other there: the closest point on the
    // opposite faces is on that edge too. Two tangent edges of walls that are not
    // offsets, such as fillets of equal radius, do not face each other.)
    if (m >= 0 && sideFacesAt({1, e}).empty()) {
      std::optional<Located> f = faceImage(v);
      if (!f || (f->point - l->point).norm() > 0.25 * walls_.thickness) m = -1;
    }
    if (match == -2) match = m;
    if (m != match) match = -1;
    if (match == -1) break;
  }
  // (A seam is matched only with a seam: either one is an artefact of its face's
  // parametrisation.)
  auto seam = [&](int edge) { return model_.upward({1, edge}).size() == 1; };
  if (match >= 0 && seam(match) != seam(e)) match = -1;
  return matched_[e] = std::max(match, -1);
}

Located BodyRemesher::project(Located l, std::optional<Vec2> guess) const {
  if (l.on.dim == 2) {
    model::ClosestPoint c = model_.closestPointOnFace(l.on.tag, l.point, guess);
    return {c.point, c.param, l.on};
  }
  if (l.on.dim == 1) {
    model::ClosestPoint c = model_.closestPointOnEdge(l.on.tag, l.point);
    return {c.point, c.param, l.on};
  }
  return l;
}

std::optional<Vec2> BodyRemesher::guessOn(Entity v, int g) const {
  auto it = oppositeOf_.find(v);
  if (it == oppositeOf_.end()) return std::nullopt;
  return paramGuess(mesh_, it->second, g);
}

EntityId BodyRemesher::pathEntity(EntityId a, EntityId b, int region) const {
  if (a.dim == 1) {
    std::set<int> s = sideFacesAt(a);
    if (s.size() == 1) return {2, *s.begin()};
    return {3, region};
  }
  if (a.dim == 0 && b.dim == 0) {
    for (int e : model_.upward(a)) {
      const auto& ends = model_.boundary({1, e});
      if (std::find(ends.begin(), ends.end(), b.tag) != ends.end() && !onRef({1, e}) &&
          !onOpp({1, e}))
        return {1, e};
    }
  }
  if (a.dim == 0) {
    for (int f : sideFacesAt(a))
      if (closure_.onClosure(b, f)) return {2, f};
  }
  return {3, region};
}

std::optional<EntityId> BodyRemesher::common(EntityId a, EntityId b, int dim) const {
  return commonOpposite(model_, walls_, a, b, dim);
}
}  // namespace galm::thin
