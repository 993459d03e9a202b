#include "mesh/Mesh.h"

#include <algorithm>
#include <limits>
#include <string>

#include "common/Check.h"
#include "common/Memory.h"

namespace galm::mesh {

namespace {

bool containsAll(std::span<const Entity> set, const EntityList& verts) {
  for (Entity v : verts)
    if (std::find(set.begin(), set.end(), v) == set.end()) return false;
  return true;
}

// Same vertex set, given that both lists have distinct entries.
bool sameSet(std::span<const Entity> set, const EntityList& verts) {
  return int(set.size()) == verts.size() && containsAll(set, verts);
}

}  // namespace

Mesh::Mesh() = default;

Mesh::Mesh(const Mesh& o) : stores_(o.stores_), points_(o.points_), params_(o.params_) {
  // The stores' copies share o's blocks until each list takes its own.
  for (Store& s : stores_)
    for (UpList& list : s.up) list.adopt(upPool_);
}

Mesh& Mesh::operator=(const Mesh& o) {
  if (this != &o) *this = Mesh(o);
  return *this;
}

int32_t Mesh::allocate(Topo t) {
  Store& s = store(t);
  int32_t index;
  if (!s.freeList.empty()) {
    index = s.freeList.back();
    s.freeList.pop_back();
  } else {
    index = int32_t(s.alive.size());
    GALM_CHECK(index < (int32_t(1) << kPackedIndexBits), "a mesh beyond 2^29 entities of one topology");
    s.down.resize(s.down.size() + downCountOf(t), -1);
    s.verts.resize(s.verts.size() + (t == Topo::Vertex ? 0 : vertexCountOf(t)), -1);
    s.on.push_back(packOn(EntityId{}));
    s.up.emplace_back();
    s.alive.push_back(0);
    if (t == Topo::Vertex) {
      points_.emplace_back(Vec3::Zero());
      params_.emplace_back(Vec2::Zero());
    }
  }
  s.alive[index] = 1;
  ++s.live;
  return index;
}

std::vector<int32_t> Mesh::allocateMany(Topo t, size_t k) {
  Store& s = store(t);
  std::vector<int32_t> out;
  out.reserve(k);
  while (out.size() < k && !s.freeList.empty()) {
    out.push_back(s.freeList.back());
    s.freeList.pop_back();
  }
  const size_t fresh = k - out.size(), first = s.alive.size();
  GALM_CHECK(first + fresh <= (size_t(1) << kPackedIndexBits), "a mesh beyond 2^29 entities of one topology");
  s.down.resize(s.down.size() + fresh * size_t(downCountOf(t)), -1);
  s.verts.resize(s.verts.size() + (t == Topo::Vertex ? 0 : fresh * size_t(vertexCountOf(t))), -1);
  s.on.resize(s.on.size() + fresh, packOn(EntityId{}));
  s.up.resize(s.up.size() + fresh);
  s.alive.resize(s.alive.size() + fresh, 0);
  if (t == Topo::Vertex) {
    points_.resize(points_.size() + fresh, Vec3::Zero());
    params_.resize(params_.size() + fresh, Vec2::Zero());
  }
  for (size_t i = 0; i < fresh; ++i) out.push_back(int32_t(first + i));
  for (const int32_t i : out) s.alive[size_t(i)] = 1;
  s.live += int(k);
  return out;
}

void Mesh::reserve(Topo t, size_t extra, size_t room) {
  Store& s = store(t);
  const size_t need = s.alive.size() + (extra > s.freeList.size() ? extra - s.freeList.size() : 0);
  if (need <= s.alive.capacity()) return;
  const size_t want = need + room;
  // What the stores hold is copied into pages faulted in on all threads first.
  reservePrefaulted(s.down, want * size_t(downCountOf(t)));
  if (t != Topo::Vertex) reservePrefaulted(s.verts, want * size_t(vertexCountOf(t)));
  reservePrefaulted(s.on, want);
  reservePrefaulted(s.up, want);
  reservePrefaulted(s.alive, want);
}

void Mesh::prefaultGrowth(Topo t, size_t extra) {
  Store& s = store(t);
  // The part of each array's reserved room the next `extra` entities will take.
  auto grow = [extra](auto& v, size_t perEntity) {
    const size_t want = std::min(v.capacity(), v.size() + extra * perEntity);
    if (want > v.size()) prefault(v.data() + v.size(), (want - v.size()) * sizeof(*v.data()));
  };
  grow(s.down, size_t(downCountOf(t)));
  if (t != Topo::Vertex) grow(s.verts, size_t(vertexCountOf(t)));
  grow(s.on, 1);
  grow(s.up, 1);
  grow(s.alive, 1);
}

void Mesh::linkUp(Entity e) {
  const int n = downCountOf(e.topo);
  for (int i = 0; i < n; ++i) {
    Entity d = down(e, i);
    store(d.topo).up[d.index].push_back(packEntity(e), upPool_);
  }
}

Entity Mesh::createVertex(const Vec3& x, EntityId on, const Vec2& param) {
  GALM_CHECK(on.valid(), "a vertex must be classified");
  Entity v{Topo::Vertex, allocate(Topo::Vertex)};
  store(Topo::Vertex).on[v.index] = packOn(on);
  points_[v.index] = x;
  params_[v.index] = param;
  return v;
}

namespace {

// Vertex order of a face from its edges chained: the first edge gives the direction.
bool faceVerticesFromEdges(const Mesh& mesh, std::span<const Entity> edges, Entity* out) {
  const int n = int(edges.size());
  out[0] = mesh.down(edges[0], 0);
  out[1] = mesh.down(edges[0], 1);
  for (int i = 1; i < n; ++i) {
    Entity a = mesh.down(edges[i], 0), b = mesh.down(edges[i], 1);
    Entity next;
    if (a == out[i])
      next = b;
    else if (b == out[i])
      next = a;
    else
      return false;
    if (i + 1 < n)
      out[i + 1] = next;
    else if (next != out[0])
      return false;
  }
  return true;
}

// One attempt at the vertex order of a region from its faces: face 0's stored cycle, read
// from position `rot` in direction `dir`, is taken as the local cycle of Topology.h; every
// other face is then aligned on a pair of already-known consecutive vertices, in either
// direction since a shared face is stored with the orientation of whichever element made it.
bool alignRegionVertices(const Mesh& mesh, Topo t, std::span<const Entity> faces, int rot,
                         int dir, Entity* out) {
  const int nv = vertexCountOf(t), nf = downCountOf(t);
  for (int i = 0; i < nv; ++i) out[i] = Entity{};
  {
    auto local = downVerticesOf(t, 0);
    const int m = int(local.size());
    EntityList fv = mesh.vertices(faces[0]);
    for (int j = 0; j < m; ++j) out[local[j]] = fv[((rot + dir * j) % m + m) % m];
  }
  std::array<bool, 8> done{};
  done[0] = true;
  for (int pass = 0; pass < nf; ++pass) {
    bool progress = false;
    for (int f = 1; f < nf; ++f) {
      if (done[f]) continue;
      auto local = downVerticesOf(t, f);
      const int m = int(local.size());
      EntityList fv = mesh.vertices(faces[f]);
      int j = -1;
      for (int k = 0; k < m && j < 0; ++k)
        if (out[local[k]].valid() && out[local[(k + 1) % m]].valid()) j = k;
      if (j < 0) continue;
      Entity a = out[local[j]], b = out[local[(j + 1) % m]];
      int q = -1;
      for (int k = 0; k < m; ++k)
        if (fv[k] == a) q = k;
      if (q < 0) return false;
      int fdir;
      if (fv[(q + 1) % m] == b)
        fdir = 1;
      else if (fv[(q + m - 1) % m] == b)
        fdir = -1;
      else
        return false;
      for (int k = 0; k < m; ++k) {
        Entity v = fv[((q + fdir * k) % m + m) % m];
        Entity& slot = out[local[(j + k) % m]];
        if (!slot.valid())
          slot = v;
        else if (slot != v)
          return false;
      }
      done[f] = true;
      progress = true;
    }
    if (!progress) break;
  }
  for (int f = 0; f < nf; ++f)
    if (!done[f]) return false;
  for (int i = 0; i < nv; ++i)
    if (!out[i].valid()) return false;
  return true;
}

// The faces' slots fix the vertex order (each local vertex is where its faces meet), so the
// readings of face 0 are tried, its stored one first, until one fits every face.
bool regionVerticesFromFaces(const Mesh& mesh, Topo t, std::span<const Entity> faces,
                             Entity* out) {
  const int m = int(downVerticesOf(t, 0).size());
  for (int dir : {1, -1})
    for (int rot = 0; rot < m; ++rot)
      if (alignRegionVertices(mesh, t, faces, rot, dir, out)) return true;
  return false;
}

}  // namespace

Entity Mesh::createEntity(Topo t, EntityId on, std::span<const Entity> down) {
  const int d = dimOf(t);
  GALM_CHECK(d >= 1, "createEntity needs a topology of dimension >= 1");
  GALM_CHECK(on.valid() && on.dim >= d,
             std::string("a ") + nameOf(t) + " must be classified on dimension >= its own");
  GALM_CHECK(int(down.size()) == downCountOf(t),
             std::string("wrong number of down entities for a ") + nameOf(t));
  for (int i = 0; i < int(down.size()); ++i)
    GALM_CHECK(alive(down[i]) && down[i].topo == downTopoOf(t, i),
               std::string("down entity ") + std::to_string(i) + " of a " + nameOf(t) +
                   " is dead or of the wrong topology");
  std::array<Entity, 8> verts{};
  const int nv = vertexCountOf(t);
  bool fits;
  if (d == 1) {
    verts[0] = down[0];
    verts[1] = down[1];
    fits = true;
  } else if (d == 2) {
    fits = faceVerticesFromEdges(*this, down, verts.data());
  } else {
    fits = regionVerticesFromFaces(*this, t, down, verts.data());
  }
  GALM_CHECK(fits, std::string("the down entities of a ") + nameOf(t) + " do not fit together");
  for (int i = 0; i < nv; ++i)
    for (int j = i + 1; j < nv; ++j)
      GALM_CHECK(verts[i] != verts[j], std::string("a ") + nameOf(t) + " repeats a vertex");
  GALM_CHECK(!findEntity(t, std::span<const Entity>(verts.data(), nv)).valid(),
             std::string("a ") + nameOf(t) + " with these vertices already exists");
  Entity e{t, allocate(t)};
  Store& s = store(t);
  s.on[e.index] = packOn(on);
  for (int i = 0; i < int(down.size()); ++i) s.down[size_t(e.index) * down.size() + i] = down[i].index;
  for (int i = 0; i < nv; ++i) s.verts[size_t(e.index) * nv + i] = verts[i].index;
  linkUp(e);
  return e;
}

Entity Mesh::buildEntity(Topo t, EntityId on, std::span<const Entity> vertices) {
  const int d = dimOf(t);
  GALM_CHECK(d >= 1, "buildEntity needs a topology of dimension >= 1");
  GALM_CHECK(int(vertices.size()) == vertexCountOf(t),
             std::string("wrong number of vertices for a ") + nameOf(t));
  for (Entity v : vertices)
    GALM_CHECK(v.topo == Topo::Vertex && alive(v), "buildEntity needs live vertices");
  return buildChecked(t, on, vertices);
}

Entity Mesh::buildChecked(Topo t, EntityId on, std::span<const Entity> vertices) {
  const int d = dimOf(t);
  std::array<Entity, 8> down{};
  const int nd = downCountOf(t);
  // An entity with a down entity made just now cannot exist yet: no search for it then.
  bool madeDown = false;
  if (d > 1) {
    for (int i = 0; i < nd; ++i) {
      auto local = downVerticesOf(t, i);
      std::array<Entity, 4> sub{};
      for (size_t j = 0; j < local.size(); ++j) sub[j] = vertices[local[j]];
      std::span<const Entity> subSpan(sub.data(), local.size());
      Topo st = downTopoOf(t, i);
      Entity found = findEntity(st, subSpan);
      if (!found.valid()) found = buildChecked(st, on, subSpan), madeDown = true;
      down[i] = found;
    }
  } else {
    down[0] = vertices[0];
    down[1] = vertices[1];
  }
  // The caller's vertex order is canonical; createEntity would re-derive it from the first
  // down entity, whose stored direction may be the other one when it was found.
  const int nv = vertexCountOf(t);
  GALM_CHECK(on.valid() && on.dim >= d,
             std::string("a ") + nameOf(t) + " must be classified on dimension >= its own");
  for (int i = 0; i < nv; ++i)
    for (int j = i + 1; j < nv; ++j)
      GALM_CHECK(vertices[i] != vertices[j], std::string("a ") + nameOf(t) + " repeats a vertex");
  // Every down entity found: a twin would be upward of the first one.
  if (!madeDown)
    for (Entity u : up(down[0]))
      GALM_CHECK(u.topo != t || !sameSet(vertices, this->vertices(u)),
                 std::string("a ") + nameOf(t) + " with these vertices already exists");
  Entity e{t, allocate(t)};
  Store& s = store(t);
  s.on[e.index] = packOn(on);
  for (int i = 0; i < nd; ++i) s.down[size_t(e.index) * nd + i] = down[i].index;
  for (int i = 0; i < nv; ++i) s.verts[size_t(e.index) * nv + i] = vertices[i].index;
  linkUp(e);
  return e;
}

void Mesh::destroy(Entity e) {
  GALM_CHECK(alive(e), "destroy of a dead entity");
  Store& s = store(e.topo);
  GALM_CHECK(s.up[e.index].empty(),
             std::string("destroy of a ") + nameOf(e.topo) + " that still has upward adjacency");
  const int nd = downCountOf(e.topo);
  for (int i = 0; i < nd; ++i) {
    Entity d = down(e, i);
    GALM_CHECK(store(d.topo).up[d.index].erase(packEntity(e)), "upward adjacency out of sync");
  }
  s.alive[e.index] = 0;
  s.on[e.index] = packOn(EntityId{});
  std::fill_n(s.down.begin() + size_t(e.index) * nd, nd, -1);
  if (e.topo != Topo::Vertex) {
    const int nv = vertexCountOf(e.topo);
    std::fill_n(s.verts.begin() + size_t(e.index) * nv, nv, -1);
  }
  s.up[e.index].release(upPool_);
  s.freeList.push_back(e.index);
  --s.live;
}

int Mesh::countDim(int dim) const {
  int n = 0;
  for (int t = 0; t < kTopoCount; ++t)
    if (dimOf(Topo(t)) == dim) n += stores_[t].live;
  return n;
}

std::vector<Entity> Mesh::entities(int dim) const {
  std::vector<Entity> out;
  out.reserve(countDim(dim));
  for (int t = 0; t < kTopoCount; ++t) {
    if (dimOf(Topo(t)) != dim) continue;
    const Store& s = stores_[t];
    for (int32_t i = 0; i < int32_t(s.alive.size()); ++i)
      if (s.alive[i]) out.push_back(Entity{Topo(t), i});
  }
  return out;
}

EntityList Mesh::downs(Entity e) const {
  EntityList out;
  const int nd = downCountOf(e.topo);
  for (int i = 0; i < nd; ++i) out.push(down(e, i));
  return out;
}

void Mesh::setPoint(Entity vertex, const Vec3& x, const Vec2& param) {
  GALM_DEBUG_CHECK(vertex.topo == Topo::Vertex && alive(vertex), "setPoint on a non-vertex");
  points_[vertex.index] = x;
  params_[vertex.index] = param;
}

void Mesh::reclassify(Entity e, EntityId on) {
  GALM_CHECK(alive(e) && on.valid(), "reclassify needs a live entity and a model entity");
  store(e.topo).on[e.index] = packOn(on);
}

Entity Mesh::findEdge(Entity a, Entity b) const {
  if (!alive(a) || !alive(b)) return Entity{};
  // The edge is upward of both: walk the shorter list.
  if (up(b).size() < up(a).size()) std::swap(a, b);
  for (Entity e : up(a)) {
    const int32_t* v = store(Topo::Edge).verts.data() + size_t(e.index) * 2;
    if ((v[0] == a.index && v[1] == b.index) || (v[0] == b.index && v[1] == a.index)) return e;
  }
  return Entity{};
}

Entity Mesh::findEntity(Topo t, std::span<const Entity> verts) const {
  const int d = dimOf(t);
  if (int(verts.size()) != vertexCountOf(t)) return Entity{};
  for (Entity v : verts)
    if (v.topo != Topo::Vertex || !alive(v)) return Entity{};
  if (d == 0) return verts[0];
  if (d == 1) return findEdge(verts[0], verts[1]);
  // The entity has an edge from the first vertex to one of the others; its faces (and, for a
  // region, its faces' regions) are upward of that edge. With the vertices of a triangle or
  // a tet, any two are an edge of it: the first pair decides.
  const bool simplex = t == Topo::Triangle || t == Topo::Tet;
  for (size_t k = 1; k < verts.size(); ++k) {
    const Entity e = findEdge(verts[0], verts[k]);
    if (!e.valid()) {
      if (simplex) return Entity{};
      continue;
    }
    for (Entity f : up(e)) {
      if (d == 2) {
        if (f.topo == t && sameSet(verts, vertices(f))) return f;
        continue;
      }
      if (!containsAll(verts, vertices(f))) continue;
      for (Entity r : up(f))
        if (r.topo == t && sameSet(verts, vertices(r))) return r;
    }
    if (simplex) return Entity{};
  }
  return Entity{};
}

std::vector<Entity> Mesh::computeAdjacent(Entity e, int dim) const {
  std::vector<Entity> cur{e};
  const int ed = e.dim();
  if (dim == ed) return cur;
  if (dim < ed && dim == 0) {
    EntityList vs = vertices(e);
    cur.assign(vs.begin(), vs.end());
  } else {
    for (int level = ed; level != dim; level += (dim > ed ? 1 : -1)) {
      std::vector<Entity> next;
      for (Entity x : cur) {
        if (dim > ed) {
          auto u = up(x);
          next.insert(next.end(), u.begin(), u.end());
        } else {
          EntityList ds = downs(x);
          next.insert(next.end(), ds.begin(), ds.end());
        }
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      cur.swap(next);
    }
  }
  std::sort(cur.begin(), cur.end());
  cur.erase(std::unique(cur.begin(), cur.end()), cur.end());
  return cur;
}

double Mesh::computeDiagonal() const {
  const Store& s = store(Topo::Vertex);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = -lo;
  bool any = false;
  for (size_t i = 0; i < s.alive.size(); ++i) {
    if (!s.alive[i]) continue;
    lo = lo.cwiseMin(points_[i]);
    hi = hi.cwiseMax(points_[i]);
    any = true;
  }
  return any ? (hi - lo).norm() : 0.0;
}

}  // namespace galm::mesh
