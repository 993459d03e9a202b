// Seams and refills where a rebuilt thin body meets another region.

#include "thin/NeighbourSeam.h"

#include <algorithm>
#include <optional>
#include <sstream>

#include "common/Check.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "thin/ThinTopology.h"
#include "volume/VolumeMesher.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

int foreignFaceAt(const BodyWalls& walls, EntityId e) {
  for (int f : walls.closure->facesAt(e))
    if (!walls.faces.count(f)) return f;
  return -1;
}

namespace {

// An opposite model entity the rebuild would re-make, which a face outside the body bounds.
bool onSeam(const BodyWalls& walls, EntityId e) {
  return e.dim < 2 && walls.onOpp(e) && !walls.onRef(e) && foreignFaceAt(walls, e) >= 0;
}

// Where x falls along segment ab (0 at a, 1 at b, clamped) and how far it is from it.
std::pair<double, double> alongSegment(const Vec3& a, const Vec3& b, const Vec3& x) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double s = l2 > 0 ? std::clamp((x - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return {s, (a + s * d - x).norm()};
}

std::string at(const Vec3& x) { return pointText(x); }

// The matching of one seam edge: its opposite vertices and the reference vertices whose
// images lie on it (or on its ends).
class SeamEdge {
 public:
  SeamEdge(Mesh& mesh, const model::Model& model, const BodyWalls& walls, int edge,
           ReusedImages& reused, const std::function<void()>& beforeChange)
      : mesh_(mesh), model_(model), walls_(walls), edge_(edge), reused_(reused),
        beforeChange_(beforeChange) {}

  // A reference vertex whose image is at x on the edge (or at one of its ends).
  void addReference(Entity v, const Vec3& x, bool atEnd) {
    imageAt_[v] = x;
    if (!atEnd) free_.push_back(v);
  }

  std::string match() {
    std::vector<Entity> opposite;
    for (Entity v : mesh_.entities(0))
      if (mesh_.classification(v) == EntityId{1, edge_}) opposite.push_back(v);
    // Mutual nearest pairs within a third of the spacing at the opposite vertex.
    std::map<Entity, Entity> refOf, oppOf;
    auto nearestRef = [&](Entity q) {
      Entity best;
      double d = 1e300;
      for (Entity r : free_)
        if (double e = (imageAt_[r] - mesh_.point(q)).norm(); e < d) d = e, best = r;
      return std::pair{best, d};
    };
    auto nearestOpp = [&](Entity r) {
      Entity best;
      double d = 1e300;
      for (Entity q : opposite)
        if (double e = (imageAt_[r] - mesh_.point(q)).norm(); e < d) d = e, best = q;
      return best;
    };
    for (Entity q : opposite) {
      auto [r, d] = nearestRef(q);
      if (r.valid() && nearestOpp(r) == q && d < spacing(q) / 3) refOf[q] = r, oppOf[r] = q;
    }
    for (auto [q, r] : refOf) reused_[r] = q;
    // Images left over: split the opposite edge they fall on (the neighbour's triangles
    // and tets there are split with it).
    for (Entity r : free_) {
      if (oppOf.count(r)) continue;
      if (std::string why = splitOpposite(r); !why.empty()) return why;
    }
    // Opposite vertices left over: split the reference edge under them.
    for (Entity q : opposite) {
      if (refOf.count(q)) continue;
      if (std::string why = splitReference(q); !why.empty()) return why;
    }
    return "";
  }

 private:
  double spacing(Entity q) const {
    double s = 1e300;
    for (Entity e : mesh_.up(q))
      if (mesh_.classification(e) == EntityId{1, edge_})
        s = std::min(s, (mesh_.point(otherVertex(mesh_, e, q)) - mesh_.point(q)).norm());
    return s;
  }

  void change() {
    if (beforeChange_) beforeChange_();
  }

  std::string splitOpposite(Entity r) {
    const Vec3 x = imageAt_[r];
    Entity best;
    double bestD = 1e300, bestS = 0;
    for (Entity e : mesh_.entities(1)) {
      if (mesh_.classification(e) != EntityId{1, edge_}) continue;
      auto [s, d] = alongSegment(mesh_.point(mesh_.down(e, 0)), mesh_.point(mesh_.down(e, 1)), x);
      if (d < bestD) bestD = d, best = e, bestS = s;
    }
    if (!best.valid()) return "the seam on model edge " + std::to_string(edge_) + " has no mesh edge";
    change();
    // (Not at the edge's ends: an image next to a vertex paired already, or clamped to a
    // corner, goes a quarter of the edge in; its column leans that much.)
    const Vec3 a = mesh_.point(mesh_.down(best, 0)), b = mesh_.point(mesh_.down(best, 1));
    model::ClosestPoint c = model_.closestPointOnEdge(edge_, a + std::clamp(bestS, 0.25, 0.75) * (b - a));
    std::optional<Entity> q = mesh::splitEdge(mesh_, best, c.point, c.param);
    if (!q)
      return "model edge " + std::to_string(edge_) + " (shared with face " +
             std::to_string(foreignFaceAt(walls_, {1, edge_})) +
             " of another region) cannot be split at " + at(c.point) + " for the rebuilt wall";
    reused_[r] = *q;
    return "";
  }

  std::string splitReference(Entity q) {
    const Vec3& x = mesh_.point(q);
    Entity best;
    double bestD = 1e300, bestS = 0;
    for (auto& [a, xa] : imageAt_)
      for (Entity e : mesh_.up(a)) {
        Entity b = otherVertex(mesh_, e, a);
        auto ib = imageAt_.find(b);
        EntityId on = mesh_.classification(e);
        if (ib == imageAt_.end() || on.dim > 2 || !walls_.onRef(on) ||
            (on.dim == 2 && !walls_.ref.count(on.tag)))
          continue;
        auto [s, d] = alongSegment(xa, ib->second, x);
        if (d < bestD) bestD = d, best = e, bestS = mesh_.down(e, 0) == a ? s : 1 - s;
      }
    if (!best.valid())
      return "the opposite vertex at " + at(x) + " on model edge " + std::to_string(edge_) +
             " has no reference edge under it";
    const Vec3 a = mesh_.point(mesh_.down(best, 0)), b = mesh_.point(mesh_.down(best, 1));
    const Vec3 y = a + std::clamp(bestS, 0.25, 0.75) * (b - a);  // (not at its ends)
    const EntityId on = mesh_.classification(best);
    model::ClosestPoint c = on.dim == 1 ? model_.closestPointOnEdge(on.tag, y)
                                        : model_.closestPointOnFace(on.tag, y, mesh_.param(mesh_.down(best, 0)));
    change();
    std::optional<Entity> r = mesh::splitEdge(mesh_, best, c.point, c.param);
    if (!r)
      return "the reference edge under the seam vertex at " + at(x) + " on model edge " +
             std::to_string(edge_) + " cannot be split";
    reused_[*r] = q;
    imageAt_[*r] = x;
    return "";
  }

  Mesh& mesh_;
  const model::Model& model_;
  const BodyWalls& walls_;
  int edge_;
  ReusedImages& reused_;
  const std::function<void()>& beforeChange_;
  std::map<Entity, Vec3> imageAt_;  // reference vertex -> its image point
  std::vector<Entity> free_;        // those whose image is inside the edge
};

}  // namespace

std::string matchSeams(Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                       const ImageOf& image, ReusedImages& reused,
                       const std::function<void()>& beforeChange) {
  std::set<Entity> refs;
  for (Entity f : mesh.entities(2)) {
    EntityId on = mesh.classification(f);
    if (on.dim == 2 && walls.ref.count(on.tag))
      for (Entity v : mesh.vertices(f)) refs.insert(v);
  }
  std::map<int, Entity> cornerOf;  // seam model vertex -> its mesh vertex
  for (Entity v : mesh.entities(0))
    if (EntityId on = mesh.classification(v); on.dim == 0 && onSeam(walls, on)) cornerOf[on.tag] = v;
  std::map<int, SeamEdge> seams;
  auto seam = [&](int e) -> SeamEdge& {
    return seams.try_emplace(e, mesh, model, walls, e, reused, beforeChange).first->second;
  };
  for (Entity v : refs) {
    std::optional<Located> img = image(v);
    if (!img) continue;  // (the plan says why)
    if (img->on.dim == 0 && cornerOf.count(img->on.tag)) {
      reused[v] = cornerOf[img->on.tag];
      for (int e : model.upward(img->on))
        if (onSeam(walls, {1, e})) seam(e).addReference(v, img->point, true);
    } else if (img->on.dim == 1 && onSeam(walls, img->on)) {
      seam(img->on.tag).addReference(v, img->point, false);
    }
  }
  for (auto& [e, s] : seams)
    if (std::string why = s.match(); !why.empty()) return why;
  return "";
}

NeighbourCavity openNeighbours(Mesh& mesh, const ModelClosure& closure, const std::set<int>& remade,
                               int body) {
  NeighbourCavity out;
  auto onRemadeClosure = [&](Entity v) {
    EntityId c = mesh.classification(v);
    return c.dim < 3 && std::any_of(remade.begin(), remade.end(),
                                    [&](int f) { return closure.onClosure(c, f); });
  };
  std::set<Entity> hole;
  for (Entity v : mesh.entities(0)) {
    if (!onRemadeClosure(v)) continue;
    for (Entity t : tetsAround(mesh, v))
      if (mesh.classification(t).tag != body) hole.insert(t);
  }
  auto remadeFace = [&](Entity f) {
    EntityId c = mesh.classification(f);
    return c.dim == 2 && remade.count(c.tag) > 0;
  };
  for (Entity t : hole) {
    const int region = mesh.classification(t).tag;
    for (Entity f : mesh.downs(t)) {
      if (remadeFace(f)) {
        out.regionBeyond[mesh.classification(f).tag] = region;
        continue;
      }
      const bool inside = std::any_of(mesh.up(f).begin(), mesh.up(f).end(),
                                      [&](Entity u) { return u != t && hole.count(u); });
      if (inside) continue;
      mesh::EntityList fv = mesh.vertices(f);
      Entity apex;
      for (Entity x : mesh.vertices(t))
        if (x != fv[0] && x != fv[1] && x != fv[2]) apex = x;
      NeighbourCavity::Face face;
      face.vertices = {fv[0], fv[1], fv[2]};
      face.holeAbove = orient3d(mesh.point(fv[0]), mesh.point(fv[1]), mesh.point(fv[2]), mesh.point(apex)) > 0;
      face.region = region;
      out.faces.push_back(face);
    }
  }
  out.removedTets = int(hole.size());
  std::vector<Entity> tets(hole.begin(), hole.end());
  mesh::removeCavity(mesh, tets);
  return out;
}

void refillNeighbours(Mesh& mesh, const NeighbourCavity& cavity, int body, bool scaleInvariant) {
  std::vector<volume::CavityFace> faces;
  for (const NeighbourCavity::Face& f : cavity.faces) {
    Entity t = mesh.findEntity(Topo::Triangle, f.vertices);
    GALM_CHECK(t.valid(), "thin body: a face around a neighbour's hole was lost");
    // (Found by its vertices: its stored order may be another rotation, or reversed.)
    mesh::EntityList tv = mesh.vertices(t);
    int k = 0;
    while (tv[0] != f.vertices[k]) ++k;
    const bool same = tv[1] == f.vertices[(k + 1) % 3];
    const bool above = same == f.holeAbove;
    faces.push_back(above ? volume::CavityFace{t, -1, f.region} : volume::CavityFace{t, f.region, -1});
  }
  for (Entity t : mesh.entities(2)) {
    EntityId on = mesh.classification(t);
    auto beyond = cavity.regionBeyond.find(on.tag);
    if (on.dim != 2 || beyond == cavity.regionBeyond.end() || mesh.up(t).size() != 1) continue;
    Entity tet = mesh.up(t)[0];
    if (mesh.classification(tet) != EntityId{3, body}) continue;
    mesh::EntityList fv = mesh.vertices(t);
    Entity apex;
    for (Entity x : mesh.vertices(tet))
      if (x != fv[0] && x != fv[1] && x != fv[2]) apex = x;
    const bool bodyAbove = orient3d(mesh.point(fv[0]), mesh.point(fv[1]), mesh.point(fv[2]), mesh.point(apex)) > 0;
    faces.push_back(bodyAbove ? volume::CavityFace{t, beyond->second, -1}
                              : volume::CavityFace{t, -1, beyond->second});
  }
  volume::VolumeOptions options;
  options.scaleInvariant = scaleInvariant;
  options.flatTriangles.maxAngleDeg = 0;  // the hole's faces are shared with kept tets
  volume::fillCavity(mesh, faces, options);
}

}  // namespace galm::thin
