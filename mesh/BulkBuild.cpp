// Mesh::buildTets: many tets at once, giving exactly the mesh that buildEntity called on each
// in turn gives (the same indices, vertex orders, classifications and upward lists), at a
// fraction of its cost. buildEntity finds each face and edge by walking the vertices'
// upward lists, one tet at a time; here the faces and edges of all the tets are sorted by
// their vertices (in parallel chunks), so that each distinct one is looked up in the mesh
// once, and only then are the new ones created, in the order buildEntity would create them.
//
// Why the order is the same: buildEntity makes a tet's missing faces in its local face
// order, and a face's missing edges in its local edge order, just before the face. A new
// face (not in the mesh) may have new edges; a face found in the mesh has all its edges. So
// the new edges are made in the order of their first appearance among the new faces' edges,
// and the new faces in the order of their first appearance among the tets' faces; each
// store's slots are allocated in that order, and each upward list only ever receives
// entities of one dimension, appended in the order they are made.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "common/Parallel.h"
#include "mesh/Mesh.h"

namespace galm::mesh {

namespace {

// Items per parallel chunk of the key and lookup passes.
constexpr size_t kChunk = 16384;

// A face or edge occurrence: its sorted vertex indices and its position in the sequence
// buildEntity would visit (tet * 4 + local face, or new face * 3 + local edge).
template <int N>
struct Occurrence {
  std::array<int32_t, N> key;
  uint32_t slot;
  bool operator<(const Occurrence& o) const {
    for (int i = 0; i < N; ++i)
      if (key[i] != o.key[i]) return key[i] < o.key[i];
    return slot < o.slot;
  }
};

template <int N>
std::array<int32_t, N> sortedKey(std::array<int32_t, N> k) {
  for (int a = 1; a < N; ++a)
    for (int b = a; b > 0 && k[b - 1] > k[b]; --b) std::swap(k[b - 1], k[b]);
  return k;
}

// For each slot: the index of the first slot with the same key (itself if it is first).
// `occurrences` is sorted by (key, slot), so a group's first entry is its first slot.
template <int N>
std::vector<uint32_t> firstSlots(const std::vector<Occurrence<N>>& occurrences) {
  std::vector<uint32_t> first(occurrences.size());
  size_t group = 0;
  for (size_t i = 0; i < occurrences.size(); ++i) {
    if (!std::equal(occurrences[i].key.begin(), occurrences[i].key.end(), occurrences[group].key.begin())) group = i;
    first[occurrences[i].slot] = occurrences[group].slot;
  }
  return first;
}

}  // namespace

std::vector<Entity> Mesh::buildTets(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on) {
  GALM_CHECK(on.size() == tets.size(), "buildTets needs one classification per tet");
  // Batches in order are the same as one: each sees the mesh its predecessors left. They
  // bound the working arrays (about 120 bytes per tet of a batch).
  constexpr size_t kBatch = size_t(1) << 16;
  std::vector<Entity> made(tets.size());
  for (size_t first = 0; first < tets.size(); first += kBatch) {
    const size_t count = std::min(kBatch, tets.size() - first);
    buildTetBatch(tets.subspan(first, count), on.subspan(first, count), made.data() + first);
  }
  return made;
}

void Mesh::buildTetBatch(std::span<const std::array<Entity, 4>> tets, std::span<const EntityId> on, Entity* made) {
  const size_t n = tets.size();
  for (size_t t = 0; t < n; ++t) {
    GALM_CHECK(on[t].valid() && on[t].dim >= 3, "a tet must be classified on dimension >= its own");
    for (int i = 0; i < 4; ++i) {
      GALM_CHECK(tets[t][i].topo == Topo::Vertex && alive(tets[t][i]), "buildEntity needs live vertices");
      for (int j = i + 1; j < 4; ++j) GALM_CHECK(tets[t][i] != tets[t][j], "a tet repeats a vertex");
    }
  }

  // Faces: every tet's four, in its local face order.
  auto faceVertices = [&](uint32_t slot) {
    const std::span<const int8_t> local = downVerticesOf(Topo::Tet, int(slot % 4));
    const std::array<Entity, 4>& v = tets[slot / 4];
    return std::array<Entity, 3>{v[local[0]], v[local[1]], v[local[2]]};
  };
  std::vector<Occurrence<3>> faceOcc(4 * n);
  parallelFor(faceOcc.size(), kChunk, [&](size_t s) {
    const std::array<Entity, 3> f = faceVertices(uint32_t(s));
    faceOcc[s] = {sortedKey<3>({f[0].index, f[1].index, f[2].index}), uint32_t(s)};
  });
  parallelSort(faceOcc);
  const std::vector<uint32_t> firstFace = firstSlots(faceOcc);
  faceOcc = {};
  // Each distinct face looked up in the mesh as it is now, once (at its first slot).
  std::vector<Entity> faceOfSlot(4 * n);
  parallelFor(faceOfSlot.size(), kChunk, [&](size_t s) {
    if (firstFace[s] != s) return;
    const std::array<Entity, 3> f = faceVertices(uint32_t(s));
    faceOfSlot[s] = findEntity(Topo::Triangle, f);
  });
  // The new faces, in the order of their first slots.
  std::vector<uint32_t> newFaces;
  for (uint32_t s = 0; s < faceOfSlot.size(); ++s)
    if (firstFace[s] == s && !faceOfSlot[s].valid()) newFaces.push_back(s);

  // Edges: every new face's three, in the triangle's local edge order.
  auto edgeVertices = [&](uint32_t slot) {
    const std::array<Entity, 3> f = faceVertices(newFaces[slot / 3]);
    const int j = int(slot % 3);
    return std::array<Entity, 2>{f[size_t(j)], f[size_t((j + 1) % 3)]};
  };
  std::vector<Occurrence<2>> edgeOcc(3 * newFaces.size());
  parallelFor(edgeOcc.size(), kChunk, [&](size_t s) {
    const std::array<Entity, 2> e = edgeVertices(uint32_t(s));
    edgeOcc[s] = {sortedKey<2>({e[0].index, e[1].index}), uint32_t(s)};
  });
  parallelSort(edgeOcc);
  const std::vector<uint32_t> firstEdge = firstSlots(edgeOcc);
  edgeOcc = {};
  std::vector<Entity> edgeOfSlot(3 * newFaces.size());
  parallelFor(edgeOfSlot.size(), kChunk, [&](size_t s) {
    if (firstEdge[s] != s) return;
    const std::array<Entity, 2> e = edgeVertices(uint32_t(s));
    edgeOfSlot[s] = findEdge(e[0], e[1]);
  });

  // Creation, in buildEntity's order: the new edges, the new faces, the tets.
  for (uint32_t s = 0; s < edgeOfSlot.size(); ++s) {
    if (firstEdge[s] != s || edgeOfSlot[s].valid()) continue;
    const std::array<Entity, 2> v = edgeVertices(s);
    const Entity e{Topo::Edge, allocate(Topo::Edge)};
    Store& st = store(Topo::Edge);
    st.on[size_t(e.index)] = packOn(on[newFaces[s / 3] / 4]);
    for (int i = 0; i < 2; ++i) {
      st.down[size_t(e.index) * 2 + size_t(i)] = v[size_t(i)].index;
      st.verts[size_t(e.index) * 2 + size_t(i)] = v[size_t(i)].index;
    }
    linkUp(e);
    edgeOfSlot[s] = e;
  }
  for (size_t f = 0; f < newFaces.size(); ++f) {
    const uint32_t slot = newFaces[f];
    const std::array<Entity, 3> v = faceVertices(slot);
    const Entity e{Topo::Triangle, allocate(Topo::Triangle)};
    Store& st = store(Topo::Triangle);
    st.on[size_t(e.index)] = packOn(on[slot / 4]);
    for (int i = 0; i < 3; ++i) {
      st.down[size_t(e.index) * 3 + size_t(i)] = edgeOfSlot[firstEdge[3 * f + size_t(i)]].index;
      st.verts[size_t(e.index) * 3 + size_t(i)] = v[size_t(i)].index;
    }
    linkUp(e);
    faceOfSlot[slot] = e;
  }
  for (size_t t = 0; t < n; ++t) {
    std::array<Entity, 4> down;
    bool madeDown = false;  // a face first made for this tet: no twin can exist
    for (int i = 0; i < 4; ++i) {
      const uint32_t slot = uint32_t(4 * t + size_t(i));
      down[size_t(i)] = faceOfSlot[firstFace[slot]];
      madeDown = madeDown || (firstFace[slot] == slot && std::binary_search(newFaces.begin(), newFaces.end(), slot));
    }
    if (!madeDown) {
      std::array<Entity, 4> sorted = tets[t];
      std::sort(sorted.begin(), sorted.end());
      for (Entity u : up(down[0])) {
        if (u.topo != Topo::Tet) continue;
        EntityList uv = vertices(u);
        std::sort(uv.items.begin(), uv.items.begin() + uv.count);
        GALM_CHECK(!std::equal(sorted.begin(), sorted.end(), uv.begin()), "a tet with these vertices already exists");
      }
    }
    const Entity e{Topo::Tet, allocate(Topo::Tet)};
    Store& st = store(Topo::Tet);
    st.on[size_t(e.index)] = packOn(on[t]);
    for (int i = 0; i < 4; ++i) {
      st.down[size_t(e.index) * 4 + size_t(i)] = down[size_t(i)].index;
      st.verts[size_t(e.index) * 4 + size_t(i)] = tets[t][size_t(i)].index;
    }
    linkUp(e);
    made[t] = e;
  }
}

}  // namespace galm::mesh
