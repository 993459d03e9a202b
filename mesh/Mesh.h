#pragma once
/// \file Mesh.h
/// The topology-based mesh database (thesis 3.2.2): vertices, edges, faces and regions with
/// ordered one-level downward adjacency, upward adjacency, classification on exactly one
/// model entity (Def. 3.6), and parametric coordinates for vertices on model edges and
/// faces. Handles are small values with 0-based indices; deleted slots are reused in a
/// deterministic (LIFO) order. The local modifications of Appendix A live in Modify.h.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

#include "common/Check.h"
#include "common/EntityId.h"
#include "common/Vec.h"
#include "mesh/Topology.h"
#include "mesh/UpList.h"

namespace galm::mesh {

/// A mesh entity handle: its topology and its 0-based index among entities of that topology.
struct Entity {
  Topo topo = Topo::Vertex;  ///< shape
  int32_t index = -1;        ///< 0-based index within the topology; -1 for "none"

  /// True for a real handle (not the default "none").
  bool valid() const { return index >= 0; }
  /// Dimension of the entity.
  int dim() const { return dimOf(topo); }
  auto operator<=>(const Entity&) const = default;
};

/// An entity handle in 4 bytes, as the upward lists keep it: the topology in the top three
/// bits, the index in the 29 below (a mesh of half a billion entities per topology).
inline constexpr int kPackedIndexBits = 29;
/// Packs a live handle (index below 2^29; Mesh::allocate checks it).
inline uint32_t packEntity(Entity e) { return (uint32_t(e.topo) << kPackedIndexBits) | uint32_t(e.index); }
/// Unpacks what packEntity made.
inline Entity unpackEntity(uint32_t h) {
  return Entity{Topo(h >> kPackedIndexBits), int32_t(h & ((uint32_t(1) << kPackedIndexBits) - 1))};
}

/// The upward adjacency of an entity as a read-only range of handles (unpacked on the fly).
class UpRange {
 public:
  /// A random-access iterator yielding handles by value.
  class iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = Entity;
    using difference_type = std::ptrdiff_t;
    using reference = Entity;
    using pointer = void;
    iterator() = default;
    /// An iterator at a packed handle.
    explicit iterator(const uint32_t* p) : p_(p) {}
    Entity operator*() const { return unpackEntity(*p_); }
    Entity operator[](difference_type i) const { return unpackEntity(p_[i]); }
    iterator& operator++() { return ++p_, *this; }
    iterator operator++(int) { return iterator(p_++); }
    iterator& operator--() { return --p_, *this; }
    iterator operator--(int) { return iterator(p_--); }
    iterator& operator+=(difference_type n) { return p_ += n, *this; }
    iterator& operator-=(difference_type n) { return p_ -= n, *this; }
    friend iterator operator+(iterator a, difference_type n) { return iterator(a.p_ + n); }
    friend iterator operator+(difference_type n, iterator a) { return iterator(a.p_ + n); }
    friend iterator operator-(iterator a, difference_type n) { return iterator(a.p_ - n); }
    friend difference_type operator-(iterator a, iterator b) { return a.p_ - b.p_; }
    auto operator<=>(const iterator&) const = default;

   private:
    const uint32_t* p_ = nullptr;
  };
  UpRange() = default;
  /// The range over a list's handles.
  explicit UpRange(const UpList& list) : data_(list.data()), size_(list.size()) {}
  iterator begin() const { return iterator(data_); }
  iterator end() const { return iterator(data_ + size_); }
  /// Number of handles.
  size_t size() const { return size_; }
  /// True without handles.
  bool empty() const { return size_ == 0; }
  /// The i-th handle.
  Entity operator[](size_t i) const { return unpackEntity(data_[i]); }

 private:
  const uint32_t* data_ = nullptr;
  size_t size_ = 0;
};

/// A short fixed-capacity list of handles (no allocation): vertices or down entities.
struct EntityList {
  std::array<Entity, 9> items{};  ///< the handles; only the first `count` are meaningful
  int count = 0;                  ///< number of handles
  /// Appends a handle.
  void push(Entity e) { items[count++] = e; }
  /// The i-th handle.
  Entity operator[](int i) const { return items[i]; }
  const Entity* begin() const { return items.data(); }
  const Entity* end() const { return items.data() + count; }
  /// Number of handles.
  int size() const { return count; }
};

/// The mesh database.
class Mesh {
 public:
  Mesh();
  /// A copy with its own upward lists (their blocks in its own pool).
  Mesh(const Mesh& o);
  /// Becomes a copy of o (see the copy constructor).
  Mesh& operator=(const Mesh& o);
  /// Takes o's entities and pool; o is left for destruction or assignment.
  Mesh(Mesh&& o) noexcept = default;
  /// Takes o's entities and pool, freeing this mesh's.
  Mesh& operator=(Mesh&& o) noexcept = default;

  // ---- creation and deletion (creation requires classification) --------------------
  /// Creates a vertex at x classified on `on`, with parametric coordinates `param` on it
  /// (u on a model edge, (u, v) on a model face, ignored on vertices and regions).
  Entity createVertex(const Vec3& x, EntityId on, const Vec2& param = Vec2::Zero());
  /// Creates an entity of topology t (dim >= 1) from its one-level-down entities, given in
  /// the canonical local order of Topology.h, consistently oriented. Its vertex order is
  /// derived from `down` (faces: the first edge's direction; regions: the order that puts
  /// every face in its slot, which the slots fix). Throws an internal Error if `down` does
  /// not fit together.
  Entity createEntity(Topo t, EntityId on, std::span<const Entity> down);
  /// Creates an entity of topology t (dim >= 1) from its vertices in canonical order,
  /// finding its sub-entities or creating the missing ones classified on `on`.
  Entity buildEntity(Topo t, EntityId on, std::span<const Entity> vertices);
  /// Creates tets from their vertices in canonical order (tets[i] classified on on[i]),
  /// with their missing faces and edges: exactly what buildEntity on each in turn makes
  /// (the same indices, orders and classifications), with the faces and edges grouped by
  /// their vertices (mesh/BulkBuild.cpp) instead of found by walking upward lists one tet
  /// at a time. A tet order compact in space (SpatialOrder.h) makes it fastest.
  /// Batches of `batch` tets in turn give the same mesh as one: each sees the mesh its
  /// predecessors left. They bound the working arrays (about 120 bytes per tet of a batch);
  /// a face shared with an earlier batch is searched for in the mesh, so tets in an order
  /// that is not compact in space build faster in fewer, larger batches.
  /// `shared`, if not empty, holds every triangle of the mesh that the tets may have as a
  /// face (a cavity's boundary, all that a fill of the cavity meets of the mesh): the first
  /// batch's faces and edges are then looked up among those triangles and their edges, by
  /// their vertices, instead of searched for in the mesh's upward lists (later batches
  /// search the mesh, which holds the earlier ones' too). A face or edge of the mesh not
  /// among them would be made again (verify() reports such a duplicate).
  /// Returns the tets in input order. Throws an internal Error as buildEntity would.
  std::vector<Entity> buildTets(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on,
                                size_t batch = kBuildBatch, std::span<const Entity> shared = {});
  /// buildTets' default batch: 2^16 tets (about 8 MB of working arrays).
  static constexpr size_t kBuildBatch = size_t(1) << 16;
  /// Deletes an entity; it must have no upward adjacency (delete elements before faces).
  void destroy(Entity e);

  // ---- stored data ------------------------------------------------------------------
  /// True if e refers to a live entity.
  bool alive(Entity e) const;
  /// Number of live entities of topology t.
  int count(Topo t) const;
  /// Number of live entities of dimension dim.
  int countDim(int dim) const;
  /// One past the largest index ever used for topology t (for index loops; check alive()).
  int capacity(Topo t) const;
  /// Live entities of dimension dim, by topology then index (deterministic order).
  std::vector<Entity> entities(int dim) const;
  /// The i-th one-level-down entity (edge -> vertex, face -> edge, region -> face).
  Entity down(Entity e, int i) const;
  /// All one-level-down entities, in canonical order.
  EntityList downs(Entity e) const;
  /// The vertices in canonical order (for a vertex: itself).
  EntityList vertices(Entity e) const;
  /// One-level-up entities (vertex -> edges, edge -> faces, face -> regions), unordered.
  UpRange up(Entity e) const;
  /// The model entity e is classified on.
  EntityId classification(Entity e) const;
  /// Coordinates of a vertex.
  const Vec3& point(Entity vertex) const;
  /// Parametric coordinates of a vertex on its model entity.
  const Vec2& param(Entity vertex) const;

  // ---- low-level changes (no validity checks: see Modify.h) ------------------------
  /// Moves a vertex (and sets its parameters).
  void setPoint(Entity vertex, const Vec3& x, const Vec2& param);
  /// Changes the classification of an entity.
  void reclassify(Entity e, EntityId on);

  // ---- derived queries (computed, may allocate) ------------------------------------
  /// The entity of topology t with exactly these vertices (any order), or an invalid handle.
  Entity findEntity(Topo t, std::span<const Entity> vertices) const;
  /// The edge between two vertices, or an invalid handle.
  Entity findEdge(Entity a, Entity b) const;
  /// All entities of dimension dim adjacent to e (up or down, any number of levels), sorted.
  std::vector<Entity> computeAdjacent(Entity e, int dim) const;
  /// Bounding box diagonal of the vertices (0 for an empty mesh).
  double computeDiagonal() const;

 private:
  struct Store {
    std::vector<int32_t> down;            // downCountOf(t) per entity (vertex: none)
    std::vector<int32_t> verts;           // vertexCountOf(t) per entity (vertex: none)
    std::vector<uint32_t> on;             // classification, packed (packOn)
    std::vector<UpList> up;               // upward adjacency, packed (packEntity)
    std::vector<uint8_t> alive;
    std::vector<int32_t> freeList;        // reused LIFO
    int live = 0;
  };
  // A classification in 4 bytes: dimension in the top two bits, tag below (the model's tags
  // are far below 2^30); all ones for none.
  static uint32_t packOn(EntityId on) {
    if (!on.valid()) return ~uint32_t(0);
    GALM_CHECK(on.dim <= 3 && on.tag < (1 << 30), "a model entity tag beyond the mesh's 30 bits");
    return (uint32_t(on.dim) << 30) | uint32_t(on.tag);
  }
  static EntityId unpackOn(uint32_t on) {
    return on == ~uint32_t(0) ? EntityId{} : EntityId{int(on >> 30), int(on & 0x3FFFFFFFu)};
  }
  int32_t allocate(Topo t);
  // The indices k calls of allocate(t) would give, in that order (the free list's last
  // first, then fresh slots), with each of the store's arrays grown once.
  std::vector<int32_t> allocateMany(Topo t, size_t k);
  // Room for `extra` more entities of topology t without regrowing the store; if the store
  // must grow for them, it grows by `room` entities more.
  void reserve(Topo t, size_t extra, size_t room = 0);
  // Faults in, on all threads, the reserved pages that `extra` more entities of topology t
  // will fill (see prefault in Memory.h); the store's contents do not change.
  void prefaultGrowth(Topo t, size_t extra);
  // The faces and edges of buildTets' `shared` triangles, by their sorted vertex indices.
  struct SharedEntities;
  // A batch of buildTets in three steps: its faces grouped by their vertices (the batch
  // alone: checks, keys, first slots); the entities made and their records written (the
  // mesh as the earlier batches left it); the upward lists filled and repeated tets
  // refused. The first step of a batch reads nothing the last step of the one before it
  // writes, so the two run at once. headOf: scratch, one -1 per vertex index, kept so
  // between batches. shared: nullptr, or buildTets'. made: the batch's tets' slots.
  struct BatchFaces;
  struct BatchLinks;
  BatchFaces groupBatchFaces(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on,
                             std::vector<int32_t>& headOf) const;
  BatchLinks buildTetBatch(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on, Entity* made,
                           std::vector<int32_t>& headOf, const SharedEntities* shared, BatchFaces faces);
  void linkTetBatch(std::span<const std::array<Entity, 4>> tets, std::span<const Entity> made, const BatchLinks& links);
  // buildEntity after its argument checks (recursion on the sub-entities skips them).
  Entity buildChecked(Topo t, EntityId on, std::span<const Entity> vertices);
  void linkUp(Entity e);
  Store& store(Topo t) { return stores_[int(t)]; }
  const Store& store(Topo t) const { return stores_[int(t)]; }

  std::array<Store, kTopoCount> stores_;
  UpListPool upPool_;  // the upward lists' heap blocks, of all stores
  std::vector<Vec3> points_;
  std::vector<Vec2> params_;
};

// ---- inline accessors (on every query's path) ----------------------------------------

inline bool Mesh::alive(Entity e) const {
  if (!e.valid()) return false;
  const Store& s = store(e.topo);
  return size_t(e.index) < s.alive.size() && s.alive[size_t(e.index)];
}

inline int Mesh::count(Topo t) const { return store(t).live; }

inline int Mesh::capacity(Topo t) const { return int(store(t).alive.size()); }

inline Entity Mesh::down(Entity e, int i) const {
  const int nd = downCountOf(e.topo);
  return Entity{downTopoOf(e.topo, i), store(e.topo).down[size_t(e.index) * size_t(nd) + size_t(i)]};
}

inline EntityList Mesh::vertices(Entity e) const {
  EntityList out;
  if (e.topo == Topo::Vertex) {
    out.push(e);
    return out;
  }
  const int nv = vertexCountOf(e.topo);
  const int32_t* v = store(e.topo).verts.data() + size_t(e.index) * size_t(nv);
  for (int i = 0; i < nv; ++i) out.push(Entity{Topo::Vertex, v[i]});
  return out;
}

inline UpRange Mesh::up(Entity e) const { return UpRange(store(e.topo).up[size_t(e.index)]); }

inline EntityId Mesh::classification(Entity e) const { return unpackOn(store(e.topo).on[size_t(e.index)]); }

inline const Vec3& Mesh::point(Entity vertex) const { return points_[size_t(vertex.index)]; }

inline const Vec2& Mesh::param(Entity vertex) const { return params_[size_t(vertex.index)]; }

}  // namespace galm::mesh
