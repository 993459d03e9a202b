#include "layers/HybridCells.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "common/Predicates.h"
#include "layers/PrismTemplates.h"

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

// What one side quad of a prism faces.
struct SideQuad {
  enum Kind { Fails, Boundary, Prism, Pyramid } kind = Fails;
  std::array<Entity, 2> triangles;  // the quad's two triangles in the tet mesh
  EntityId on;                      // their classification (a model face for a boundary quad)
  int other = -1;                   // Prism: the prism across
  std::array<Entity, 2> tets;       // Pyramid: the two tets across
  std::array<Entity, 5> pyramid;    // Pyramid: base (apex on its positive side), apex
};

// How a prism that stays split meets its merged neighbours.
enum class SplitPlan {
  Tets,      // no merged neighbour: its three tets stay
  Pyramid,   // one: the two tets on that quad become a pyramid, the third stays
  Centroid,  // two or three: a vertex at its centroid, a pyramid on each merged neighbour's
             // quad and tets on its other triangles
};

struct Candidate {
  std::array<Entity, 3> tets;
  std::array<SideQuad, 3> quads;
  EntityId region;
  bool found = false;  // its three tets are in the mesh
  bool valid = false;  // all six decompositions positive
  bool merge = false;
  SplitPlan plan = SplitPlan::Tets;
};

// The tet of `up` that is not in `own`, or an invalid handle.
Entity across(std::span<const Entity> up, const std::array<Entity, 3>& own) {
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

  HybridStats run(std::vector<int>& layerOfPrism) {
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
      std::set<Entity> found;
      bool alive = true;
      for (Entity v : p) alive = alive && v.valid() && m_.alive(v);
      if (alive)
        for (int k = 0; k < 3; ++k)
          for (Entity t : m_.computeAdjacent(p[size_t(k)], 3)) {
            if (t.topo != Topo::Tet) continue;
            bool inside = true;
            for (Entity w : m_.vertices(t)) inside = inside && std::find(p.begin(), p.end(), w) != p.end();
            if (inside) found.insert(t);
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
        if (p1 == p2 && p1 != int(i)) q.kind = SideQuad::Prism, q.other = p1;
        continue;
      }
      // Two tets of the fill (or of a transition): a pyramid if they share the apex.
      const Entity apex = apexOf(o1, quad);
      if (!apex.valid() || apexOf(o2, quad) != apex) continue;
      if (std::optional<std::array<Entity, 5>> y = pyramidOn(quad, apex)) {
        q.kind = SideQuad::Pyramid;
        q.tets = {o1, o2};
        q.pyramid = *y;
      }
    }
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

  Vec3 centroid(size_t i) const {
    Vec3 c = Vec3::Zero();
    for (Entity v : prisms_[i].first) c += m_.point(v);
    return c / 6.0;
  }

  // Round after round: a prism facing a split prism that cannot give it a quad (a pyramid
  // from two of its tets, or its centroid split), or whose pyramid's tets an earlier prism
  // took, or a prism across one of its quads that stays split with tets there, is taken out.
  void settle() {
    for (bool changed = true; changed;) {
      changed = false;
      claimed_.clear();
      auto unmerge = [&](size_t i) {
        if (cands_[i].merge) cands_[i].merge = false, changed = true;
      };
      for (size_t i = 0; i < cands_.size(); ++i) {
        Candidate& c = cands_[i];
        if (!c.merge) continue;
        bool ok = true;
        std::vector<Entity> mine;
        for (const SideQuad& q : c.quads) {
          if (q.kind == SideQuad::Fails) ok = false;
          if (q.kind == SideQuad::Pyramid)
            for (Entity t : q.tets) {
              if (claimed_.count(t) || std::count(mine.begin(), mine.end(), t)) ok = false;
              mine.push_back(t);
            }
        }
        if (!ok) {
          unmerge(i);
          continue;
        }
        for (Entity t : mine) claimed_.insert(t);
      }
      // The split prisms' plans; where none works, their merged neighbours are taken out.
      for (size_t i = 0; i < cands_.size(); ++i) {
        Candidate& c = cands_[i];
        if (!c.found || c.merge) continue;
        const std::vector<int> sides = mergedSides(i);
        c.plan = sides.empty() ? SplitPlan::Tets : sides.size() == 1 ? SplitPlan::Pyramid : SplitPlan::Centroid;
        bool ok = true;
        if (c.plan == SplitPlan::Pyramid) {
          const std::array<Entity, 4> quad = quadOf(prisms_[i].first, sides[0]);
          const std::array<Entity, 2> own = ownTetsOn(i, sides[0]);
          const Entity apex = own[0].valid() ? apexOf(own[0], quad) : Entity{};
          ok = apex.valid() && own[1].valid() && apexOf(own[1], quad) == apex && pyramidOn(quad, apex).has_value();
          if (!ok) {  // the centroid split instead
            c.plan = SplitPlan::Centroid;
            ok = true;
          }
        }
        if (c.plan == SplitPlan::Centroid) ok = centroidCells(i, sides, centroid(i)).has_value();
        if (!ok)
          for (int s : sides) unmerge(size_t(c.quads[size_t(s)].other));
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
      const Vec3 centre = centroid(i);
      const std::vector<std::vector<Entity>> cells = *centroidCells(i, sides, centre);
      const Entity v = m_.createVertex(centre, c.region);
      for (std::vector<Entity> cell : cells) {
        for (Entity& w : cell)
          if (!w.valid()) w = v;
        if (cell.size() == 5) {
          m_.buildEntity(Topo::Pyramid, c.region, cell);
          ++stats.pyramids;
        } else {
          m_.buildEntity(Topo::Tet, c.region, cell);
        }
      }
      ++stats.centroidSplits;
      old.insert(old.end(), c.tets.begin(), c.tets.end());
    }
    std::set<Entity> faces, edges;
    for (Entity t : old) {
      for (Entity f : m_.downs(t)) faces.insert(f);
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

  mesh::Mesh& m_;
  const std::vector<std::pair<LayerPrism, int>>& prisms_;
  std::vector<int> prismOfTet_;
  std::vector<Candidate> cands_;
  std::set<Entity> claimed_;  // tets taken into pyramids
};

}  // namespace

HybridStats hybridize(mesh::Mesh& mesh, const std::vector<std::pair<LayerPrism, int>>& prisms,
                      std::vector<int>& layerOfPrism) {
  return Hybridizer(mesh, prisms).run(layerOfPrism);
}

}  // namespace galm::layers
