// Thin bodies rebuilt as stacked wedges between a reference wall and its projection.

#include "thin/ThinBodyRemesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "thin/NeighbourSeam.h"
#include "thin/ThinTopology.h"
#include "thin/WallImprint.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {
namespace {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

std::string where(const Vec3& x) { return pointText(x); }

class BodyRemesher {
 public:
  BodyRemesher(Mesh& mesh, const model::Model& model, const OppositeSearch& search, int n,
               const std::vector<double>& levels, bool otherSide, const std::set<int>& rebuilt,
               const std::set<int>& layered)
      : mesh_(mesh), model_(model), search_(search), n_(n), levels_(levels), closure_(model),
        otherSide_(otherSide), rebuilt_(rebuilt), layered_(layered) {
    walls_.closure = &closure_;
  }

  BodyRemesh run(int region) {
    BodyRemesh out;
    out.region = region;
    region_ = region;
    // The entries that look into this region (a face between two regions has one per side).
    for (size_t i = 0; i < search_.vertices.size(); ++i) {
      const OppositeVertex& ov = search_.vertices[i];
      if (ov.region < 0 || ov.region == region) entriesOf_[ov.face].push_back(int(i));
    }
    // The plan may split reference edges and triangles (WallImprint, after a copy of the
    // mesh); a plan that fails leaves the mesh as it was.
    out.reason = plan(region, out);
    if (!out.reason.empty() && saved_) mesh_ = std::move(*saved_);
    if (out.reason.empty()) {
      if (!refill_.empty() && !saved_) saved_.emplace(mesh_);
      try {
        out.refilledTets = commit(region);
      } catch (const Error& e) {
        if (!saved_) throw;
        mesh_ = std::move(*saved_);
        out.reason = std::string("the neighbouring tets on the re-made side strips could not be filled again: ") + e.what();
        return out;
      }
      out.remeshed = true;
      out.columns = int(columns_.size());
      out.imprintSplits = imprinted_;
    }
    return out;
  }

 private:
  // ---- which faces are walls, which are side strips ---------------------------------
  std::string classifyFaces(int region, BodyRemesh& out) {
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

  bool onRef(EntityId e) const { return walls_.onRef(e); }
  bool onOpp(EntityId e) const { return walls_.onOpp(e); }
  std::set<int> sideFacesAt(EntityId e) const { return walls_.sideFacesAt(e); }

  // ---- the image of a reference vertex on the opposite wall -------------------------
  // The closest point on the opposite entities of the same kind (a wall face, a model edge
  // between the same kinds of faces, a model vertex); where the two walls' topology differs
  // (a corner on one wall only), the closest point on the next higher kind.
  std::optional<Located> image(Entity v) const {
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
  // The image of an imprinted vertex: on the opposite vertex or edge it stands for.
  std::optional<Located> forcedImage(Entity v, EntityId on) const {
    if (on.dim == 0) return Located{model_.vertexPoint(on.tag), Vec2::Zero(), on};
    model::ClosestPoint c = model_.closestPointOnEdge(on.tag, mesh_.point(v));
    return Located{c.point, c.param, on};
  }
  std::optional<Located> freeImage(Entity v) const {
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

  // True if every opposite wall at model vertex `opp` is seen from a reference wall at model
  // vertex `ref`: the corners face each other. (A corner where the reference wall's CAD
  // faces are merely split, beside an opposite corner of three walls, does not.)
  bool facesCorner(EntityId ref, EntityId opp) const {
    std::set<int> seen;
    for (int f : closure_.facesAt(ref))
      if (auto it = walls_.oppositesOfRef.find(f); it != walls_.oppositesOfRef.end())
        seen.insert(it->second.begin(), it->second.end());
    for (int g : closure_.facesAt(opp))
      if (walls_.opp.count(g) && !seen.count(g)) return false;
    return true;
  }

  // The reference corner that opposite model vertex w is the image of: the nearest of the
  // corners that face it (two CAD corners a millimetre apart may face one opposite corner;
  // the other then maps onto an edge or a face), or -1.
  int cornerOwner(int w) const {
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

  // The closest point to v on the opposite faces that its entity may see.
  std::optional<Located> faceImage(Entity v) const {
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

  // The closest opposite model edge to x (within reach) for a point of ref
  // entity `on`: a corner or an edge next to a side strip maps onto an edge next to one.
  std::optional<Located> nearestOppositeEdge(const Vec3& x, EntityId on) const {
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

  // The opposite model edge that every mesh vertex of ref model edge e maps onto, or -1.
  int matchedEdge(int e) const {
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

  // A point moved onto its model entity (a path vertex on a side strip or a model edge).
  Located project(Located l, std::optional<Vec2> guess) const {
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

  // A parameter guess on opposite face g for the image of v: from its opposite vertex.
  std::optional<Vec2> guessOn(Entity v, int g) const {
    auto it = oppositeOf_.find(v);
    if (it == oppositeOf_.end()) return std::nullopt;
    return paramGuess(mesh_, it->second, g);
  }

  // The model entity a path from reference entity a to opposite entity b runs on.
  EntityId pathEntity(EntityId a, EntityId b, int region) const {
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

  std::optional<EntityId> common(EntityId a, EntityId b, int dim) const {
    return commonOpposite(model_, walls_, a, b, dim);
  }

  // ---- the plan ----------------------------------------------------------------------
  struct PathPlan {
    std::vector<Located> points;  // levels 1..n (n: the image)
    EntityId on;                  // entity of levels 1..n-1 and of the path edges
    /// The mesh vertices of levels 1..n where the path keeps an edge's mesh (keepAcrossEdge);
    /// empty: new vertices are made.
    std::vector<Entity> existing;
  };
  struct ColumnPlan {
    std::array<Entity, 3> base;  // ordered so that its normal points out of the body
    std::vector<std::array<std::array<int, 2>, 4>> tets;  // (corner, level), positive order
    EntityId top;                // opposite face of the image triangle
  };

  Vec3 pointAt(Entity v, int level) const {
    return level == 0 ? mesh_.point(v) : paths_.at(v).points[level - 1].point;
  }

  // The path from reference vertex v to its image: levels 1..n-1 on the entity between.
  PathPlan makePath(Entity v, const Located& img, int region) const {
    PathPlan p;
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

  // A model edge across the thickness that a face outside the body bounds too (a face of
  // a neighbouring region, or of the thick part the wall was cut out of, spanning both):
  // its mesh stays, so that the other face keeps conforming. Edge splits (A.1, which split
  // the faces and tets around it, the neighbour's included) give it n segments, and the
  // path of the reference corner along it reuses its vertices.
  std::string keepAcrossEdge(int e, int foreign, const std::function<void()>& save) {
    Entity from;
    PathPlan* path = nullptr;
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
    if ((mesh_.point(chain.back()) - path->points.back().point).norm() > 1e-6 * walls_.thickness + 1e-12)
      return what + "does not end at the image of its reference corner";
    path->existing.assign(chain.begin() + 1, chain.end());
    for (int k = 0; k < n_; ++k) {
      const Entity v = chain[size_t(k) + 1];
      path->points[size_t(k)] = Located{mesh_.point(v), mesh_.param(v), mesh_.classification(v)};
    }
    return "";
  }

  // Untangling (where the images of a few triangles fold over, near CAD sliver faces).
  // An imprinted vertex stands for an opposite model vertex or edge, but the imprint may
  // have reused a vertex up to a fifth of an edge away from where that entity projects: its
  // column leans, and beside a sliver triangle it folds. Such a vertex moves on its
  // reference entity under its image (halving the move until the reference triangles
  // around it keep their orientation). Every other image in `tangled` that is not an
  // opposite corner moves to the closest point on its entity to the mean of its wall
  // neighbours' images.
  void untangle(const std::set<Entity>& tangled, int region) {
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

  // Moves reference vertex v (on a reference face or model edge) towards the point of its
  // entity closest to `under`, to the first of the whole, half, ... of the way that leaves
  // fewer inverted tets in its columns and the reference triangles around it unflipped;
  // else it stays. The old tets are not kept valid: they are deleted by the commit, and a
  // plan that fails restores the saved mesh.
  void straighten(Entity v, const Vec3& under, int region) {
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
    const PathPlan path0 = paths_.at(v);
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

  // Tets in the regions with boundary layers.
  int layeredTets() const {
    int n = 0;
    if (!layered_.empty())
      for (Entity t : mesh_.entities(3)) n += layered_.count(mesh_.classification(t).tag) > 0;
    return n;
  }

  std::string plan(int region, BodyRemesh& out) {
    if (std::string why = classifyFaces(region, out); !why.empty()) return why;
    const int layeredBefore = layeredTets();
    for (const OppositeVertex& ov : search_.vertices)
      if (ov.opposite.valid() && walls_.ref.count(ov.face) && (ov.region < 0 || ov.region == region)) oppositeOf_.emplace(ov.vertex, ov.opposite);
    // The opposite wall's vertices and edges that the reference wall lacks are imprinted
    // on it (splits keep a copy of the mesh first, to restore if the plan fails).
    auto save = [&] {
      if (!saved_) saved_.emplace(mesh_);
    };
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
    // Reference vertices, their images and paths.
    std::set<Entity> refVerts;
    for (Entity f : mesh_.entities(2)) {
      EntityId on = mesh_.classification(f);
      if (on.dim != 2 || !walls_.ref.count(on.tag)) continue;
      for (Entity v : mesh_.vertices(f)) refVerts.insert(v);
    }
    std::map<int, Entity> oppVertexHit;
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
      PathPlan& p = paths_[best];
      p.points.back() = Located{corner, Vec2::Zero(), {0, w}};
      p.on = pathEntity(mesh_.classification(best), {0, w}, region);
      const Vec3 a = mesh_.point(best);
      for (int k = 1; k < n_; ++k) {
        Vec3 x = a + levels_[k] * (corner - a);
        p.points[k - 1] = project(Located{x, Vec2::Zero(), p.on}, std::nullopt);
      }
      oppVertexHit[w] = best;
    }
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
          if (std::string why = keepAcrossEdge(e, f, save); !why.empty()) return why;
          break;
        }
    }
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

  // The columns of stacked wedges; the corners of columns with an inverted tet go into
  // `tangled` (their count and first place into inverted_, invertedAt_).
  std::string planColumns(std::set<Entity>& tangled) {
    columns_.clear();
    inverted_ = 0;
    for (Entity f : mesh_.entities(2)) {
      EntityId on = mesh_.classification(f);
      if (on.dim != 2 || !walls_.ref.count(on.tag)) continue;
      if (!tetOn(f).valid()) return "a reference triangle has no single tet in the region";
      const int before = inverted_;
      ColumnPlan c = columnOn(f, inverted_);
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

  // The column on reference triangle f: its base (ordered so that its normal points out of
  // the body, decided once, from the old tet on it) and the tets of its sweep; tets that
  // would be inverted are left out and counted in `inverted` (the first one's place goes
  // to invertedAt_).
  ColumnPlan columnOn(Entity f, int& inverted) {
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
    ColumnPlan c;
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

  // The one tet of the region on reference triangle f (a face shared with another region
  // has one on each side), or an invalid handle.
  Entity tetOn(Entity f) const {
    Entity found;
    int count = 0;
    for (Entity t : mesh_.up(f))
      if (mesh_.classification(t) == EntityId{3, region_}) found = t, ++count;
    return count == 1 ? found : Entity();
  }

  // Tets that would be inverted in the columns on the reference triangles around v.
  int invertedAround(Entity v) {
    int inverted = 0;
    const Vec3 keep = invertedAt_;
    for (Entity f : refTrianglesAround(v)) columnOn(f, inverted);
    invertedAt_ = keep;
    return inverted;
  }
  std::vector<Entity> refTrianglesAround(Entity v) const {
    std::set<Entity> around;
    for (Entity e : mesh_.up(v))
      for (Entity f : mesh_.up(e)) {
        EntityId fo = mesh_.classification(f);
        if (fo.dim == 2 && walls_.ref.count(fo.tag)) around.insert(f);
      }
    return {around.begin(), around.end()};
  }

  // ---- the change --------------------------------------------------------------------
  // Returns the number of the neighbours' tets made again.
  int commit(int region) {
    // The neighbours' tets on re-made side strips go first (they are filled again last).
    std::optional<NeighbourCavity> hole;
    if (!refill_.empty()) hole = openNeighbours(mesh_, closure_, refill_, region);
    // Delete the region's tets and everything not on the reference walls' closure.
    for (Entity t : mesh_.entities(3))
      if (mesh_.classification(t) == EntityId{3, region}) mesh_.destroy(t);
    auto keep = [&](Entity e) {
      EntityId on = mesh_.classification(e);
      return on.dim < 3 && onRef(on) && !(on.dim == 2 && !walls_.ref.count(on.tag));
    };
    for (int d = 2; d >= 0; --d)
      for (Entity e : mesh_.entities(d)) {
        if (keep(e) || !mesh_.up(e).empty()) continue;
        EntityId on = mesh_.classification(e);
        bool mine = on == EntityId{3, region} || (on.dim == 2 && walls_.faces.count(on.tag)) ||
                    (on.dim < 2 && !closure_.facesAt(on).empty() &&
                     std::all_of(closure_.facesAt(on).begin(), closure_.facesAt(on).end(),
                                 [&](int f) { return walls_.faces.count(f) > 0; }));
        if (mine) mesh_.destroy(e);
      }
    // New vertices.
    std::map<Entity, std::vector<Entity>> chain;  // reference vertex -> levels 0..n
    for (auto& [v, p] : paths_) {
      std::vector<Entity> c{v};
      const auto reused = reused_.find(v);  // (a seam's image is the vertex that is there)
      for (size_t k = 0; k < p.points.size(); ++k) {
        const Located& l = p.points[k];
        c.push_back(!p.existing.empty() ? p.existing[k]
                    : k + 1 == p.points.size() && reused != reused_.end()
                        ? reused->second
                        : mesh_.createVertex(l.point, l.on, l.param));
      }
      chain[v] = std::move(c);
    }
    // Path edges on their entity.
    for (auto& [v, c] : chain) {
      EntityId on = paths_[v].on;
      for (int k = 0; k < n_; ++k) {
        Entity e[2] = {c[k], c[k + 1]};
        if (!mesh_.findEdge(c[k], c[k + 1]).valid()) mesh_.buildEntity(Topo::Edge, on, e);
      }
    }
    // Image edges of reference edges: on the opposite model edge or face.
    for (Entity e : mesh_.entities(1)) {
      EntityId on = mesh_.classification(e);
      if (on.dim > 2 || !onRef(on) || (on.dim == 2 && !walls_.ref.count(on.tag))) continue;
      Entity a = mesh_.down(e, 0), b = mesh_.down(e, 1);
      if (!chain.count(a) || !chain.count(b)) continue;
      Entity ia = chain[a].back(), ib = chain[b].back();
      if (mesh_.findEdge(ia, ib).valid()) continue;
      Entity ends[2] = {ia, ib};
      mesh_.buildEntity(Topo::Edge, imageEdgeOn_.at(e), ends);
    }
    for (const ColumnPlan& c : columns_) {
      auto at = [&](int corner, int level) { return chain[c.base[corner]][level]; };
      Entity top[3] = {at(0, n_), at(1, n_), at(2, n_)};
      if (!mesh_.findEntity(Topo::Triangle, top).valid()) mesh_.buildEntity(Topo::Triangle, c.top, top);
      // Side strips on the side faces.
      for (int s = 0; s < 3; ++s) {
        Entity ref = mesh_.findEdge(c.base[s], c.base[(s + 1) % 3]);
        std::set<int> sides = sideFacesAt(mesh_.classification(ref));
        if (mesh_.classification(ref).dim != 1 || sides.size() != 1) continue;
        int side = *sides.begin();
        int x = s, y = (s + 1) % 3, i = 0, j = 0;
        SideOrder order = zigzagSide(std::vector<bool>(n_, c.base[y] < c.base[x]));
        for (uint8_t step : order) {
          Entity tri[3] = {at(x, i), at(y, j), step == 0 ? at(x, i + 1) : at(y, j + 1)};
          (step == 0 ? i : j)++;
          if (!mesh_.findEntity(Topo::Triangle, tri).valid())
            mesh_.buildEntity(Topo::Triangle, {2, side}, tri);
        }
      }
      for (const auto& t : c.tets) {
        Entity v[4];
        for (int i = 0; i < 4; ++i) v[i] = at(t[i][0], t[i][1]);
        mesh_.buildEntity(Topo::Tet, {3, region}, v);
      }
    }
    if (!hole) return 0;
    const int before = mesh_.count(Topo::Tet);
    refillNeighbours(mesh_, *hole, region);
    return mesh_.count(Topo::Tet) - before;
  }

  Mesh& mesh_;
  const model::Model& model_;
  const OppositeSearch& search_;
  int n_;
  const std::vector<double>& levels_;
  ModelClosure closure_;
  bool otherSide_;  // the reference side is the one with fewer faces
  const std::set<int>& rebuilt_;  // regions rebuilt before this one
  const std::set<int>& layered_;  // regions with boundary layers (every tet stays)
  std::set<int> refill_;          // side strips shared with a neighbour, whose tets are made again
  ReusedImages reused_;           // reference vertex -> the existing seam vertex that is its image
  int region_ = -1;  // the region being rebuilt
  std::map<int, std::vector<int>> entriesOf_;
  std::set<int> thin_;
  BodyWalls walls_;
  ForcedImages forced_;
  mutable std::map<int, int> matched_;  // ref model edge -> the opposite edge it maps onto
  mutable std::map<int, int> owner_;    // opposite model vertex -> its reference corner
  int imprinted_ = 0;  // imprinted reference vertices -> their opposite entity
  mutable std::map<Entity, std::pair<EntityId, std::optional<Located>>> images_;
  std::optional<Mesh> saved_;  // the mesh before the first imprint split
  mutable double lastImageDistance_ = 0;
  std::map<Entity, PathPlan> paths_;
  std::map<Entity, Entity> oppositeOf_;
  std::map<Entity, EntityId> imageEdgeOn_;  // reference edge -> model entity of its image  // reference vertex -> its opposite vertex
  std::vector<ColumnPlan> columns_;
  std::map<Entity, std::array<Entity, 3>> baseOf_;  // reference triangle -> its ordered base
  int inverted_ = 0;               // tets of the last planColumns that would be inverted
  Vec3 invertedAt_ = Vec3::Zero();  // where the first of them is
};

}  // namespace

std::vector<BodyRemesh> remeshThinBodies(Mesh& mesh, const model::Model& model,
                                         const OppositeSearch& search, int through,
                                         const std::vector<double>& levels,
                                         const std::function<OppositeSearch()>& searchAgain,
                                         const std::set<int>& layered) {
  std::vector<BodyRemesh> out;
  std::set<int> rebuilt;
  std::optional<OppositeSearch> fresh;  // after a neighbour's tets were made again
  for (int r = 0; r < model.count(3); ++r) {
    const OppositeSearch& current = fresh ? *fresh : search;
    BodyRemesh first = BodyRemesher(mesh, model, current, through, levels, false, rebuilt, layered).run(r);
    // Where the walls' CAD faces differ too much for one side's imprint, the other side
    // may serve as the reference. (Not where the topology was made to match and only the
    // geometry failed: projecting the other way rarely unfolds what folds one way, and the
    // imprint costs as much again.)
    if (!first.remeshed && !first.opposite.empty() && !first.folded) {
      BodyRemesh second = BodyRemesher(mesh, model, current, through, levels, true, rebuilt, layered).run(r);
      if (second.remeshed)
        first = second;
      else
        first.reason += "; with the other wall as reference: " + second.reason;
    }
    if (first.remeshed) rebuilt.insert(r);
    // (A refill replaced vertices that the other regions' entries may name.)
    if (first.refilledTets > 0 && r + 1 < model.count(3)) {
      GALM_CHECK(bool(searchAgain), "thin bodies: a refill needs a new search");
      fresh = searchAgain();
    }
    out.push_back(first);
  }
  return out;
}

}  // namespace galm::thin
