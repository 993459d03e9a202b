#include "layers/HybridCells.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "common/Check.h"
#include "common/Predicates.h"
#include "layers/PrismTemplates.h"
#include "layers/StarKernel.h"
#include "mesh/Quality.h"

namespace galm::layers {

using mesh::Entity;
using mesh::Topo;

bool prismDecompositionsPositive(const std::array<Vec3, 6>& p) {
  // The six decompositions are the vertex-ID rule's splits (PrismTemplates.h) for the six
  // orders of the base vertices: every choice of the three quads' diagonals but the two
  // cyclic ones.
  std::array<int, 3> ids{0, 1, 2};
  do {
    for (const std::array<int, 4>& t : splitPrism(ids))
      if (!(orient3d(p[size_t(t[0])], p[size_t(t[1])], p[size_t(t[2])], p[size_t(t[3])]) > 0)) return false;
  } while (std::next_permutation(ids.begin(), ids.end()));
  return true;
}

bool pyramidDecompositionsPositive(const std::array<Vec3, 5>& p) {
  // Split by diagonal 0-2: (0 1 2 4) (0 2 3 4); by diagonal 1-3: (0 1 3 4) (1 2 3 4).
  static constexpr int kTets[4][4] = {{0, 1, 2, 4}, {0, 2, 3, 4}, {0, 1, 3, 4}, {1, 2, 3, 4}};
  for (const auto& t : kTets)
    if (!(orient3d(p[size_t(t[0])], p[size_t(t[1])], p[size_t(t[2])], p[size_t(t[3])]) > 0)) return false;
  return true;
}

namespace {

// Heights of the shell pyramid's apex above its quad's centre, as fractions of the shell's
// depth there (its nearest vertex off the quad): tried in turn (HybridCells.h).
constexpr double kShellHeights[] = {0.1, 0.2, 0.35, 0.5, 0.7};

// Where a split prism's new vertex is tried (splitCentre): heights between the centroids of
// its bottom and top (the centroid first), and the share of the way toward a corner.
constexpr double kSplitHeights[] = {0.5, 0.35, 0.65, 0.2, 0.8};
constexpr double kSplitPull = 0.4;

// What one side quad of a prism faces.
struct SideQuad {
  enum Kind { Fails, Boundary, Prism, Pyramid, Shell } kind = Fails;
  std::array<Entity, 2> triangles;  // the quad's two triangles in the tet mesh
  EntityId on;                      // their classification (a model face for a boundary quad)
  int other = -1;                   // Prism: the prism across
  std::array<Entity, 2> tets;       // Pyramid: the two tets across
  std::array<Entity, 5> pyramid;    // Pyramid, Shell: base (apex on its positive side), apex
  std::vector<Entity> shell;        // Shell: the tets around the quad's diagonal, off the prism
  Vec3 centre = Vec3::Zero();       // Shell: the new vertex (the pyramid's apex)
  int donor = -1;                   // Shell: the prism whose tets it takes, if any
  bool absorbed = false;            // Shell: built by the donor's star instead
};

// How a prism that stays split meets its merged neighbours.
enum class SplitPlan {
  Tets,      // no merged neighbour: its three tets stay
  Pyramid,   // one: the two tets on that quad become a pyramid, the third stays
  Centroid,  // two or three: a vertex at its centroid, a pyramid on each merged neighbour's
             // quad and tets on its other triangles
  Star,      // merged neighbours, and shells taking some of its tets: one vertex for both,
             // its tets and the shells' as one cavity (starCells)
};

// A quad that becomes a pyramid's base in a star: its corners and its two triangles.
struct StarQuad {
  std::array<Entity, 4> quad;
  std::array<Entity, 2> triangles;
};

// A cell of a star: its vertices (the new vertex as an invalid handle) and the cavity tet it
// comes from (for its layer index; invalid for a pyramid).
struct StarCell {
  std::vector<Entity> vertices;
  Entity from;
};

struct Candidate {
  std::array<Entity, 3> tets;
  std::array<SideQuad, 3> quads;
  EntityId region;
  bool found = false;  // its three tets are in the mesh
  bool valid = false;  // all six decompositions positive
  bool merge = false;
  SplitPlan plan = SplitPlan::Tets;
  std::optional<Vec3> centre;  // SplitPlan::Centroid, Star: the new vertex
  std::vector<Entity> cavity;  // SplitPlan::Star: its tets and the shells'
  std::vector<StarQuad> starQuads;  // SplitPlan::Star: the pyramids' bases
};

// The tet of `up` that is not in `own`, or an invalid handle.
Entity across(mesh::UpRange up, const std::array<Entity, 3>& own) {
  for (Entity t : up)
    if (std::find(own.begin(), own.end(), t) == own.end()) return t;
  return Entity{};
}

// The vertices of side quad s of prism p: bottom s, bottom s+1, top s+1, top s.
std::array<Entity, 4> quadOf(const LayerPrism& p, int s) {
  return {p[size_t(s)], p[size_t((s + 1) % 3)], p[size_t(3 + (s + 1) % 3)], p[size_t(3 + s)]};
}

class Hybridizer {
 public:
  Hybridizer(mesh::Mesh& mesh, const std::vector<std::pair<LayerPrism, int>>& prisms)
      : m_(mesh), prisms_(prisms), prismOfTet_(size_t(mesh.capacity(Topo::Tet)), -1) {}

  HybridStats run(std::vector<int>& layerOfPrism, std::vector<int>& layerOfTet) {
    layerOfTet_ = &layerOfTet;
    HybridStats stats;
    findTets();
    for (size_t i = 0; i < cands_.size(); ++i)
      if (cands_[i].found) classifyQuads(i);
    settle();
    for (const Candidate& c : cands_) {
      if (c.merge) continue;
      if (!c.found) ++stats.changedPrisms;
      else if (!c.valid) ++stats.invalidPrisms;
      else ++stats.unmatchedPrisms;
    }
    build(stats, layerOfPrism);
    layerOfTet.resize(size_t(m_.capacity(Topo::Tet)), -1);
    stats.splitPrisms = stats.invalidPrisms + stats.changedPrisms + stats.unmatchedPrisms;
    stats.tets = m_.count(Topo::Tet);
    return stats;
  }

 private:
  // The three tets of each prism (those with all four vertices among its six) and its validity.
  void findTets() {
    cands_.resize(prisms_.size());
    for (size_t i = 0; i < prisms_.size(); ++i) {
      const LayerPrism& p = prisms_[i].first;
      Candidate& c = cands_[i];
      // Any split of a prism into tets without a new vertex has its bottom triangle as a
      // face: from the tet on it, across the faces with all three vertices in the prism.
      std::set<Entity> found;
      bool alive = true;
      for (Entity v : p) alive = alive && v.valid() && m_.alive(v);
      auto inPrism = [&](Entity w) { return std::find(p.begin(), p.end(), w) != p.end(); };
      const Entity bottom = alive ? m_.findEntity(Topo::Triangle, std::array<Entity, 3>{p[0], p[1], p[2]}) : Entity{};
      std::vector<Entity> front;
      auto reach = [&](Entity f) {
        for (Entity t : m_.up(f)) {
          if (t.topo != Topo::Tet || found.count(t)) continue;
          const mesh::EntityList w = m_.vertices(t);
          if (std::all_of(w.begin(), w.end(), inPrism)) found.insert(t), front.push_back(t);
        }
      };
      if (bottom.valid()) reach(bottom);
      while (!front.empty() && found.size() <= 3) {
        const Entity t = front.back();
        front.pop_back();
        for (Entity f : m_.downs(t)) {
          const mesh::EntityList w = m_.vertices(f);
          if (std::all_of(w.begin(), w.end(), inPrism)) reach(f);
        }
      }
      if (found.size() != 3) continue;
      c.found = true;
      std::copy(found.begin(), found.end(), c.tets.begin());
      c.region = m_.classification(c.tets[0]);
      for (Entity t : c.tets) prismOfTet_[size_t(t.index)] = int(i);
      std::array<Vec3, 6> x;
      for (int k = 0; k < 6; ++k) x[size_t(k)] = m_.point(p[size_t(k)]);
      c.valid = prismDecompositionsPositive(x);
      c.merge = c.valid;
    }
  }

  // The pyramid on quad `quad` with apex `apex`, its base turned so that the apex is on its
  // positive side; empty if neither way has both decompositions positive.
  std::optional<std::array<Entity, 5>> pyramidOn(const std::array<Entity, 4>& quad, Entity apex) const {
    for (const std::array<Entity, 4>& base : {quad, std::array<Entity, 4>{quad[0], quad[3], quad[2], quad[1]}}) {
      const std::array<Vec3, 5> x{m_.point(base[0]), m_.point(base[1]), m_.point(base[2]), m_.point(base[3]),
                                  m_.point(apex)};
      if (pyramidDecompositionsPositive(x)) return std::array<Entity, 5>{base[0], base[1], base[2], base[3], apex};
    }
    return std::nullopt;
  }

  // The vertex of tet t off quad q.
  Entity apexOf(Entity t, const std::array<Entity, 4>& q) const {
    for (Entity w : m_.vertices(t))
      if (std::find(q.begin(), q.end(), w) == q.end()) return w;
    return Entity{};
  }

  // What each side quad of prism i faces (SideQuad's kinds).
  void classifyQuads(size_t i) {
    const LayerPrism& p = prisms_[i].first;
    Candidate& c = cands_[i];
    for (int s = 0; s < 3; ++s) {
      SideQuad& q = c.quads[size_t(s)];
      const std::array<Entity, 4> quad = quadOf(p, s);
      const auto& [a, b, b2, a2] = quad;
      // The quad's diagonal is a-b' or b-a'.
      q.triangles = {m_.findEntity(Topo::Triangle, std::array<Entity, 3>{a, b, b2}),
                     m_.findEntity(Topo::Triangle, std::array<Entity, 3>{a, b2, a2})};
      if (!q.triangles[0].valid() || !q.triangles[1].valid())
        q.triangles = {m_.findEntity(Topo::Triangle, std::array<Entity, 3>{a, b, a2}),
                       m_.findEntity(Topo::Triangle, std::array<Entity, 3>{b, b2, a2})};
      if (!q.triangles[0].valid() || !q.triangles[1].valid()) continue;
      q.on = m_.classification(q.triangles[0]);
      if (m_.classification(q.triangles[1]) != q.on) continue;
      const Entity o1 = across(m_.up(q.triangles[0]), c.tets), o2 = across(m_.up(q.triangles[1]), c.tets);
      if (!o1.valid() && !o2.valid()) {
        if (q.on.dim == 2) q.kind = SideQuad::Boundary;
        continue;
      }
      if (!o1.valid() || !o2.valid()) continue;
      const int p1 = prismOfTet_[size_t(o1.index)], p2 = prismOfTet_[size_t(o2.index)];
      if (p1 >= 0 || p2 >= 0) {
        if (p1 == p2 && p1 != int(i)) {
          q.kind = SideQuad::Prism, q.other = p1;
        } else if (p1 < 0 || p2 < 0) {
          // One triangle on another prism's tet, the other on a tet that is no prism's:
          // where two blends' prisms meet at a vertex with one growth curve. That prism
          // could give its tets to a shell pyramid here (settle() lets the lower index win).
          shellPyramid(i, quad, q, std::max(p1, p2));
          if (q.kind == SideQuad::Shell) q.donor = std::max(p1, p2);
        }
        continue;
      }
      // Two tets of the fill (or of a transition): a pyramid if they share the apex.
      const Entity apex = apexOf(o1, quad);
      if (apex.valid() && apexOf(o2, quad) == apex)
        if (std::optional<std::array<Entity, 5>> y = pyramidOn(quad, apex)) {
          q.kind = SideQuad::Pyramid;
          q.tets = {o1, o2};
          q.pyramid = *y;
          continue;
        }
      shellPyramid(i, quad, q);
    }
  }

  // A quad whose two tets across have different apexes (or no positive pyramid): the tets
  // around the quad's diagonal on that side (its shell) are taken out and a vertex inside
  // the shell becomes the apex of a pyramid on the quad, joined by tets to the shell's outer
  // triangles. Each shell tet t gives the two tets t with one end of the diagonal replaced by
  // the new vertex. The vertex is the first of a few points along the quad's normal at which
  // every new cell is positive (exact orient3d), taking the one whose worst tet dihedral is
  // smallest. Sets q to Shell, or leaves it Fails.
  // `donor`, if not -1, is a split prism whose tets the shell may take.
  void shellPyramid(size_t i, const std::array<Entity, 4>& quad, SideQuad& q, int donor = -1) const {
    const Candidate& c = cands_[i];
    const mesh::EntityList t0 = m_.vertices(q.triangles[0]), t1 = m_.vertices(q.triangles[1]);
    std::vector<Entity> diagonal;
    for (Entity v : t0)
      if (std::find(t1.begin(), t1.end(), v) != t1.end()) diagonal.push_back(v);
    if (diagonal.size() != 2) return;
    const Entity edge = m_.findEdge(diagonal[0], diagonal[1]);
    if (!edge.valid() || m_.classification(edge).dim != 3) return;  // an open shell
    std::vector<Entity> shell;
    for (Entity t : m_.computeAdjacent(edge, 3)) {
      if (std::find(c.tets.begin(), c.tets.end(), t) != c.tets.end()) continue;
      const int of = prismOfTet_[size_t(t.index)];
      if (t.topo != Topo::Tet || (of >= 0 && of != donor)) return;
      shell.push_back(t);
    }
    if (shell.empty()) return;
    const EntityId region = m_.classification(shell[0]);
    for (Entity t : shell)
      if (m_.classification(t) != region) return;
    // The quad's normal toward the shell (where the tets across it have their apexes).
    std::array<Vec3, 4> x;
    for (int k = 0; k < 4; ++k) x[size_t(k)] = m_.point(quad[size_t(k)]);
    const Vec3 mid = 0.25 * (x[0] + x[1] + x[2] + x[3]);
    Vec3 n = (x[2] - x[0]).cross(x[3] - x[1]);
    const Entity far = apexOf(across(m_.up(q.triangles[0]), c.tets), quad);
    if (!far.valid() || n.norm() == 0) return;
    if (n.dot(m_.point(far) - mid) < 0) n = -n;
    n.normalize();
    // The shell's depth: the nearest of its vertices off the quad, measured along the normal.
    double h = std::numeric_limits<double>::infinity();
    for (Entity t : shell)
      for (Entity w : m_.vertices(t))
        if (std::find(quad.begin(), quad.end(), w) == quad.end()) h = std::min(h, n.dot(m_.point(w) - mid));
    if (!(h > 0) || !std::isfinite(h)) return;
    double best = 180;
    for (double f : kShellHeights) {
      const Vec3 centre = mid + f * h * n;
      std::optional<double> worst = shellWorst(quad, diagonal, shell, centre);
      if (!worst || *worst >= best) continue;
      best = *worst;
      q.kind = SideQuad::Shell;
      q.shell = shell;
      q.centre = centre;
    }
    if (q.kind != SideQuad::Shell) {
      const std::optional<Vec3> k = kernelOf(shell, {StarQuad{quad, q.triangles}});
      if (k && shellWorst(quad, diagonal, shell, *k)) {
        q.kind = SideQuad::Shell;
        q.shell = shell;
        q.centre = *k;
      }
    }
    if (q.kind == SideQuad::Shell) {
      const std::array<Entity, 4> flipped{quad[0], quad[3], quad[2], quad[1]};
      const Vec3 nq = (x[2] - x[0]).cross(x[3] - x[1]);
      const std::array<Entity, 4>& base = nq.dot(q.centre - mid) > 0 ? quad : flipped;
      q.pyramid = {base[0], base[1], base[2], base[3], Entity{}};
    }
  }

  // The shell's new tets: each shell tet with one end of the diagonal replaced by the centre
  // (the centre as an invalid handle), in the shell tet's positive vertex order.
  std::vector<std::array<Entity, 4>> shellTets(const std::vector<Entity>& diagonal,
                                               const std::vector<Entity>& shell) const {
    std::vector<std::array<Entity, 4>> out;
    for (Entity t : shell) {
      const mesh::EntityList v = m_.vertices(t);
      for (Entity d : diagonal) {
        std::array<Entity, 4> n{v[0], v[1], v[2], v[3]};
        for (Entity& w : n)
          if (w == d) w = Entity{};
        out.push_back(n);
      }
    }
    return out;
  }

  // The largest dihedral angle of the shell's new tets with the centre at `centre`, or
  // nothing if one of them or the pyramid is not positive.
  std::optional<double> shellWorst(const std::array<Entity, 4>& quad, const std::vector<Entity>& diagonal,
                                   const std::vector<Entity>& shell, const Vec3& centre) const {
    std::array<Vec3, 5> y{m_.point(quad[0]), m_.point(quad[1]), m_.point(quad[2]), m_.point(quad[3]), centre};
    if (!pyramidDecompositionsPositive(y)) {
      std::swap(y[1], y[3]);
      if (!pyramidDecompositionsPositive(y)) return std::nullopt;
    }
    double worst = 0;
    for (const std::array<Entity, 4>& t : shellTets(diagonal, shell)) {
      std::array<Vec3, 4> p;
      for (int k = 0; k < 4; ++k) p[size_t(k)] = t[size_t(k)].valid() ? m_.point(t[size_t(k)]) : centre;
      if (!(orient3d(p[0], p[1], p[2], p[3]) > 0)) return std::nullopt;
      worst = std::max(worst, mesh::tetMaxDihedralAngle(p[0], p[1], p[2], p[3]));
    }
    return worst;
  }

  // The sides of split prism i that face merged prisms.
  std::vector<int> mergedSides(size_t i) const {
    std::vector<int> sides;
    for (int s = 0; s < 3; ++s) {
      const SideQuad& q = cands_[i].quads[size_t(s)];
      if (q.kind == SideQuad::Prism && cands_[size_t(q.other)].merge) sides.push_back(s);
    }
    return sides;
  }

  // The centroid split of prism i with pyramids on `sides`: its cells as vertex lists (the
  // centroid as an invalid handle), or empty if one is not positive.
  std::optional<std::vector<std::vector<Entity>>> centroidCells(size_t i, const std::vector<int>& sides,
                                                               const Vec3& centre) const {
    const LayerPrism& p = prisms_[i].first;
    const Candidate& c = cands_[i];
    std::vector<std::vector<Entity>> cells;
    // The vertex of the prism's tet on face `f` off it: the prism's inner side of f.
    auto innerApex = [&](const std::vector<Entity>& f) {
      for (Entity t : c.tets) {
        Entity off;
        int on = 0;
        for (Entity w : m_.vertices(t))
          if (std::find(f.begin(), f.end(), w) != f.end()) ++on;
          else off = w;
        if (on == 3) return off;
      }
      return Entity{};
    };
    // The tet on triangle t with apex the centre, which must lie on the prism's inner side
    // of t (where its own tet on t is): a prism that is not convex may have its centroid
    // outside a face, and the tet there would overlap the cell across.
    auto tetTo = [&](std::array<Entity, 3> t) -> bool {
      const Entity inner = innerApex({t[0], t[1], t[2]});
      if (!inner.valid()) return false;
      if (!(orient3d(m_.point(t[0]), m_.point(t[1]), m_.point(t[2]), m_.point(inner)) > 0)) std::swap(t[1], t[2]);
      if (!(orient3d(m_.point(t[0]), m_.point(t[1]), m_.point(t[2]), centre) > 0)) return false;
      cells.push_back({t[0], t[1], t[2], Entity{}});
      return true;
    };
    if (!tetTo({p[0], p[1], p[2]}) || !tetTo({p[3], p[4], p[5]})) return std::nullopt;
    for (int s = 0; s < 3; ++s) {
      const std::array<Entity, 4> quad = quadOf(p, s);
      if (std::count(sides.begin(), sides.end(), s)) {
        // The base turned toward the prism's inside (where its own tets on the quad are).
        const std::array<Entity, 2> own = ownTetsOn(i, s);
        const Entity inner = own[0].valid() ? apexOf(own[0], quad) : Entity{};
        if (!inner.valid()) return std::nullopt;
        std::array<Entity, 4> base = quad;
        const Vec3 n = (m_.point(base[2]) - m_.point(base[0])).cross(m_.point(base[3]) - m_.point(base[1]));
        const Vec3 mid = 0.25 * (m_.point(base[0]) + m_.point(base[1]) + m_.point(base[2]) + m_.point(base[3]));
        if (n.dot(m_.point(inner) - mid) < 0) base = {quad[0], quad[3], quad[2], quad[1]};
        const std::array<Vec3, 5> x{m_.point(base[0]), m_.point(base[1]), m_.point(base[2]), m_.point(base[3]), centre};
        if (!pyramidDecompositionsPositive(x)) return std::nullopt;
        cells.push_back({base[0], base[1], base[2], base[3], Entity{}});
      } else {
        for (Entity t : c.quads[size_t(s)].triangles) {
          const mesh::EntityList v = m_.vertices(t);
          if (!tetTo({v[0], v[1], v[2]})) return std::nullopt;
        }
      }
    }
    return cells;
  }

  // The star of `cavity` (tets) from a new vertex at `centre`: a pyramid on each of `quads`
  // (two triangles on the cavity's boundary each) and a tet on each other boundary triangle,
  // the cavity tet there with its vertex off the triangle replaced by the new one (so that
  // it keeps its orientation). Empty if a cell is not positive, a quad is not on the
  // boundary, or a vertex of the cavity is on no boundary triangle (it would be lost).
  std::optional<std::vector<StarCell>> starCells(const std::vector<Entity>& cavity,
                                                 const std::vector<StarQuad>& quads,
                                                 const Vec3& centre) const {
    const std::set<Entity> in(cavity.begin(), cavity.end());
    std::set<Entity> quadTriangles, onBoundary;
    for (const StarQuad& q : quads) quadTriangles.insert(q.triangles.begin(), q.triangles.end());
    std::vector<StarCell> cells;
    size_t quadTrianglesSeen = 0;
    for (Entity t : cavity) {
      const mesh::EntityList v = m_.vertices(t);
      for (Entity f : m_.downs(t)) {
        bool inner = false;
        for (Entity u : m_.up(f)) inner = inner || (u != t && in.count(u));
        if (inner) continue;
        const mesh::EntityList fv = m_.vertices(f);
        onBoundary.insert(fv.begin(), fv.end());
        if (quadTriangles.count(f)) {
          ++quadTrianglesSeen;
          continue;
        }
        StarCell cell{std::vector<Entity>(v.begin(), v.end()), t};
        std::array<Vec3, 4> x;
        for (size_t k = 0; k < 4; ++k) {
          if (std::find(fv.begin(), fv.end(), cell.vertices[k]) == fv.end()) cell.vertices[k] = Entity{};
          x[k] = cell.vertices[k].valid() ? m_.point(cell.vertices[k]) : centre;
        }
        if (!(orient3d(x[0], x[1], x[2], x[3]) > 0)) return std::nullopt;
        cells.push_back(std::move(cell));
      }
    }
    if (quadTrianglesSeen != 2 * quads.size()) return std::nullopt;
    for (Entity t : cavity)
      for (Entity w : m_.vertices(t))
        if (!onBoundary.count(w)) return std::nullopt;
    for (const StarQuad& q : quads) {
      std::array<Entity, 4> base = q.quad;
      std::array<Vec3, 5> x{m_.point(base[0]), m_.point(base[1]), m_.point(base[2]), m_.point(base[3]), centre};
      if (!pyramidDecompositionsPositive(x)) {
        base = {q.quad[0], q.quad[3], q.quad[2], q.quad[1]};
        std::swap(x[1], x[3]);
        if (!pyramidDecompositionsPositive(x)) return std::nullopt;
      }
      cells.push_back(StarCell{{base[0], base[1], base[2], base[3], Entity{}}, Entity{}});
    }
    return cells;
  }

  // The half-spaces the new vertex of starCells() must lie in: the inner side of each
  // boundary triangle's plane, and for each quad the inner side of the planes of the four
  // triangles of its two splits (a pyramid's decompositions).
  std::vector<HalfSpace> starHalfSpaces(const std::vector<Entity>& cavity, const std::vector<StarQuad>& quads) const {
    const std::set<Entity> in(cavity.begin(), cavity.end());
    std::set<Entity> quadTriangles;
    for (const StarQuad& q : quads) quadTriangles.insert(q.triangles.begin(), q.triangles.end());
    std::vector<HalfSpace> out;
    std::map<Entity, Entity> innerOf;  // quad triangle -> the cavity tet's vertex off it
    for (Entity t : cavity)
      for (Entity f : m_.downs(t)) {
        bool inner = false;
        for (Entity u : m_.up(f)) inner = inner || (u != t && in.count(u));
        if (inner) continue;
        const mesh::EntityList fv = m_.vertices(f);
        Entity off;
        for (Entity w : m_.vertices(t))
          if (std::find(fv.begin(), fv.end(), w) == fv.end()) off = w;
        if (quadTriangles.count(f)) {
          innerOf[f] = off;
          continue;
        }
        Vec3 n = (m_.point(fv[1]) - m_.point(fv[0])).cross(m_.point(fv[2]) - m_.point(fv[0]));
        if (n.dot(m_.point(off) - m_.point(fv[0])) < 0) n = -n;
        out.push_back({n, m_.point(fv[0])});
      }
    for (const StarQuad& q : quads) {
      const auto it = innerOf.find(q.triangles[0]);
      if (it == innerOf.end()) continue;  // starCells() refuses it
      std::array<Vec3, 4> x;
      for (int k = 0; k < 4; ++k) x[size_t(k)] = m_.point(q.quad[size_t(k)]);
      const Vec3 mid = 0.25 * (x[0] + x[1] + x[2] + x[3]);
      Vec3 nq = (x[2] - x[0]).cross(x[3] - x[1]);
      if (nq.dot(m_.point(it->second) - mid) < 0) nq = -nq;
      static constexpr int kSplits[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 1, 3}, {1, 2, 3}};
      for (const auto& tri : kSplits) {
        Vec3 n = (x[size_t(tri[1])] - x[size_t(tri[0])]).cross(x[size_t(tri[2])] - x[size_t(tri[0])]);
        if (n.dot(nq) < 0) n = -n;
        out.push_back({n, x[size_t(tri[0])]});
      }
    }
    return out;
  }

  // The deepest point of the star's kernel (kernelCentre), if starCells() takes it.
  std::optional<Vec3> kernelOf(const std::vector<Entity>& cavity, const std::vector<StarQuad>& quads) const {
    Vec3 near = Vec3::Zero();
    int n = 0;
    for (Entity t : cavity)
      for (Entity w : m_.vertices(t)) near += m_.point(w), ++n;
    if (n == 0) return std::nullopt;
    near /= n;
    double reach = 0;
    for (Entity t : cavity)
      for (Entity w : m_.vertices(t)) reach = std::max(reach, (m_.point(w) - near).norm());
    const std::optional<Vec3> c = kernelCentre(starHalfSpaces(cavity, quads), near, reach);
    if (c && starCells(cavity, quads, *c)) return c;
    return std::nullopt;
  }

  // Split prism i's star with the shells that take its tets (SplitPlan::Star): fills the
  // candidate's cavity, quads and centre, or returns false. The centre is tried where
  // splitCentre() tries it, then at the shells' own apexes.
  bool planStar(size_t i, const std::vector<int>& sides, const std::vector<std::pair<size_t, int>>& taken) {
    Candidate& c = cands_[i];
    std::set<Entity> cavity(c.tets.begin(), c.tets.end());
    std::vector<StarQuad> quads;
    for (int s : sides) quads.push_back({quadOf(prisms_[i].first, s), c.quads[size_t(s)].triangles});
    for (const auto& [o, so] : taken) {
      const SideQuad& q = cands_[o].quads[size_t(so)];
      cavity.insert(q.shell.begin(), q.shell.end());
      quads.push_back({quadOf(prisms_[o].first, so), q.triangles});
    }
    // Every tet of the cavity is free or claimed by one of the shells taken.
    for (Entity t : cavity) {
      const auto it = claimedBy_.find(t);
      if (it != claimedBy_.end() && std::find(taken.begin(), taken.end(), it->second) == taken.end()) return false;
    }
    c.cavity.assign(cavity.begin(), cavity.end());
    c.starQuads = quads;
    const LayerPrism& p = prisms_[i].first;
    std::array<Vec3, 6> x;
    for (int k = 0; k < 6; ++k) x[size_t(k)] = m_.point(p[size_t(k)]);
    const Vec3 bottom = (x[0] + x[1] + x[2]) / 3.0, top = (x[3] + x[4] + x[5]) / 3.0;
    std::vector<Vec3> centres;
    for (double t : kSplitHeights) {
      const Vec3 axis = bottom + t * (top - bottom);
      centres.push_back(axis);
      for (const Vec3& corner : x) centres.push_back(axis + kSplitPull * (corner - axis));
    }
    for (const auto& [o, so] : taken) centres.push_back(cands_[o].quads[size_t(so)].centre);
    for (const Vec3& centre : centres)
      if (starCells(c.cavity, quads, centre)) {
        c.centre = centre;
        return true;
      }
    c.centre = kernelOf(c.cavity, quads);
    return c.centre.has_value();
  }

  // The first point inside prism i from which its centroid split with pyramids on `sides`
  // is positive: its centroid, then points between the centroids of its bottom and top
  // (a twisted prism's kernel need not hold its centroid), each also pulled toward each of
  // its six corners.
  std::optional<Vec3> splitCentre(size_t i, const std::vector<int>& sides) const {
    const LayerPrism& p = prisms_[i].first;
    std::array<Vec3, 6> x;
    for (int k = 0; k < 6; ++k) x[size_t(k)] = m_.point(p[size_t(k)]);
    const Vec3 bottom = (x[0] + x[1] + x[2]) / 3.0, top = (x[3] + x[4] + x[5]) / 3.0;
    for (double t : kSplitHeights) {
      const Vec3 axis = bottom + t * (top - bottom);
      if (centroidCells(i, sides, axis)) return axis;
      for (const Vec3& corner : x) {
        const Vec3 pulled = axis + kSplitPull * (corner - axis);
        if (centroidCells(i, sides, pulled)) return pulled;
      }
    }
    // The kernel's deepest point; centroidCells() is the star of the prism's tets.
    std::vector<StarQuad> quads;
    for (int s : sides) quads.push_back({quadOf(p, s), cands_[i].quads[size_t(s)].triangles});
    const std::vector<Entity> cavity(cands_[i].tets.begin(), cands_[i].tets.end());
    const std::optional<Vec3> k = kernelOf(cavity, quads);
    if (k && centroidCells(i, sides, *k)) return k;
    return std::nullopt;
  }

  // Round after round: a prism facing a split prism that cannot give it a quad (a pyramid
  // from two of its tets, or its centroid split), or whose pyramid's tets an earlier prism
  // took, or a prism across one of its quads that stays split with tets there, is taken out.
  void settle() {
    for (bool changed = true; changed;) {
      changed = false;
      claimed_.clear();
      claimedBy_.clear();
      donated_.clear();
      auto unmerge = [&](size_t i) {
        if (cands_[i].merge) cands_[i].merge = false, changed = true;
      };
      for (size_t i = 0; i < cands_.size(); ++i) {
        Candidate& c = cands_[i];
        if (!c.merge) continue;
        bool ok = true;
        std::vector<std::pair<Entity, int>> mine;  // tets claimed, by side
        for (int s = 0; s < 3; ++s) {
          SideQuad& q = c.quads[size_t(s)];
          q.absorbed = false;
          if (q.kind == SideQuad::Fails) ok = false;
          // A shell taking a merged prism's tets: the lower index keeps its prism (the
          // other is taken out below, once this one is sure to stay).
          if (q.kind == SideQuad::Shell && q.donor >= 0 && cands_[size_t(q.donor)].merge && size_t(q.donor) < i)
            ok = false;
          if (q.kind == SideQuad::Pyramid || q.kind == SideQuad::Shell)
            for (Entity t : q.kind == SideQuad::Pyramid ? std::vector<Entity>(q.tets.begin(), q.tets.end()) : q.shell) {
              for (const auto& [u, side] : mine) ok = ok && u != t;
              if (claimed_.count(t)) ok = false;
              mine.emplace_back(t, s);
            }
        }
        if (!ok) {
          unmerge(i);
          continue;
        }
        for (const auto& [t, side] : mine) {
          claimed_.insert(t);
          claimedBy_[t] = {i, side};
        }
        for (int s = 0; s < 3; ++s)
          if (c.quads[size_t(s)].kind == SideQuad::Shell && c.quads[size_t(s)].donor >= 0) {
            unmerge(size_t(c.quads[size_t(s)].donor));
            donated_[size_t(c.quads[size_t(s)].donor)].emplace_back(i, s);
          }
      }
      // The split prisms' plans; where none works, their merged neighbours are taken out.
      for (size_t i = 0; i < cands_.size(); ++i) {
        Candidate& c = cands_[i];
        if (!c.found || c.merge) continue;
        const std::vector<int> sides = mergedSides(i);
        c.plan = sides.empty() ? SplitPlan::Tets : sides.size() == 1 ? SplitPlan::Pyramid : SplitPlan::Centroid;
        const auto taken = donated_.find(i);
        if (!sides.empty() && taken != donated_.end() && planStar(i, sides, taken->second)) {
          c.plan = SplitPlan::Star;
          for (const auto& [o, so] : taken->second) cands_[o].quads[size_t(so)].absorbed = true;
          continue;
        }
        bool ok = true;
        if (c.plan == SplitPlan::Pyramid) {
          const std::array<Entity, 4> quad = quadOf(prisms_[i].first, sides[0]);
          const std::array<Entity, 2> own = ownTetsOn(i, sides[0]);
          const Entity apex = own[0].valid() ? apexOf(own[0], quad) : Entity{};
          ok = apex.valid() && own[1].valid() && apexOf(own[1], quad) == apex && !claimed_.count(own[0]) &&
               !claimed_.count(own[1]) && pyramidOn(quad, apex).has_value();
          if (!ok) {  // the centroid split instead
            c.plan = SplitPlan::Centroid;
            ok = true;
          }
        }
        if (c.plan == SplitPlan::Centroid) {
          bool free = true;
          for (Entity t : c.tets) free = free && !claimed_.count(t);
          c.centre = free ? splitCentre(i, sides) : std::nullopt;
          ok = c.centre.has_value();
        }
        if (!ok) donateTets(i, sides, changed);
      }
    }
  }

  // Split prism i has no positive plan for its merged neighbours on `sides`: each neighbour's
  // quad gets a shell pyramid from i's tets instead, where one is positive and takes no tet
  // an earlier side's shell took; the neighbours without one are taken out.
  void donateTets(size_t i, const std::vector<int>& sides, bool& changed) {
    std::set<Entity> used = claimed_;
    for (int s : sides) {
      const size_t o = size_t(cands_[i].quads[size_t(s)].other);
      cands_[i].quads[size_t(s)].kind = SideQuad::Fails;  // no longer a side for i's plans
      for (int so = 0; so < 3; ++so) {
        SideQuad& q = cands_[o].quads[size_t(so)];
        if (q.kind != SideQuad::Prism || q.other != int(i)) continue;
        SideQuad trial = q;
        trial.kind = SideQuad::Fails;
        shellPyramid(o, quadOf(prisms_[o].first, so), trial, int(i));
        bool free = trial.kind == SideQuad::Shell;
        for (Entity t : trial.shell) free = free && !used.count(t);
        if (free) {
          used.insert(trial.shell.begin(), trial.shell.end());
          q = trial;
        } else {
          cands_[o].merge = false;
        }
        changed = true;
      }
    }
  }

  // The two tets of prism i on its side quad s (one per triangle).
  std::array<Entity, 2> ownTetsOn(size_t i, int s) const {
    const Candidate& c = cands_[i];
    std::array<Entity, 2> own;
    for (int k = 0; k < 2; ++k)
      for (Entity t : m_.up(c.quads[size_t(s)].triangles[size_t(k)]))
        if (std::find(c.tets.begin(), c.tets.end(), t) != c.tets.end()) own[size_t(k)] = t;
    return own;
  }

  // Builds the new cells first (they find the triangles they share with the old), then takes
  // out the old tets and the faces and edges nothing bounds any more.
  void build(HybridStats& stats, std::vector<int>& layerOfPrism) {
    std::vector<Entity> old;
    std::vector<std::pair<std::array<Entity, 4>, EntityId>> quadsOn;  // quads to classify on faces
    auto pyramid = [&](const std::array<Entity, 5>& y, EntityId on) {
      m_.buildEntity(Topo::Pyramid, on, y);
      ++stats.pyramids;
    };
    for (size_t i = 0; i < cands_.size(); ++i) {
      const Candidate& c = cands_[i];
      if (!c.merge) continue;
      const Entity cell = m_.buildEntity(Topo::Prism, c.region, prisms_[i].first);
      if (int(layerOfPrism.size()) <= cell.index) layerOfPrism.resize(size_t(cell.index) + 1, -1);
      layerOfPrism[size_t(cell.index)] = prisms_[i].second;
      ++stats.prisms;
      old.insert(old.end(), c.tets.begin(), c.tets.end());
      for (int s = 0; s < 3; ++s) {
        const SideQuad& q = c.quads[size_t(s)];
        if (q.on.dim == 2) quadsOn.emplace_back(quadOf(prisms_[i].first, s), q.on);
        if (q.kind == SideQuad::Boundary) ++stats.boundaryQuads;
        if (q.kind == SideQuad::Pyramid) {
          pyramid(q.pyramid, m_.classification(q.tets[0]));
          old.insert(old.end(), q.tets.begin(), q.tets.end());
        }
        if (q.kind == SideQuad::Shell && !q.absorbed) {
          const EntityId region = m_.classification(q.shell[0]);
          const Entity v = m_.createVertex(q.centre, region);
          std::array<Entity, 5> y = q.pyramid;
          y[4] = v;
          pyramid(y, region);
          const mesh::EntityList t0 = m_.vertices(q.triangles[0]), t1 = m_.vertices(q.triangles[1]);
          std::vector<Entity> diagonal;
          for (Entity w : t0)
            if (std::find(t1.begin(), t1.end(), w) != t1.end()) diagonal.push_back(w);
          const std::vector<std::array<Entity, 4>> made = shellTets(diagonal, q.shell);
          for (size_t k = 0; k < made.size(); ++k) {
            std::array<Entity, 4> t = made[k];
            for (Entity& w : t)
              if (!w.valid()) w = v;
            setLayer(m_.buildEntity(Topo::Tet, region, t), layerOf(q.shell[k / 2]));
          }
          ++stats.shellPyramids;
          old.insert(old.end(), q.shell.begin(), q.shell.end());
        }
      }
    }
    for (size_t i = 0; i < cands_.size(); ++i) {
      const Candidate& c = cands_[i];
      if (!c.found || c.merge || c.plan == SplitPlan::Tets) continue;
      const std::vector<int> sides = mergedSides(i);
      if (c.plan == SplitPlan::Pyramid) {
        const std::array<Entity, 4> quad = quadOf(prisms_[i].first, sides[0]);
        const std::array<Entity, 2> own = ownTetsOn(i, sides[0]);
        pyramid(*pyramidOn(quad, apexOf(own[0], quad)), c.region);
        old.insert(old.end(), own.begin(), own.end());
        continue;
      }
      if (c.plan == SplitPlan::Star) {
        const Entity v = m_.createVertex(*c.centre, c.region);
        const auto starred = starCells(c.cavity, c.starQuads, *c.centre);
        GALM_CHECK(starred.has_value(), "hybrid: a star that settle() accepted is not positive");
        for (StarCell cell : *starred) {
          for (Entity& w : cell.vertices)
            if (!w.valid()) w = v;
          if (cell.vertices.size() == 5) {
            m_.buildEntity(Topo::Pyramid, c.region, cell.vertices);
            ++stats.pyramids;
          } else {
            setLayer(m_.buildEntity(Topo::Tet, c.region, cell.vertices), layerOf(cell.from));
          }
        }
        stats.shellPyramids += int(c.starQuads.size() - sides.size());
        ++stats.centroidSplits;
        old.insert(old.end(), c.cavity.begin(), c.cavity.end());
        continue;
      }
      const Vec3 centre = *c.centre;
      const std::vector<std::vector<Entity>> cells = *centroidCells(i, sides, centre);
      const Entity v = m_.createVertex(centre, c.region);
      for (std::vector<Entity> cell : cells) {
        for (Entity& w : cell)
          if (!w.valid()) w = v;
        if (cell.size() == 5) {
          m_.buildEntity(Topo::Pyramid, c.region, cell);
          ++stats.pyramids;
        } else {
          setLayer(m_.buildEntity(Topo::Tet, c.region, cell), prisms_[i].second);
        }
      }
      ++stats.centroidSplits;
      old.insert(old.end(), c.tets.begin(), c.tets.end());
    }
    std::set<Entity> faces, edges;
    for (Entity t : old) {
      for (Entity f : m_.downs(t)) faces.insert(f);
      setLayer(t, -1);
      m_.destroy(t);
    }
    for (Entity f : faces) {
      if (!m_.up(f).empty()) continue;
      for (Entity e : m_.downs(f)) edges.insert(e);
      m_.destroy(f);
    }
    for (Entity e : edges)
      if (m_.up(e).empty()) m_.destroy(e);
    for (const auto& [quad, on] : quadsOn) {
      const Entity q = m_.findEntity(Topo::Quad, quad);
      if (q.valid()) m_.reclassify(q, on);
    }
  }

  // Tet t's layer index (-1 for the fill's), and setting it for a tet built here.
  int layerOf(Entity t) const {
    return size_t(t.index) < layerOfTet_->size() ? (*layerOfTet_)[size_t(t.index)] : -1;
  }
  void setLayer(Entity t, int layer) {
    if (layerOfTet_->size() <= size_t(t.index)) layerOfTet_->resize(size_t(t.index) + 1, -1);
    (*layerOfTet_)[size_t(t.index)] = layer;
  }

  mesh::Mesh& m_;
  std::vector<int>* layerOfTet_ = nullptr;
  const std::vector<std::pair<LayerPrism, int>>& prisms_;
  std::vector<int> prismOfTet_;
  std::vector<Candidate> cands_;
  std::set<Entity> claimed_;  // tets taken into pyramids and shells
  std::map<Entity, std::pair<size_t, int>> claimedBy_;  // ... by which prism's which side
  std::map<size_t, std::vector<std::pair<size_t, int>>> donated_;  // split prism: shells taking its tets
};

}  // namespace

HybridStats hybridize(mesh::Mesh& mesh, const std::vector<std::pair<LayerPrism, int>>& prisms,
                      std::vector<int>& layerOfPrism, std::vector<int>& layerOfTet) {
  return Hybridizer(mesh, prisms).run(layerOfPrism, layerOfTet);
}

}  // namespace galm::layers
