#include "mesh/Verify.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "common/Parallel.h"
#include "common/Predicates.h"

namespace galm::mesh {

std::string VerifyReport::summary() const {
  std::string out;
  for (size_t i = 0; i < problems.size(); ++i) {
    if (i) out += '\n';
    out += problems[i];
  }
  return out;
}

namespace {

std::string describe(const Mesh& mesh, Entity e) {
  std::ostringstream s;
  s << nameOf(e.topo) << ' ' << e.index;
  if (e.topo != Topo::Vertex && mesh.alive(e)) {
    s << " (";
    EntityList vs = mesh.vertices(e);
    for (int i = 0; i < vs.size(); ++i) s << (i ? " " : "") << vs[i].index;
    s << ')';
  }
  return s.str();
}

class Collector {
 public:
  Collector(VerifyReport& report, int maxProblems) : report_(report), max_(maxProblems) {}
  void add(const std::string& line) {
    if (!full()) report_.problems.push_back(line);
  }
  bool full() const { return int(report_.problems.size()) >= max_; }

 private:
  VerifyReport& report_;
  int max_;
};

bool sameVertexSet(EntityList a, EntityList b) {
  if (a.size() != b.size()) return false;
  std::sort(a.items.begin(), a.items.begin() + a.count);
  std::sort(b.items.begin(), b.items.begin() + b.count);
  return std::equal(a.begin(), a.end(), b.begin());
}

void checkAdjacency(const Mesh& mesh, Entity e, Collector& out) {
  const EntityList verts = mesh.vertices(e);
  if (e.topo != Topo::Vertex) {
    for (int i = 0; i < verts.size(); ++i) {
      if (!mesh.alive(verts[i]) || verts[i].topo != Topo::Vertex)
        out.add(describe(mesh, e) + ": vertex " + std::to_string(i) + " is not a live vertex");
      for (int j = i + 1; j < verts.size(); ++j)
        if (verts[i] == verts[j]) out.add(describe(mesh, e) + ": repeats a vertex");
    }
    const int nd = downCountOf(e.topo);
    for (int i = 0; i < nd; ++i) {
      Entity d = mesh.down(e, i);
      if (!mesh.alive(d) || d.topo != downTopoOf(e.topo, i)) {
        out.add(describe(mesh, e) + ": down " + std::to_string(i) + " is dead or mistyped");
        continue;
      }
      EntityList expect;
      for (int8_t k : downVerticesOf(e.topo, i)) expect.push(verts[k]);
      if (!sameVertexSet(mesh.vertices(d), expect))
        out.add(describe(mesh, e) + ": down " + std::to_string(i) + " " + describe(mesh, d) +
                " does not match the local vertex table");
      auto up = mesh.up(d);
      if (std::count(up.begin(), up.end(), e) != 1)
        out.add(describe(mesh, e) + ": not listed exactly once upward of its down " +
                describe(mesh, d));
    }
  }
  for (Entity u : mesh.up(e)) {
    if (!mesh.alive(u) || u.dim() != e.dim() + 1) {
      out.add(describe(mesh, e) + ": upward entity is dead or of the wrong dimension");
      continue;
    }
    EntityList ds = mesh.downs(u);
    if (std::find(ds.begin(), ds.end(), e) == ds.end())
      out.add(describe(mesh, e) + ": upward " + describe(mesh, u) + " does not have it down");
  }
}

// An entity of the same topology and vertex set with a smaller index, found where such a
// twin must be listed once adjacency holds (checked before): an edge's twin is upward of
// its first vertex, a face's or region's upward of its first down entity (a twin of a face
// over different edges has a twin edge, reported itself). No global sort: no memory per
// entity, and the work is local.
Entity duplicateOf(const Mesh& mesh, Entity e) {
  const Entity below = mesh.down(e, 0);
  if (!mesh.alive(below)) return {};
  const UpRange candidates = mesh.up(below);
  const EntityList verts = mesh.vertices(e);
  Entity first;
  for (Entity c : candidates) {
    if (c.topo != e.topo || c.index >= e.index || !mesh.alive(c)) continue;
    if (sameVertexSet(mesh.vertices(c), verts) && (!first.valid() || c.index < first.index)) first = c;
  }
  return first;
}

void checkClassification(const Mesh& mesh, Entity e, Collector& out) {
  const EntityId on = mesh.classification(e);
  if (!on.valid()) {
    out.add(describe(mesh, e) + ": not classified");
    return;
  }
  if (on.dim < e.dim()) {
    out.add(describe(mesh, e) + ": classified on " + toString(on) + " of lower dimension");
    return;
  }
  if (e.topo == Topo::Vertex) return;
  for (Entity d : mesh.downs(e)) {
    if (!mesh.alive(d)) continue;
    const EntityId dOn = mesh.classification(d);
    if (dOn.dim > on.dim || (dOn.dim == on.dim && dOn != on))
      out.add(describe(mesh, d) + " on " + toString(dOn) + " bounds " + describe(mesh, e) +
              " on " + toString(on) + " (misclassified)");
  }
}

// +1 if region r lists face f (one of its faces) in f's own vertex direction in its
// outward local face order (Topology.h), -1 if the other way.
int sideOf(const Mesh& mesh, Entity f, Entity r) {
  const EntityList rv = mesh.vertices(r), fv = mesh.vertices(f);
  const EntityList downs = mesh.downs(r);
  for (int i = 0; i < downs.size(); ++i) {
    if (downs[i] != f) continue;
    const std::span<const int8_t> local = downVerticesOf(r.topo, i);
    const int n = int(local.size());
    int at = 0;
    while (at < n && fv[at] != rv[local[0]]) ++at;
    return fv[(at + 1) % n] == rv[local[1]] ? 1 : -1;
  }
  return 0;
}

void checkCompatibility(const Mesh& mesh, Entity e, bool volumeMesh, Collector& out) {
  const EntityId on = mesh.classification(e);
  const auto up = mesh.up(e);
  if (e.dim() == 2) {
    if (up.size() > 2)
      out.add(describe(mesh, e) + ": " + std::to_string(up.size()) + " regions (at most 2)");
    else if (on.dim == 3 && up.size() != 2)
      out.add(describe(mesh, e) + " inside " + toString(on) + ": " +
              std::to_string(up.size()) + " regions (must be 2)");
    // The two regions of a face lie on its two sides: their outward orders run it opposite
    // ways. Both the same way means they overlap there (each is positive on its own).
    if (up.size() == 2 && sideOf(mesh, e, up[0]) + sideOf(mesh, e, up[1]) != 0)
      out.add(describe(mesh, e) + ": its two regions are on the same side of it (they overlap)");
  } else if (e.dim() == 1) {
    if (on.dim == 2) {
      int n = 0;
      for (Entity f : up)
        if (mesh.classification(f) == on) ++n;
      if (n != 2)
        out.add(describe(mesh, e) + " on " + toString(on) + ": " + std::to_string(n) +
                " faces on that model face (must be 2)");
    } else if (on.dim == 3 && volumeMesh) {
      std::vector<Entity> regions;
      for (Entity f : up)
        for (Entity r : mesh.up(f)) regions.push_back(r);
      std::sort(regions.begin(), regions.end());
      regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
      if (regions.size() != up.size())
        out.add(describe(mesh, e) + " inside " + toString(on) + ": " +
                std::to_string(up.size()) + " faces but " + std::to_string(regions.size()) +
                " regions (not a closed ring)");
    }
  }
}

// Corner tets whose positivity defines a valid prism or pyramid (each vertex with its three
// neighbours for the prism; both diagonal splits of the base for the pyramid).
constexpr int8_t kPrismCorners[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5},
                                        {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
constexpr int8_t kPyramidCorners[4][4] = {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};

bool positive(const Mesh& mesh, const EntityList& v, const int8_t* c) {
  return orient3d(mesh.point(v[c[0]]), mesh.point(v[c[1]]), mesh.point(v[c[2]]),
                  mesh.point(v[c[3]])) > 0.0;
}

void checkGeometry(const Mesh& mesh, Entity e, Collector& out) {
  const EntityList v = mesh.vertices(e);
  bool ok = true;
  if (e.topo == Topo::Tet) {
    static constexpr int8_t kTet[4] = {0, 1, 2, 3};
    ok = positive(mesh, v, kTet);
  } else if (e.topo == Topo::Prism) {
    for (auto& c : kPrismCorners) ok = ok && positive(mesh, v, c);
  } else if (e.topo == Topo::Pyramid) {
    for (auto& c : kPyramidCorners) ok = ok && positive(mesh, v, c);
  }
  if (!ok) out.add(describe(mesh, e) + ": non-positive volume (inverted or flat)");
}

// Entities per parallel chunk of the checks.
constexpr size_t kVerifyChunk = 16384;

}  // namespace

VerifyReport verify(const Mesh& mesh, const VerifyOptions& options) {
  VerifyReport report;
  const bool volumeMesh = mesh.countDim(3) > 0;
  // Each chunk of indices collects its own problems; joined in chunk order and cut at the
  // limit they are the first problems in index order, whatever the thread count.
  for (int t = 0; t < kTopoCount && int(report.problems.size()) < options.maxProblems; ++t) {
    const Topo topo = Topo(t);
    const size_t n = size_t(mesh.capacity(topo));
    std::vector<VerifyReport> chunks((n + kVerifyChunk - 1) / kVerifyChunk);
    parallelChunks(n, kVerifyChunk, [&](size_t begin, size_t end) {
      VerifyReport& mine = chunks[begin / kVerifyChunk];
      Collector out(mine, options.maxProblems);
      for (size_t i = begin; i < end && !out.full(); ++i) {
        const Entity e{topo, int32_t(i)};
        if (!mesh.alive(e)) continue;
        checkAdjacency(mesh, e, out);
        checkClassification(mesh, e, out);
        checkCompatibility(mesh, e, volumeMesh, out);
        if (options.checkGeometry && e.dim() == 3) checkGeometry(mesh, e, out);
        if (e.topo != Topo::Vertex)
          if (const Entity twin = duplicateOf(mesh, e); twin.valid())
            out.add(describe(mesh, e) + ": same vertices as " + describe(mesh, twin));
      }
    });
    for (VerifyReport& c : chunks)
      for (std::string& p : c.problems)
        if (int(report.problems.size()) < options.maxProblems) report.problems.push_back(std::move(p));
  }
  return report;
}

}  // namespace galm::mesh
