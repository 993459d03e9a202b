// Mesh::buildTets: many tets at once, giving exactly the mesh that buildEntity called on each
// in turn gives (the same indices, vertex orders, classifications and upward lists), at a
// fraction of its cost. buildEntity finds each face and edge by walking the vertices'
// upward lists, one tet at a time; here the faces and edges of a batch of tets are grouped
// by their vertices (bucketed by the smallest), so that each distinct one is looked up in
// the mesh once, and only then are the new ones created, in the order buildEntity would
// create them: their indices taken first, their records written in parallel. Given the
// triangles the tets may share with the mesh (a fill's cavity boundary), the first batch
// looks its faces and edges up in a hash of those instead of in the upward lists.
//
// Why the order is the same: buildEntity makes a tet's missing faces in its local face
// order, and a face's missing edges in its local edge order, just before the face. A new
// face (not in the mesh) may have new edges; a face found in the mesh has all its edges. So
// the new edges are made in the order of their first appearance among the new faces' edges,
// and the new faces in the order of their first appearance among the tets' faces; each
// store's slots are allocated in that order, and each upward list only ever receives
// entities of one dimension, appended in the order they are made. A tet that repeats
// another one (of the mesh or of the batch) is refused as buildEntity refuses it, found
// after the upward lists are filled: the other one is then upward of its first face.
//
// On several threads, a batch's upward lists are filled while the next batch's faces are
// grouped: the grouping reads only the tets and writes only its scratch.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/Memory.h"
#include "common/Parallel.h"
#include "mesh/Mesh.h"
#include "mesh/VertexKeyTable.h"

namespace galm::mesh {

namespace {

// Items per parallel chunk of the key and lookup passes.
constexpr size_t kChunk = 16384;
// Items per parallel chunk of the mesh searches, which cost more per item.
constexpr size_t kSearchChunk = 1024;

template <int N>
std::array<int32_t, N> sortedKey(std::array<int32_t, N> k) {
  for (int a = 1; a < N; ++a)
    for (int b = a; b > 0 && k[b - 1] > k[b]; --b) std::swap(k[b - 1], k[b]);
  return k;
}

// For each slot (a face or edge occurrence, in the order buildEntity would visit them: tet
// * 4 + local face, or new face * 3 + local edge): the first slot with the same key (its
// sorted vertex indices), itself if it is first. Keys are bucketed by their smallest vertex,
// each bucket a chain of the distinct keys seen so far, so that a slot is compared only with
// the few that share that vertex (its faces or edges in the batch, a dozen or two), not
// sorted with the whole batch. headOf: per vertex index, the chain's newest entry; all -1
// on entry, and left so.
template <size_t N>
std::vector<uint32_t> firstSlots(const std::vector<std::array<int32_t, N>>& keys, std::vector<int32_t>& headOf) {
  struct Distinct {
    std::array<int32_t, N - 1> rest;  // the key after its smallest vertex
    uint32_t slot;                    // its first slot
    int32_t next;                     // the bucket's previous distinct key, or -1
  };
  std::vector<Distinct> distinct;
  distinct.reserve(keys.size() / 2 + 1);
  std::vector<uint32_t> first(keys.size());
  for (uint32_t s = 0; s < keys.size(); ++s) {
    const std::array<int32_t, N>& k = keys[s];
    int32_t& head = headOf[size_t(k[0])];
    int32_t d = head;
    while (d >= 0 && !std::equal(k.begin() + 1, k.end(), distinct[size_t(d)].rest.begin())) d = distinct[size_t(d)].next;
    if (d >= 0) {
      first[s] = distinct[size_t(d)].slot;
      continue;
    }
    Distinct entry{{}, s, head};
    std::copy(k.begin() + 1, k.end(), entry.rest.begin());
    distinct.push_back(entry);
    head = int32_t(distinct.size() - 1);
    first[s] = s;
  }
  for (const Distinct& d : distinct) headOf[size_t(keys[d.slot][0])] = -1;
  return first;
}

}  // namespace

struct Mesh::SharedEntities {
  VertexKeyTable<3, Entity> faces;  // the shared triangles
  VertexKeyTable<2, Entity> edges;  // their edges (each twice or more: a table keeps the first)
};

struct Mesh::BatchFaces {
  std::vector<std::array<int32_t, 3>> keys;  // per slot (tet * 4 + local face): sorted vertices
  std::vector<uint32_t> first;               // per slot: the first slot with its key
};

struct Mesh::BatchLinks {
  std::vector<int32_t> edges, faces;  // the new edges and faces, in creation order
  std::vector<char> hasNewFace;       // per tet: one of its faces is new
  std::vector<int32_t> firstFace;     // per tet: its first face's index
};

std::vector<Entity> Mesh::buildTets(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on,
                                    size_t batch, std::span<const Entity> shared) {
  GALM_CHECK(on.size() == tets.size(), "buildTets needs one classification per tet");
  GALM_CHECK(batch > 0, "buildTets needs a positive batch size");
  // The stores grown once for the whole call rather than doubled batch after batch (each
  // doubling copies the store and faults in fresh pages for it): for the tets, and for the
  // faces and edges by what a tet mesh has per tet (a tet's four faces are shared by two
  // tets, and a tet mesh has about 1.2 edges per tet), with a quarter of the whole store's
  // size as room, so that a later, smaller build (the fill after the boundary layers) finds
  // its room there instead of copying the store again. The room is address space only:
  // its pages are not touched until it is used. Past that the stores grow as vectors do.
  const size_t n = tets.size();
  auto reserveWithRoom = [&](Topo t, size_t extra) { reserve(t, extra, (size_t(capacity(t)) + extra) / 4); };
  reserveWithRoom(Topo::Tet, n);
  reserveWithRoom(Topo::Triangle, 2 * n + n / 4);
  reserveWithRoom(Topo::Edge, n + n / 2);
  // The pages the call will fill, faulted in on all threads first (see prefault in
  // Memory.h): as many as Euler's formula gives for a tet mesh of n tets on the vertices
  // that have no edges yet (F = 2T and E = V + T, up to boundary terms), not the reserve's
  // safe upper bounds, so that no page is faulted that the call leaves unused. (The layers'
  // 3M tets fill about 600 MB of store; faulted in by allocateMany on one thread that took
  // 0.4–0.8 s on this machine.)
  std::vector<uint8_t> counted(size_t(capacity(Topo::Vertex)), 0);
  std::vector<size_t> freshOfChunk((n + kChunk - 1) / kChunk, 0);
  parallelChunks(n, kChunk, [&](size_t begin, size_t end) {
    size_t fresh = 0;
    for (size_t t = begin; t < end; ++t)
      for (const Entity v : tets[t])
        if (v.topo == Topo::Vertex && v.index >= 0 && size_t(v.index) < counted.size() &&  // checked below
            store(Topo::Vertex).up[size_t(v.index)].empty() &&
            !std::atomic_ref<uint8_t>(counted[size_t(v.index)]).exchange(1, std::memory_order_relaxed))
          ++fresh;
    freshOfChunk[begin / kChunk] = fresh;
  });
  counted = {};
  size_t freshVertices = 0;
  for (const size_t f : freshOfChunk) freshVertices += f;
  prefaultGrowth(Topo::Tet, n);
  prefaultGrowth(Topo::Triangle, 2 * n);
  prefaultGrowth(Topo::Edge, freshVertices + n);
  std::optional<SharedEntities> sharedEntities;
  if (!shared.empty()) {
    std::vector<std::array<int32_t, 3>> faceKeys(shared.size());
    std::vector<std::array<int32_t, 2>> edgeKeys(3 * shared.size());
    std::vector<Entity> edges(3 * shared.size());
    parallelFor(shared.size(), kChunk, [&](size_t i) {
      const Entity f = shared[i];
      GALM_CHECK(f.topo == Topo::Triangle && alive(f), "buildTets' shared faces must be live triangles");
      const auto fv = vertices(f);
      faceKeys[i] = sortedKey<3>({fv[0].index, fv[1].index, fv[2].index});
      for (size_t j = 0; j < 3; ++j) {
        const Entity e = down(f, int(j));
        edges[3 * i + j] = e;
        edgeKeys[3 * i + j] = sortedKey<2>({down(e, 0).index, down(e, 1).index});
      }
    });
    const size_t vertexCount = size_t(capacity(Topo::Vertex));
    sharedEntities.emplace(SharedEntities{{faceKeys, shared, vertexCount}, {edgeKeys, edges, vertexCount}});
  }
  std::vector<Entity> made;
  resizePrefaulted(made, tets.size());
  std::vector<int32_t> headOf(size_t(capacity(Topo::Vertex)), -1);
  auto tetsOf = [&](size_t first) { return tets.subspan(first, std::min(batch, tets.size() - first)); };
  auto onOf = [&](size_t first) { return on.subspan(first, std::min(batch, tets.size() - first)); };
  BatchFaces faces = groupBatchFaces(tetsOf(0), onOf(0), headOf);
  for (size_t first = 0; first < tets.size(); first += batch) {
    const size_t count = std::min(batch, tets.size() - first), next = first + count;
    // After the first batch, the faces and edges the earlier ones made are in the mesh too.
    const BatchLinks links = buildTetBatch(tetsOf(first), onOf(first), made.data() + first, headOf,
                                           sharedEntities && first == 0 ? &*sharedEntities : nullptr,
                                           std::move(faces));
    const std::span<const Entity> madeHere(made.data() + first, count);
    if (next < tets.size()) {
      // A refused tet of the next batch is reported once this batch is linked: an error
      // escaping parallelInvoke would cancel the linking if it had not started yet.
      std::exception_ptr refused;
      parallelInvoke([&] { linkTetBatch(tetsOf(first), madeHere, links); },
                     [&] {
                       try {
                         faces = groupBatchFaces(tetsOf(next), onOf(next), headOf);
                       } catch (...) {
                         refused = std::current_exception();
                       }
                     });
      if (refused) std::rethrow_exception(refused);
    } else {
      linkTetBatch(tetsOf(first), madeHere, links);
    }
  }
  return made;
}

Mesh::BatchFaces Mesh::groupBatchFaces(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on,
                                       std::vector<int32_t>& headOf) const {
  const size_t n = tets.size();
  for (size_t t = 0; t < n; ++t) {
    GALM_CHECK(on[t].valid() && on[t].dim >= 3, "a tet must be classified on dimension >= its own");
    for (int i = 0; i < 4; ++i) {
      GALM_CHECK(tets[t][i].topo == Topo::Vertex && alive(tets[t][i]), "buildEntity needs live vertices");
      for (int j = i + 1; j < 4; ++j) GALM_CHECK(tets[t][i] != tets[t][j], "a tet repeats a vertex");
    }
  }
  // Faces: every tet's four, in its local face order.
  BatchFaces faces;
  faces.keys.resize(4 * n);
  parallelFor(faces.keys.size(), kChunk, [&](size_t s) {
    const std::span<const int8_t> local = downVerticesOf(Topo::Tet, int(s % 4));
    const std::array<Entity, 4>& v = tets[s / 4];
    faces.keys[s] = sortedKey<3>({v[local[0]].index, v[local[1]].index, v[local[2]].index});
  });
  faces.first = firstSlots(faces.keys, headOf);
  return faces;
}

Mesh::BatchLinks Mesh::buildTetBatch(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on,
                                     Entity* made, std::vector<int32_t>& headOf, const SharedEntities* shared,
                                     BatchFaces faces) {
  const size_t n = tets.size();
  auto faceVertices = [&](uint32_t slot) {
    const std::span<const int8_t> local = downVerticesOf(Topo::Tet, int(slot % 4));
    const std::array<Entity, 4>& v = tets[slot / 4];
    return std::array<Entity, 3>{v[local[0]], v[local[1]], v[local[2]]};
  };
  std::vector<std::array<int32_t, 3>>& faceKeys = faces.keys;
  const std::vector<uint32_t>& firstFace = faces.first;
  // Each distinct face looked up in the mesh as it is now, once (at its first slot). A face
  // exists only if each of its vertices has an edge already (a vertex first used in this
  // batch has none): a cheap test that spares the batch's inner faces the search. The
  // searches go in the order of their smallest vertex, not the tets' order, so that
  // neighbouring searches read neighbouring upward lists (0.23 s became 0.15 s on the
  // engine block's fill); each search's answer does not depend on the order. The test
  // reads a byte per vertex, not the vertices' 16-byte upward lists.
  std::vector<char> hasEdge(size_t(capacity(Topo::Vertex)));
  parallelFor(hasEdge.size(), kChunk, [&](size_t v) { hasEdge[v] = !store(Topo::Vertex).up[v].empty(); });
  // (smallest vertex, first slot): the lists are made and sorted in parallel, in the order
  // a serial pass gives (the pairs are distinct).
  auto searchesOf = [](const auto& keys, const std::vector<uint32_t>& slots) {
    std::vector<std::pair<int32_t, uint32_t>> out(slots.size());
    parallelFor(slots.size(), kChunk, [&](size_t i) { out[i] = {keys[slots[i]][0], slots[i]}; });
    parallelSort(out);
    return out;
  };
  std::vector<std::pair<int32_t, uint32_t>> searches = searchesOf(
      faceKeys, parallelSelect<uint32_t>(faceKeys.size(), kChunk, [&](size_t s) {
        const std::array<int32_t, 3>& k = faceKeys[s];
        return firstFace[s] == s && hasEdge[size_t(k[0])] && hasEdge[size_t(k[1])] && hasEdge[size_t(k[2])];
      }));
  faceKeys = {};
  std::vector<Entity> faceOfSlot(4 * n);
  parallelFor(searches.size(), kSearchChunk, [&](size_t i) {
    const uint32_t s = searches[i].second;
    const std::array<Entity, 3> f = faceVertices(s);
    if (!shared) {
      faceOfSlot[s] = findEntity(Topo::Triangle, f);
      return;
    }
    if (const Entity* found = shared->faces.find(sortedKey<3>({f[0].index, f[1].index, f[2].index})))
      faceOfSlot[s] = *found;
  });
  searches = {};
  // The new faces, in the order of their first slots.
  const std::vector<uint32_t> newFaces = parallelSelect<uint32_t>(
      faceOfSlot.size(), kChunk, [&](size_t s) { return firstFace[s] == s && !faceOfSlot[s].valid(); });

  // Edges: every new face's three, in the triangle's local edge order.
  auto edgeVertices = [&](uint32_t slot) {
    const std::array<Entity, 3> f = faceVertices(newFaces[slot / 3]);
    const int j = int(slot % 3);
    return std::array<Entity, 2>{f[size_t(j)], f[size_t((j + 1) % 3)]};
  };
  std::vector<std::array<int32_t, 2>> edgeKeys(3 * newFaces.size());
  parallelFor(edgeKeys.size(), kChunk, [&](size_t s) {
    const std::array<Entity, 2> e = edgeVertices(uint32_t(s));
    edgeKeys[s] = sortedKey<2>({e[0].index, e[1].index});
  });
  const std::vector<uint32_t> firstEdge = firstSlots(edgeKeys, headOf);
  // Each distinct edge looked up once, as the faces were: only between vertices with edges,
  // in the order of the smaller vertex.
  searches = searchesOf(edgeKeys, parallelSelect<uint32_t>(edgeKeys.size(), kChunk, [&](size_t s) {
                         const std::array<int32_t, 2>& k = edgeKeys[s];
                         return firstEdge[s] == s && hasEdge[size_t(k[0])] && hasEdge[size_t(k[1])];
                       }));
  edgeKeys = {};
  hasEdge = {};
  std::vector<Entity> edgeOfSlot(3 * newFaces.size());
  parallelFor(searches.size(), kSearchChunk, [&](size_t i) {
    const std::array<Entity, 2> e = edgeVertices(searches[i].second);
    if (!shared) {
      edgeOfSlot[searches[i].second] = findEdge(e[0], e[1]);
      return;
    }
    if (const Entity* found = shared->edges.find(sortedKey<2>({e[0].index, e[1].index})))
      edgeOfSlot[searches[i].second] = *found;
  });
  searches = {};

  // Creation, in buildEntity's order: the new edges, the new faces, the tets. Their indices
  // are taken first, as allocate one at a time would give them; then the records are written
  // in parallel (each entity's own slots), and the upward lists filled in creation order.
  // The first slots of the new edges, in creation order.
  const std::vector<uint32_t> newEdges = parallelSelect<uint32_t>(
      edgeOfSlot.size(), kChunk, [&](size_t s) { return firstEdge[s] == s && !edgeOfSlot[s].valid(); });
  std::vector<int32_t> edgeIndex = allocateMany(Topo::Edge, newEdges.size());
  std::vector<int32_t> faceIndex = allocateMany(Topo::Triangle, newFaces.size());
  const std::vector<int32_t> tetIndex = allocateMany(Topo::Tet, n);
  {
    Store& st = store(Topo::Edge);
    parallelFor(newEdges.size(), kChunk, [&](size_t k) {
      const uint32_t s = newEdges[k];
      const std::array<Entity, 2> v = edgeVertices(s);
      const size_t e = size_t(edgeIndex[k]);
      st.on[e] = packOn(on[newFaces[s / 3] / 4]);
      for (int i = 0; i < 2; ++i) st.down[e * 2 + size_t(i)] = st.verts[e * 2 + size_t(i)] = v[size_t(i)].index;
      edgeOfSlot[s] = Entity{Topo::Edge, edgeIndex[k]};
    });
  }
  {
    Store& st = store(Topo::Triangle);
    parallelFor(newFaces.size(), kChunk, [&](size_t f) {
      const uint32_t slot = newFaces[f];
      const std::array<Entity, 3> v = faceVertices(slot);
      const size_t e = size_t(faceIndex[f]);
      st.on[e] = packOn(on[slot / 4]);
      for (int i = 0; i < 3; ++i) {
        st.down[e * 3 + size_t(i)] = edgeOfSlot[firstEdge[3 * f + size_t(i)]].index;
        st.verts[e * 3 + size_t(i)] = v[size_t(i)].index;
      }
      faceOfSlot[slot] = Entity{Topo::Triangle, faceIndex[f]};
    });
  }
  {
    Store& st = store(Topo::Tet);
    parallelFor(n, kChunk, [&](size_t t) {
      const size_t e = size_t(tetIndex[t]);
      st.on[e] = packOn(on[t]);
      for (int i = 0; i < 4; ++i) {
        st.down[e * 4 + size_t(i)] = faceOfSlot[firstFace[4 * t + size_t(i)]].index;
        st.verts[e * 4 + size_t(i)] = tets[t][size_t(i)].index;
      }
      made[t] = Entity{Topo::Tet, tetIndex[t]};
    });
  }
  BatchLinks links;
  links.edges = std::move(edgeIndex);
  links.faces = std::move(faceIndex);
  links.hasNewFace.assign(n, 0);
  for (const uint32_t slot : newFaces) links.hasNewFace[slot / 4] = 1;
  links.firstFace.resize(n);
  for (size_t t = 0; t < n; ++t) links.firstFace[t] = faceOfSlot[firstFace[4 * t]].index;
  return links;
}

void Mesh::linkTetBatch(std::span<const std::array<Entity, 4>> tets, std::span<const Entity> made,
                        const BatchLinks& links) {
  for (const int32_t e : links.edges) linkUp(Entity{Topo::Edge, e});
  for (const int32_t f : links.faces) linkUp(Entity{Topo::Triangle, f});
  for (const Entity t : made) linkUp(t);
  // A tet whose four faces all existed before it may repeat another tet (one of this batch
  // or an earlier one): that one is then upward of its first face too.
  parallelChunks(made.size(), kChunk, [&](size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      if (links.hasNewFace[t]) continue;
      std::array<Entity, 4> sorted = tets[t];
      std::sort(sorted.begin(), sorted.end());
      for (Entity u : up(Entity{Topo::Triangle, links.firstFace[t]})) {
        if (u.topo != Topo::Tet || u == made[t]) continue;
        EntityList uv = vertices(u);
        std::sort(uv.items.begin(), uv.items.begin() + uv.count);
        GALM_CHECK(!std::equal(sorted.begin(), sorted.end(), uv.begin()), "a tet with these vertices already exists");
      }
    }
  });
}

}  // namespace galm::mesh
