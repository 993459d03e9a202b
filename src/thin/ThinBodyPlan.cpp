// The plan of a thin body's rebuild: paths from the reference vertices to their images and
// columns of stacked wedges, untangled and checked before the mesh is touched.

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

namespace {
std::string where(const Vec3& x) { return pointText(x); }
}  // namespace

Vec3 BodyRemesher::pointAt(Entity v, int level) const {
  return level == 0 ? mesh_.point(v) : paths_.at(v).points[level - 1].point;
}

BodyPath BodyRemesher::makePath(Entity v, const Located& img, int region) const {
  BodyPath p;
  p.on = pathEntity(mesh_.classification(v), img.on, region);
  const Vec3 a = mesh_.point(v);
  std::optional<Vec2> guess;
  if (p.on.dim == 2) guess = paramGuess(mesh_, v, p.on.tag);
  for (int k = 1; k < n_; ++k) {
    Vec3 x = a + levels_[k] * (img.point - a);
    Located l{x, Vec2::Zero(), p.on};
    if (p.on.dim == 2) {
      model::ClosestPoint c = model_.closestPointOnFace(p.on.tag, x, guess);
      guess = c.param;
      l = {c.point, c.param, p.on};
    } else if (p.on.dim == 1) {
      model::ClosestPoint c = model_.closestPointOnEdge(p.on.tag, x);
      l = {c.point, c.param, p.on};
    }
    p.points.push_back(l);
  }
  p.points.push_back(img);
  return p;
}

std::string BodyRemesher::keepAcrossEdge(int e, int foreign, const std::function<void()>& save) {
  Entity from;
  BodyPath* path = nullptr;
  for (auto& [v, p] : paths_)
    if (p.on == EntityId{1, e}) {
      from = v;
      path = &p;
      break;
    }
  const std::string what = "model edge " + std::to_string(e) + " across the thickness, shared with face " +
                           std::to_string(foreign) + " outside the body, ";
  if (!path) return what + "has no path of a reference corner along it";
  auto chainOf = [&] { return chainAlongEdge(mesh_, from, EntityId{1, e}, size_t(4 * n_ + 6)); };
  std::vector<Entity> chain = chainOf();
  while (int(chain.size()) - 1 < n_) {
    size_t longest = 0;
    double length = -1;
    for (size_t i = 0; i + 1 < chain.size(); ++i) {
      const double l = (mesh_.point(chain[i + 1]) - mesh_.point(chain[i])).norm();
      if (l > length) longest = i, length = l;
    }
    const model::ClosestPoint c = model_.closestPointOnEdge(
        e, 0.5 * (mesh_.point(chain[longest]) + mesh_.point(chain[longest + 1])));
    save();
    if (!mesh::splitEdge(mesh_, mesh_.findEdge(chain[longest], chain[longest + 1]), c.point, c.param))
      return what + "cannot be split into " + std::to_string(n_) + " edges near " + where(c.point);
    chain = chainOf();
  }
  if (int(chain.size()) - 1 != n_)
    return what + "has " + std::to_string(chain.size() - 1) + " edges, more than the " +
           std::to_string(n_) + " asked";
  if ((mesh_.point(chain.back()) - path->points.back().point).norm() > 1e-6 * walls_.thickness)
    return what + "does not end at the image of its reference corner";
  path->existing.assign(chain.begin() + 1, chain.end());
  for (int k = 0; k < n_; ++k) {
    const Entity v = chain[size_t(k) + 1];
    path->points[size_t(k)] = Located{mesh_.point(v), mesh_.param(v), mesh_.classification(v)};
  }
  return "";
}

void BodyRemesher::untangle(const std::set<Entity>& tangled, int region) {
  std::map<Entity, Located> moved;
  for (Entity v : tangled) {
    const Located& img = paths_.at(v).points.back();
    if (forced_.count(v) || reused_.count(v)) {  // (a seam's image stays where it is)
      straighten(v, img.point, region);
      continue;
    }
    if (img.on.dim == 0) continue;
    Vec3 mean = Vec3::Zero();
    int count = 0;
    for (Entity e : mesh_.up(v)) {
      Entity w = otherVertex(mesh_, e, v);
      auto it = paths_.find(w);
      if (it == paths_.end() || !mesh_.findEdge(v, w).valid()) continue;
      EntityId on = mesh_.classification(e);
      if (on.dim == 3) continue;
      mean += it->second.points.back().point;
      ++count;
    }
    if (count == 0) continue;
    mean /= count;
    const Vec3 target = 0.5 * (img.point + mean);
    model::ClosestPoint c = img.on.dim == 1 ? model_.closestPointOnEdge(img.on.tag, target)
                                            : model_.closestPointOnFace(img.on.tag, target, img.param);
    moved[v] = Located{c.point, c.param, img.on};
  }
  for (auto& [v, l] : moved) paths_[v] = makePath(v, l, region);
}

void BodyRemesher::straighten(Entity v, const Vec3& under, int region) {
  EntityId on = mesh_.classification(v);
  if (on.dim != 1 && on.dim != 2) return;
  // (Not a vertex that tets of another region stand on: those stay and must stay valid.)
  for (Entity t : tetsAround(mesh_, v))
    if (mesh_.classification(t) != EntityId{3, region}) return;
  model::ClosestPoint c = on.dim == 1 ? model_.closestPointOnEdge(on.tag, under)
                                      : model_.closestPointOnFace(on.tag, under, mesh_.param(v));
  const std::vector<Entity> around = refTrianglesAround(v);
  auto normals = [&] {
    std::vector<Vec3> n;
    for (Entity f : around) {
      mesh::EntityList fv = mesh_.vertices(f);
      n.push_back((mesh_.point(fv[1]) - mesh_.point(fv[0])).cross(mesh_.point(fv[2]) - mesh_.point(fv[0])));
    }
    return n;
  };
  const std::vector<Vec3> before = normals();
  const int invertedBefore = invertedAround(v);
  const Vec3 x0 = mesh_.point(v);
  const Vec2 p0 = mesh_.param(v);
  const BodyPath path0 = paths_.at(v);
  if (!saved_) saved_.emplace(mesh_);
  for (int halvings = 0; halvings < 4; ++halvings) {
    const double s = std::ldexp(1.0, -halvings);
    Vec3 x = x0 + s * (c.point - x0);
    Vec2 p = p0 + s * (c.param - p0);
    if (halvings > 0) {  // back on the entity
      model::ClosestPoint d = on.dim == 1 ? model_.closestPointOnEdge(on.tag, x)
                                          : model_.closestPointOnFace(on.tag, x, p);
      x = d.point;
      p = d.param;
    }
    mesh_.setPoint(v, x, p);
    paths_[v] = makePath(v, path0.points.back(), region);
    const std::vector<Vec3> after = normals();
    bool ok = true;
    for (size_t i = 0; i < after.size() && ok; ++i)
      ok = after[i].dot(before[i]) > 0.1 * before[i].squaredNorm();
    if (ok && invertedAround(v) <= invertedBefore) return;
  }
  mesh_.setPoint(v, x0, p0);
  paths_[v] = path0;
}

int BodyRemesher::layeredTets() const {
  int n = 0;
  if (!layered_.empty())
    for (Entity t : mesh_.entities(3)) n += layered_.count(mesh_.classification(t).tag) > 0;
  return n;
}

std::string BodyRemesher::plan(int region, BodyRemesh& out) {
  if (std::string why = classifyFaces(region, out); !why.empty()) return why;
  if (std::string why = imprintOppositeWall(region); !why.empty()) return why;
  std::map<int, Entity> oppVertexHit;  // opposite model vertex -> its reference corner
  if (std::string why = pathsOfReferenceVertices(region, oppVertexHit); !why.empty()) return why;
  if (std::string why = takeOppositeCorners(region, oppVertexHit); !why.empty()) return why;
  if (std::string why = classifyEdgeImages(); !why.empty()) return why;
  if (std::string why = checkDeletedEdges(region); !why.empty()) return why;
  return planUntangledColumns(region, out);
}

void BodyRemesher::saveMesh() {
  if (!saved_) saved_.emplace(mesh_);
}

std::string BodyRemesher::imprintOppositeWall(int region) {
  const int layeredBefore = layeredTets();
  for (const OppositeVertex& ov : search_.vertices)
    if (ov.opposite.valid() && walls_.ref.count(ov.face) && (ov.region < 0 || ov.region == region)) oppositeOf_.emplace(ov.vertex, ov.opposite);
  // The opposite wall's vertices and edges that the reference wall lacks are imprinted
  // on it (splits keep a copy of the mesh first, to restore if the plan fails).
  auto save = [this] { saveMesh(); };
  std::map<int, Entity> taken;
  for (Entity v : mesh_.entities(0)) {
    EntityId on = mesh_.classification(v);
    if (on.dim != 0 || !onRef(on)) continue;
    if (std::optional<Located> img = image(v); img && img->on.dim == 0) taken[img->on.tag] = v;
  }
  if (std::string why = imprintOppositeVertices(mesh_, model_, walls_, taken, forced_, save); !why.empty())
    return why;
  imprinted_ = imprintOppositeEdges(mesh_, model_, walls_, [&](Entity v) { return image(v); }, forced_, save);
  // Seams with other regions keep their vertices: both walls' discretisations there match.
  if (std::string why = matchSeams(mesh_, model_, walls_, [&](Entity v) { return image(v); }, reused_, save);
      !why.empty())
    return why;
  if (layeredTets() != layeredBefore)
    return "the imprint of the opposite wall would split boundary-layer tets next to the reference wall";
  return {};
}

std::string BodyRemesher::pathsOfReferenceVertices(int region, std::map<int, Entity>& oppVertexHit) {
  // Reference vertices, their images and paths.
  std::set<Entity> refVerts;
  for (Entity f : mesh_.entities(2)) {
    EntityId on = mesh_.classification(f);
    if (on.dim != 2 || !walls_.ref.count(on.tag)) continue;
    for (Entity v : mesh_.vertices(f)) refVerts.insert(v);
  }
  for (Entity v : refVerts) {
    EntityId on = mesh_.classification(v);
    if (onOpp(on)) return "a reference wall touches its opposite wall at " + where(mesh_.point(v));
    std::optional<Located> img = image(v);
    if (!img) {
      std::ostringstream o;
      o << "no opposite point for the vertex at " << where(mesh_.point(v)) << " on "
        << "VEFR"[on.dim] << on.tag << " (nearest " << lastImageDistance_ << ", thickness "
        << walls_.thickness << ")";
      return o.str();
    }
    if (img->on.dim == 0) {
      if (oppVertexHit.count(img->on.tag))
        return "two reference corners, at " + where(mesh_.point(oppVertexHit[img->on.tag])) + " and " +
               where(mesh_.point(v)) + ", map to model vertex " + std::to_string(img->on.tag);
      oppVertexHit[img->on.tag] = v;
    }
    paths_[v] = makePath(v, *img, region);
  }
  return {};
}

std::string BodyRemesher::takeOppositeCorners(int region, std::map<int, Entity>& oppVertexHit) {
  // An opposite corner with no reference corner (the walls' topology differs there):
  // the reference vertex whose image is closest takes it, if it is close.
  for (int w = 0; w < model_.count(0); ++w) {
    if (!onOpp({0, w}) || onRef({0, w}) || oppVertexHit.count(w)) continue;
    const Vec3 corner = model_.vertexPoint(w);
    Entity best;
    double bestD = 1e300;
    for (auto& [v, p] : paths_) {
      if (p.points.back().on.dim == 0) continue;
      double d = (p.points.back().point - corner).norm();
      if (d < bestD) {
        bestD = d;
        best = v;
      }
    }
    double shortest = 1e300;
    if (best.valid())
      for (Entity e : mesh_.up(best))
        shortest = std::min(shortest, (mesh_.point(otherVertex(mesh_, e, best)) - mesh_.point(best)).norm());
    if (!best.valid() || bestD > 0.5 * shortest)
      return "opposite model vertex " + std::to_string(w) + " at " + where(corner) +
             " has no reference corner near it";
    if (foreignFaceAt(walls_, {0, w}) >= 0)
      return "opposite model vertex " + std::to_string(w) + " at " + where(corner) +
             ", which another region's face ends on, has no reference corner";
    BodyPath& p = paths_[best];
    p.points.back() = Located{corner, Vec2::Zero(), {0, w}};
    p.on = pathEntity(mesh_.classification(best), {0, w}, region);
    const Vec3 a = mesh_.point(best);
    for (int k = 1; k < n_; ++k) {
      Vec3 x = a + levels_[k] * (corner - a);
      p.points[k - 1] = project(Located{x, Vec2::Zero(), p.on}, std::nullopt);
    }
    oppVertexHit[w] = best;
  }
  return {};
}

std::string BodyRemesher::classifyEdgeImages() {
  // The image of every reference edge is classified, and covers every opposite edge.
  std::set<int> covered, straddled;
  int straddling = 0;
  for (Entity e : mesh_.entities(1)) {
    EntityId on = mesh_.classification(e);
    if (on.dim > 2 || !onRef(on) || (on.dim == 2 && !walls_.ref.count(on.tag))) continue;
    Entity a = mesh_.down(e, 0), b = mesh_.down(e, 1);
    EntityId ia = paths_.at(a).points.back().on, ib = paths_.at(b).points.back().on;
    // An edge of an imprinted chain (both ends on opposite edges or corners) is on the
    // opposite edge they share.
    std::optional<EntityId> to =
        on.dim == 1 || (ia.dim <= 1 && ib.dim <= 1) ? common(ia, ib, 1) : std::nullopt;
    if (!to) to = common(ia, ib, 2);
    if (!to) {
      // The walls' CAD faces are split differently here: the image runs across a
      // boundary between opposite faces that the reference wall does not have.
      ++straddling;
      straddled.insert(ia.dim == 2 ? ia.tag : -1);
      straddled.insert(ib.dim == 2 ? ib.tag : -1);
      continue;
    }
    if (to->dim == 1) covered.insert(to->tag);
    imageEdgeOn_[e] = *to;
  }
  if (straddling > 0) {
    straddled.erase(-1);
    std::ostringstream o;
    o << "the two walls' CAD faces are split differently: " << straddling
      << " reference edges project across the boundaries of opposite faces";
    for (int f : straddled) o << " " << f;
    o << " (near corners of CAD sliver faces the imprint does not resolve)";
    return o.str();
  }
  for (int e = 0; e < model_.count(1); ++e)
    if (onOpp({1, e}) && !onRef({1, e}) && !covered.count(e) && model_.measure({1, e}) > 0)
      return "opposite model edge " + std::to_string(e) + " gets no image of a reference edge";
  return {};
}

std::string BodyRemesher::checkDeletedEdges(int region) {
  // Everything deleted must belong to this body alone, but for the seams (opposite model
  // edges that keep their vertices) and the refilled side strips.
  for (int e = 0; e < model_.count(1); ++e) {
    bool deleted = !onRef({1, e}) && (onOpp({1, e}) || !sideFacesAt({1, e}).empty());
    if (!deleted) continue;
    // (A seam would split the neighbour's tets along it: not boundary-layer tets.)
    for (int f : model_.upward({1, e}))
      for (int side : {-1, +1})
        if (auto r = model_.regionOf({f, side}); r && *r != region && layered_.count(*r))
          return "model edge " + std::to_string(e) + " is shared with face " + std::to_string(f) +
                 " of region " + std::to_string(*r) + ", which has boundary layers";
    if (onOpp({1, e})) continue;
    for (int f : model_.upward({1, e}))
      if (!walls_.faces.count(f)) {
        if (std::string why = keepAcrossEdge(e, f, [this] { saveMesh(); }); !why.empty()) return why;
        break;
      }
  }
  return {};
}

std::string BodyRemesher::planUntangledColumns(int region, BodyRemesh& out) {
  // Columns; where a few fold over, their images are untangled and the columns made again.
  for (int round = 0;; ++round) {
    std::set<Entity> tangled;
    std::string why = planColumns(tangled);
    if (!why.empty() || tangled.empty()) return why;
    if (round == 8) {
      out.folded = true;
      std::ostringstream o;
      o << inverted_ << " new tets would be inverted, the first near " << where(invertedAt_)
        << " (the walls are too curved or too far from parallel for this mesh)";
      return o.str();
    }
    untangle(tangled, region);
  }
}

std::string BodyRemesher::planColumns(std::set<Entity>& tangled) {
  columns_.clear();
  inverted_ = 0;
  for (Entity f : mesh_.entities(2)) {
    EntityId on = mesh_.classification(f);
    if (on.dim != 2 || !walls_.ref.count(on.tag)) continue;
    if (!tetOn(f).valid()) return "a reference triangle has no single tet in the region";
    const int before = inverted_;
    BodyColumn c = columnOn(f, inverted_);
    if (inverted_ > before) tangled.insert(c.base.begin(), c.base.end());
    // The opposite face holding all three images (two on one model edge have two faces
    // in common: the third image decides).
    std::optional<EntityId> top;
    for (int g : walls_.opp)
      if (std::all_of(c.base.begin(), c.base.end(), [&](Entity x) {
            return closure_.onClosure(paths_[x].points.back().on, g);
          })) {
        top = EntityId{2, g};
        break;
      }
    if (!top)
      return "the image of the triangle at " + where(mesh_.point(c.base[0])) + " spans opposite faces";
    c.top = *top;
    columns_.push_back(c);
  }
  return "";
}

BodyColumn BodyRemesher::columnOn(Entity f, int& inverted) {
  auto known = baseOf_.find(f);
  if (known == baseOf_.end()) {
    mesh::EntityList fv = mesh_.vertices(f);
    std::array<Entity, 3> b{fv[0], fv[1], fv[2]};
    Vec3 nrm = (mesh_.point(b[1]) - mesh_.point(b[0])).cross(mesh_.point(b[2]) - mesh_.point(b[0]));
    for (Entity x : mesh_.vertices(tetOn(f)))
      if (x != b[0] && x != b[1] && x != b[2] && nrm.dot(mesh_.point(x) - mesh_.point(b[0])) > 0)
        std::swap(b[1], b[2]);
    known = baseOf_.emplace(f, b).first;
  }
  BodyColumn c;
  c.base = known->second;
  const std::array<Entity, 3>& b = c.base;
  SideOrder side[3];
  for (int s = 0; s < 3; ++s) {
    Entity x = b[s], y = b[(s + 1) % 3];
    // The diagonal through the smallest (vertex, level) corner: the bottom of the path
    // with the smaller vertex id, so the other path steps first at every level.
    side[s] = zigzagSide(std::vector<bool>(n_, y < x));
  }
  std::optional<std::vector<int>> sweep = sweepOrder(side[0], side[1], side[2], {n_, n_, n_});
  GALM_CHECK(sweep.has_value(), "thin body: a cyclic wedge from the vertex order");
  for (auto t : sweepTets(*sweep)) {
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = pointAt(b[t[i][0]], t[i][1]);
    if (orient3d(p[0], p[1], p[2], p[3]) >= 0) {
      if (inverted++ == 0) invertedAt_ = p[0];
      continue;
    }
    std::swap(t[1], t[2]);
    c.tets.push_back(t);
  }
  return c;
}

Entity BodyRemesher::tetOn(Entity f) const {
  Entity found;
  int count = 0;
  for (Entity t : mesh_.up(f))
    if (mesh_.classification(t) == EntityId{3, region_}) found = t, ++count;
  return count == 1 ? found : Entity();
}

int BodyRemesher::invertedAround(Entity v) {
  int inverted = 0;
  const Vec3 keep = invertedAt_;
  for (Entity f : refTrianglesAround(v)) columnOn(f, inverted);
  invertedAt_ = keep;
  return inverted;
}

std::vector<Entity> BodyRemesher::refTrianglesAround(Entity v) const {
  std::set<Entity> around;
  for (Entity e : mesh_.up(v))
    for (Entity f : mesh_.up(e)) {
      EntityId fo = mesh_.classification(f);
      if (fo.dim == 2 && walls_.ref.count(fo.tag)) around.insert(f);
    }
  return {around.begin(), around.end()};
}
}  // namespace galm::thin
