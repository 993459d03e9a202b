// The opposite wall's model vertices and edges imprinted on the reference wall's mesh.

#include "thin/WallImprint.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "mesh/Modify.h"

namespace galm::thin {
namespace {

using mesh::Entity;
using mesh::Mesh;

bool onClosureOf(const model::Model& model, const BodyWalls& walls, EntityId x, EntityId of) {
  if (x == of) return true;
  if (of.dim == 2) return walls.closure->onClosure(x, of.tag);
  if (of.dim == 1 && x.dim == 0) {
    const auto& ends = model.boundary(of);
    return std::find(ends.begin(), ends.end(), x.tag) != ends.end();
  }
  return false;
}

// Barycentric coordinates of the point of triangle (a, b, c) closest to p (Ericson,
// "Real-Time Collision Detection", 5.1.5: the Voronoi regions of corners and sides).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

// x moved onto model entity `on` of the reference wall (a face or an edge), with its
// parameters; a parameter guess from `near` on a face.
model::ClosestPoint onEntity(const Mesh& mesh, const model::Model& model, EntityId on,
                             const Vec3& x, Entity near) {
  if (on.dim == 1) return model.closestPointOnEdge(on.tag, x);
  return model.closestPointOnFace(on.tag, x, paramGuess(mesh, near, on.tag));
}

// The image of x on the candidate opposite faces (the closest of them); `hints` holds
// parameter guesses per face (a fast local projection instead of a global search).
Located faceImage(const model::Model& model, const std::set<int>& candidates, const Vec3& x,
                  const std::map<int, Vec2>* hints = nullptr) {
  Located best{x, Vec2::Zero(), {}};
  double bestD = 1e300;
  for (int g : candidates) {
    std::optional<Vec2> guess;
    if (hints)
      if (auto it = hints->find(g); it != hints->end()) guess = it->second;
    model::ClosestPoint c = model.closestPointOnFace(g, x, guess);
    if (c.distance < bestD) {
      bestD = c.distance;
      best = {c.point, c.param, {2, g}};
    }
  }
  return best;
}

// True if two face images lie on two sides of a seam of their (periodic) face.
bool acrossSeam(const model::Model& model, const Located& a, const Located& b) {
  if (a.on.dim != 2 || a.on != b.on) return false;
  const Vec2 period = model.paramRange(a.on).period;
  for (int k = 0; k < 2; ++k)
    if (period[k] > 0 && std::abs(a.param[k] - b.param[k]) > 0.5 * period[k]) return true;
  return false;
}

// A reference vertex already imprinted with a corner joined to corner w by an opposite
// model edge shorter than the reference edges at that vertex (invalid if none).
Entity shortEdgeNeighbour(const Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                          const ForcedImages& forced, const std::map<int, Entity>& taken, int w,
                          int& other) {
  for (int E : model.upward({0, w})) {
    if (!walls.onOpp({1, E}) || walls.onRef({1, E})) continue;
    for (int w2 : model.boundary({1, E})) {
      if (w2 == w) continue;
      std::vector<Entity> at;
      if (auto it = taken.find(w2); it != taken.end()) at.push_back(it->second);
      for (auto& [p, on] : forced)
        if (on == EntityId{0, w2}) at.push_back(p);
      for (Entity p : at) {
        double shortest = 1e300;
        for (Entity e : mesh.up(p))
          shortest = std::min(shortest, (mesh.point(otherVertex(mesh, e, p)) - mesh.point(p)).norm());
        if (model.measure({1, E}) < 0.5 * shortest) {
          other = w2;
          return p;
        }
      }
    }
  }
  return {};
}

// The opposite model edges crossed between adjacent images on faces f and g near x: the
// edge bounding both (a seam of f if f == g), nearest to x; where f and g do not meet (a
// face narrower than the bisection sees lies between), the edges along the fewest faces
// from f to g, each the nearest to x of those between its two faces.
std::vector<int> crossedEdges(const model::Model& model, const BodyWalls& walls, int f, int g,
                              const Vec3& x) {
  auto between = [&](int p, int q) {
    int best = -1;
    double bestD = 1.5 * walls.thickness;
    for (int E = 0; E < model.count(1); ++E) {
      EntityId id{1, E};
      if (!walls.onOpp(id) || walls.onRef(id)) continue;
      const auto& up = model.upward(id);
      const bool seam = p == q;
      if (seam ? !(up.size() == 1 && up[0] == p)
               : !(walls.closure->onClosure(id, p) && walls.closure->onClosure(id, q)))
        continue;
      double d = model.closestPointOnEdge(E, x).distance;
      if (d < bestD) {
        bestD = d;
        best = E;
      }
    }
    return best;
  };
  if (int E = between(f, g); E >= 0) return {E};
  if (f == g) return {};
  // Breadth-first over opposite faces that share an opposite model edge.
  std::map<int, int> from{{f, f}};
  std::deque<int> queue{f};
  while (!queue.empty() && !from.count(g)) {
    int p = queue.front();
    queue.pop_front();
    for (int E : model.boundary({2, p})) {
      if (walls.onRef({1, E})) continue;
      for (int q : model.upward({1, E}))
        if (walls.opp.count(q) && !from.count(q)) {
          from[q] = p;
          queue.push_back(q);
        }
    }
  }
  if (!from.count(g)) return {};
  std::vector<int> faces{g};
  while (faces.back() != f) faces.push_back(from[faces.back()]);
  std::reverse(faces.begin(), faces.end());
  std::vector<int> out;
  for (size_t i = 0; i + 1 < faces.size(); ++i) {
    int E = between(faces[i], faces[i + 1]);
    if (E < 0) return {};
    out.push_back(E);
  }
  return out;
}

}  // namespace

bool BodyWalls::onRef(EntityId e) const {
  for (int f : closure->facesAt(e))
    if (ref.count(f)) return true;
  return false;
}

bool BodyWalls::onOpp(EntityId e) const {
  for (int f : closure->facesAt(e))
    if (opp.count(f)) return true;
  return false;
}

std::set<int> BodyWalls::sideFacesAt(EntityId e) const {
  std::set<int> s;
  for (int f : closure->facesAt(e))
    if (sides.count(f)) s.insert(f);
  return s;
}

std::set<int> BodyWalls::candidatesFor(EntityId e) const {
  std::set<int> out;
  for (int f : closure->facesAt(e)) {
    auto it = oppositesOfRef.find(f);
    if (it == oppositesOfRef.end()) continue;
    for (int g : it->second)
      if (opp.count(g)) out.insert(g);
  }
  return out.empty() ? opp : out;
}

std::optional<EntityId> commonOpposite(const model::Model& model, const BodyWalls& walls,
                                       EntityId a, EntityId b, int dim) {
  if (a.dim == dim && (a == b || onClosureOf(model, walls, b, a))) return a;
  if (b.dim == dim && onClosureOf(model, walls, a, b)) return b;
  if (dim == 2) {
    for (int g : walls.opp)
      if (walls.closure->onClosure(a, g) && walls.closure->onClosure(b, g)) return EntityId{2, g};
  } else if (dim == 1) {
    for (int e = 0; e < model.count(1); ++e) {
      EntityId E{1, e};
      if (walls.onOpp(E) && onClosureOf(model, walls, a, E) && onClosureOf(model, walls, b, E))
        return E;
    }
  }
  return std::nullopt;
}

namespace {

// True if model edge e is a seam of face g (g on both its sides).
bool isSeamOf(const model::Model& model, int e, int g) {
  const auto& up = model.upward({1, e});
  return up.size() == 1 && up[0] == g;
}

// The parameters on periodic face g of an image, or nullopt where they are ambiguous (on
// the face's seam or a corner of it).
std::optional<Vec2> paramOn(const model::Model& model, int g, const Located& l) {
  if (l.on == EntityId{2, g}) return l.param;
  if (l.on.dim == 1 && isSeamOf(model, l.on.tag, g)) return std::nullopt;
  if (l.on.dim == 0)
    for (int e : model.upward(l.on))
      if (isSeamOf(model, e, g)) return std::nullopt;
  return model.closestPointOnFace(g, l.point).param;
}

}  // namespace

bool joinable(const model::Model& model, const BodyWalls& walls, const Located& a, const Located& b) {
  std::optional<EntityId> g = commonOpposite(model, walls, a.on, b.on, 2);
  if (!g) return false;
  if (a.on.dim == 2 && b.on.dim == 2) return !acrossSeam(model, a, b);
  // Images on an edge or corner of a periodic face may still lie on two sides of its seam
  // (unless both are on one opposite edge).
  const Vec2 period = model.paramRange(*g).period;
  if (period.x() <= 0 && period.y() <= 0) return true;
  if (commonOpposite(model, walls, a.on, b.on, 1)) return true;
  std::optional<Vec2> pa = paramOn(model, g->tag, a), pb = paramOn(model, g->tag, b);
  if (!pa || !pb) return true;
  return !acrossSeam(model, {a.point, *pa, *g}, {b.point, *pb, *g});
}

std::string imprintOppositeVertices(Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                                    const std::map<int, Entity>& taken, ForcedImages& forced,
                                    const std::function<void()>& beforeChange) {
  for (int w = 0; w < model.count(0); ++w) {
    if (!walls.onOpp({0, w}) || walls.onRef({0, w}) || taken.count(w)) continue;
    const Vec3 corner = model.vertexPoint(w);
    const bool atSide = !walls.sideFacesAt({0, w}).empty();
    // A corner joined by an opposite model edge shorter than the mesh to a corner already
    // imprinted at p: a split of the reference edge at p that points most towards it, so
    // that the short edge has its reference edge.
    int w2 = -1;
    if (Entity p = shortEdgeNeighbour(mesh, model, walls, forced, taken, w, w2); p.valid()) {
      Entity bestEdge;
      double bestCos = 0.0;
      for (Entity e : mesh.up(p)) {
        EntityId on = mesh.classification(e);
        if (on.dim == 3 || !walls.onRef(on) || (on.dim == 2 && !walls.ref.count(on.tag))) continue;
        if (atSide && walls.sideFacesAt(on).empty()) continue;
        Vec3 d = mesh.point(otherVertex(mesh, e, p)) - mesh.point(p);
        double c = d.normalized().dot((corner - model.vertexPoint(w2)).normalized());
        if (c > bestCos) {
          bestCos = c;
          bestEdge = e;
        }
      }
      if (bestEdge.valid()) {
        beforeChange();
        const Vec3 q = mesh.point(otherVertex(mesh, bestEdge, p));
        const double len = (q - mesh.point(p)).norm();
        const double u = std::clamp((corner - model.vertexPoint(w2)).norm() / len, 0.02, 0.5);
        model::ClosestPoint c = onEntity(mesh, model, mesh.classification(bestEdge),
                                         mesh.point(p) + u * (q - mesh.point(p)), p);
        if (std::optional<Entity> nv = mesh::splitEdge(mesh, bestEdge, c.point, c.param)) {
          forced[*nv] = {0, w};
          continue;
        }
      }
    }
    // The reference entity nearest to the corner: a triangle of the reference wall, or, for
    // a corner on a side strip, a mesh edge on the reference wall's edge next to a strip.
    Entity bestFace;
    Vec3 bestBary = Vec3::Zero();
    double bestD = 1e300;
    for (Entity f : mesh.entities(2)) {
      EntityId on = mesh.classification(f);
      if (on.dim != 2 || !walls.ref.count(on.tag)) continue;
      mesh::EntityList v = mesh.vertices(f);
      const Vec3 &a = mesh.point(v[0]), &b = mesh.point(v[1]), &c = mesh.point(v[2]);
      if (atSide) {
        // Only the sides of the triangle on a reference model edge next to the strip.
        for (int s = 0; s < 3; ++s) {
          Entity e = mesh.findEdge(v[s], v[(s + 1) % 3]);
          EntityId eon = mesh.classification(e);
          if (eon.dim != 1 || walls.sideFacesAt(eon).empty()) continue;
          const Vec3 &p = mesh.point(v[s]), &q = mesh.point(v[(s + 1) % 3]);
          double u = std::clamp((corner - p).dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
          double d = (p + u * (q - p) - corner).norm();
          if (d < bestD) {
            bestD = d;
            bestFace = f;
            bestBary = Vec3::Zero();
            bestBary[s] = 1 - u;
            bestBary[(s + 1) % 3] = u;
          }
        }
        continue;
      }
      Vec3 l = closestOnTriangle(corner, a, b, c);
      double d = (l[0] * a + l[1] * b + l[2] * c - corner).norm();
      if (d < bestD) {
        bestD = d;
        bestFace = f;
        bestBary = l;
      }
    }
    if (!bestFace.valid() || bestD > walls.reach(atSide))
      return "opposite model vertex " + std::to_string(w) + " at " + pointText(corner) +
             " has no reference wall within " + std::to_string(walls.reach(atSide));
    mesh::EntityList v = mesh.vertices(bestFace);
    int corner3 = 0;
    for (int i = 1; i < 3; ++i)
      if (bestBary[i] > bestBary[corner3]) corner3 = i;
    int side3 = 0;  // the corner opposite the side the point is nearest to
    for (int i = 1; i < 3; ++i)
      if (bestBary[i] < bestBary[side3]) side3 = i;
    const Vec3 x = bestBary[0] * mesh.point(v[0]) + bestBary[1] * mesh.point(v[1]) +
                   bestBary[2] * mesh.point(v[2]);
    Entity made;
    const Entity near = v[corner3];
    const bool nearFree = mesh.classification(near).dim != 0 && !forced.count(near) &&
                          (!atSide || !walls.sideFacesAt(mesh.classification(near)).empty());
    if (bestBary[corner3] > 0.7 && nearFree) {
      made = near;
    } else {
      beforeChange();
      if (bestBary[corner3] > 0.7) {
        // The nearest vertex already stands for something else (two opposite corners
        // closer than the mesh size): a split of its side towards the corner.
        int next = (corner3 + 1) % 3, other = (corner3 + 2) % 3;
        side3 = bestBary[next] >= bestBary[other] ? other : next;
      }
      if (bestBary[side3] < 0.2 || atSide || bestBary[corner3] > 0.7) {
        Entity e = mesh.findEdge(v[(side3 + 1) % 3], v[(side3 + 2) % 3]);
        const Vec3 &p = mesh.point(mesh.down(e, 0)), &q = mesh.point(mesh.down(e, 1));
        double u = std::clamp((x - p).dot(q - p) / (q - p).squaredNorm(), 0.1, 0.9);
        model::ClosestPoint c = onEntity(mesh, model, mesh.classification(e), p + u * (q - p), mesh.down(e, 0));
        std::optional<Entity> nv = mesh::splitEdge(mesh, e, c.point, c.param);
        if (!nv) return "the reference edge under opposite model vertex " + std::to_string(w) + " cannot be split";
        made = *nv;
      } else {
        model::ClosestPoint c = onEntity(mesh, model, mesh.classification(bestFace), x, v[0]);
        std::optional<Entity> nv = mesh::splitFace(mesh, bestFace, c.point, c.param);
        if (!nv) return "the reference triangle under opposite model vertex " + std::to_string(w) + " cannot be split";
        made = *nv;
      }
    }
    forced[made] = {0, w};
  }
  return "";
}

namespace {

// True if mesh entity e lies on the reference wall (and not on the opposite one).
bool onWall(const Mesh& mesh, const BodyWalls& walls, Entity e) {
  EntityId on = mesh.classification(e);
  return on.dim == 2 ? walls.ref.count(on.tag) > 0 : on.dim < 2 && walls.onRef(on) && !walls.onOpp(on);
}

// True if an image is on opposite model edge `edge` or one of its corners.
bool standsFor(const model::Model& model, const Located& img, int edge) {
  if (img.on == EntityId{1, edge}) return true;
  if (img.on.dim != 0) return false;
  const auto& ends = model.boundary({1, edge});
  return std::find(ends.begin(), ends.end(), img.on.tag) != ends.end();
}

// Where along a reference edge its image crosses an opposite model edge.
struct ImageChange {
  double t;  // along the edge, 0 at its first vertex
  int edge;  // the opposite model edge crossed
};

// The crossings along reference edge (a, b), whose ends have images ia and ib, in order
// along it; those at an end whose image already stands for that edge are dropped.
std::vector<ImageChange> imageChangesAlong(const Mesh& mesh, const model::Model& model,
                                           const BodyWalls& walls, Entity a, Entity b,
                                           const Located& ia, const Located& ib) {
  // Where along the edge the image changes face (or crosses a seam): nested bisection
  // on the straight edge, whose points' images are taken on the faces either end can see,
  // finds every change (a narrow opposite face gives two).
  std::set<int> candidates = walls.candidatesFor(mesh.classification(a));
  for (int g : walls.candidatesFor(mesh.classification(b))) candidates.insert(g);
  const Vec3 pa = mesh.point(a), pb = mesh.point(b);
  std::vector<ImageChange> changes;
  // Guesses for the bisection's projections: the parameters of the edge's first end.
  std::map<int, Vec2> hints;
  for (int g : candidates) hints[g] = model.closestPointOnFace(g, pa).param;
  std::function<void(double, const Located&, double, const Located&)> bisect =
      [&](double t0, const Located& g0, double t1, const Located& g1) {
        if (g0.on == g1.on && !acrossSeam(model, g0, g1)) return;
        if (t1 - t0 < 1e-4) {
          const double tc = 0.5 * (t0 + t1);
          for (int E : crossedEdges(model, walls, g0.on.tag, g1.on.tag, pa + tc * (pb - pa)))
            changes.push_back({tc, E});
          return;
        }
        const double tm = 0.5 * (t0 + t1);
        Located gm = faceImage(model, candidates, pa + tm * (pb - pa), &hints);
        bisect(t0, g0, tm, gm);
        bisect(tm, gm, t1, g1);
      };
  // An end whose image is an opposite vertex or edge starts on the face around it that
  // is closest (it need not be the face the end itself is closest to).
  auto endFace = [&](const Located& img, const Vec3& p) {
    if (img.on.dim == 2) return faceImage(model, candidates, p);
    std::set<int> around;
    for (int g : walls.closure->facesAt(img.on))
      if (walls.opp.count(g)) around.insert(g);
    return faceImage(model, around.empty() ? candidates : around, p);
  };
  bisect(0, endFace(ia, pa), 1, endFace(ib, pb));
  // A change at an end whose image is already on that edge (or its corner) is done.
  while (!changes.empty() && standsFor(model, ia, changes.front().edge)) changes.erase(changes.begin());
  while (!changes.empty() && standsFor(model, ib, changes.back().edge)) changes.pop_back();
  return changes;
}

// An end within a twentieth of the edge of the crossing of opposite edge E takes E as its
// image instead (no needle triangle), unless it is an imprinted or real corner, or a
// triangle would get all three images on the edge (a flat column). Its edges go back on
// the queue (the edge may cross a second opposite edge). True if it snapped.
bool snapToCrossing(const Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                    const ImageOf& image, ForcedImages& forced, Entity v, EntityId E,
                    std::deque<Entity>& edges) {
  if (mesh.classification(v).dim == 0 || forced.count(v)) return false;
  // Not where a triangle would get all three images on the edge (a flat column).
  for (Entity f : facesAround(mesh, v)) {
    EntityId fon = mesh.classification(f);
    if (fon.dim != 2 || !walls.ref.count(fon.tag)) continue;
    int onE = 0;
    for (Entity x : mesh.vertices(f))
      if (x != v)
        if (std::optional<Located> l = image(x); l && standsFor(model, *l, E.tag)) ++onE;
    if (onE == 2) return false;
  }
  forced[v] = E;
  // Its edges are looked at again (e itself may cross a second opposite edge).
  for (Entity f : mesh.up(v))
    if (onWall(mesh, walls, f)) edges.push_back(f);
  return true;
}

// A triangle whose three images fall on one opposite edge would give a flat column: the
// middle of the three along the edge (else another imprinted one) takes its own image on
// the faces instead, where that joins its neighbours.
void unflattenColumns(const Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                      const ImageOf& image, ForcedImages& forced) {
for (Entity f : mesh.entities(2)) {
  EntityId on = mesh.classification(f);
  if (on.dim != 2 || !walls.ref.count(on.tag)) continue;
  mesh::EntityList v = mesh.vertices(f);
  std::optional<Located> im[3] = {image(v[0]), image(v[1]), image(v[2])};
  if (!im[0] || !im[1] || !im[2]) continue;
  if (im[0]->on.dim > 1 || im[1]->on.dim > 1 || im[2]->on.dim > 1) continue;
  std::optional<EntityId> along = commonOpposite(model, walls, im[0]->on, im[1]->on, 1);
  if (!along || !commonOpposite(model, walls, *along, im[2]->on, 1)) continue;
  double u[3];
  for (int i = 0; i < 3; ++i) u[i] = model.closestPointOnEdge(along->tag, im[i]->point).param.x();
  // The middle one first, then any other imprinted one.
  std::vector<int> order;
  for (int i = 0; i < 3; ++i) {
    double lo = std::min(u[(i + 1) % 3], u[(i + 2) % 3]), hi = std::max(u[(i + 1) % 3], u[(i + 2) % 3]);
    if (u[i] >= lo && u[i] <= hi) order.insert(order.begin(), i);
    else order.push_back(i);
  }
  for (int i : order) {
    auto it = forced.find(v[i]);
    if (it == forced.end() || it->second.dim != 1) continue;
    // (Only where its own image joins all its neighbours'.)
    const EntityId was = it->second;
    forced.erase(it);
    std::optional<Located> own = image(v[i]);
    bool joins = own.has_value();
    for (Entity e : mesh.up(v[i])) {
      if (!joins) break;
      if (!onWall(mesh, walls, e)) continue;
      std::optional<Located> other = image(otherVertex(mesh, e, v[i]));
      joins = other && joinable(model, walls, *own, *other);
    }
    if (joins) break;
    forced[v[i]] = was;
  }
}
}

}  // namespace

int imprintOppositeEdges(Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                         const ImageOf& image, ForcedImages& forced,
                         const std::function<void()>& beforeChange) {
  int splits = 0;
  std::deque<Entity> edges;
  for (Entity e : mesh.entities(1))
    if (onWall(mesh, walls, e)) edges.push_back(e);
  // The pieces of a split edge go back in the queue: an edge may cross several opposite
  // edges (a narrow opposite face). Each split halves an edge, so this ends.
  while (!edges.empty()) {
    Entity e = edges.front();
    edges.pop_front();
    if (!mesh.alive(e) || e.topo != mesh::Topo::Edge) continue;
    const Entity a = mesh.down(e, 0), b = mesh.down(e, 1);
    std::optional<Located> ia = image(a), ib = image(b);
    if (!ia || !ib || joinable(model, walls, *ia, *ib)) continue;
    const std::vector<ImageChange> changes = imageChangesAlong(mesh, model, walls, a, b, *ia, *ib);
    if (changes.empty()) continue;  // unresolved: the plan reports it
    const double t = changes.front().t;
    const Vec3 pa = mesh.point(a), pb = mesh.point(b);
    // (A split is kept a fiftieth of the edge away from its ends. Not more: beside CAD
    // sliver faces 0.01 mm wide, crossings moved by a tenth of a 0.3 mm edge landed on the
    // wrong side of their neighbours and the columns folded.)
    const Vec3 x = pa + std::clamp(t, 0.02, 0.98) * (pb - pa);
    const EntityId E{1, changes.front().edge};
    if (t < 0.05 && snapToCrossing(mesh, model, walls, image, forced, a, E, edges)) continue;
    if (t > 0.95 && changes.size() == 1 && snapToCrossing(mesh, model, walls, image, forced, b, E, edges))
      continue;
    beforeChange();
    model::ClosestPoint c = onEntity(mesh, model, mesh.classification(e), x, a);
    std::optional<Entity> nv = mesh::splitEdge(mesh, e, c.point, c.param);
    if (!nv) continue;  // left crossing: the plan reports it
    forced[*nv] = E;
    ++splits;
    for (Entity f : mesh.up(*nv))
      if (onWall(mesh, walls, f)) edges.push_back(f);
  }
  unflattenColumns(mesh, model, walls, image, forced);
  return splits;
}

}  // namespace galm::thin
