#include "mesh/Topology.h"

#include "common/Check.h"

namespace galm::mesh {

namespace {

// One table per topology; every down-entity list is a flat run of local vertex numbers.
struct Table {
  int dim;
  int vertexCount;
  const char* name;
  int downCount;
  const Topo* downTopo;
  const int8_t* downVerts;  // flattened
  const int8_t* downOffset;  // downCount + 1 offsets into downVerts
  int edgeCount;
  const int8_t* edgeVerts;  // 2 per edge
};

constexpr Topo kVertexDown[] = {Topo::Vertex};
constexpr Topo kEdgeDown[] = {Topo::Vertex, Topo::Vertex};
constexpr int8_t kEdgeDownVerts[] = {0, 1};
constexpr int8_t kEdgeDownOffset[] = {0, 1, 2};
constexpr int8_t kEdgeEdges[] = {0, 1};

constexpr Topo kTriDown[] = {Topo::Edge, Topo::Edge, Topo::Edge};
constexpr int8_t kTriEdges[] = {0, 1, 1, 2, 2, 0};
constexpr int8_t kTriOffset[] = {0, 2, 4, 6};

constexpr Topo kQuadDown[] = {Topo::Edge, Topo::Edge, Topo::Edge, Topo::Edge};
constexpr int8_t kQuadEdges[] = {0, 1, 1, 2, 2, 3, 3, 0};
constexpr int8_t kQuadOffset[] = {0, 2, 4, 6, 8};

constexpr Topo kTetDown[] = {Topo::Triangle, Topo::Triangle, Topo::Triangle, Topo::Triangle};
constexpr int8_t kTetFaces[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
constexpr int8_t kTetOffset[] = {0, 3, 6, 9, 12};
constexpr int8_t kTetEdges[] = {0, 1, 1, 2, 2, 0, 0, 3, 1, 3, 2, 3};

constexpr Topo kPrismDown[] = {Topo::Triangle, Topo::Quad, Topo::Quad, Topo::Quad,
                               Topo::Triangle};
constexpr int8_t kPrismFaces[] = {0, 2, 1, 0, 1, 4, 3, 1, 2, 5, 4, 2, 0, 3, 5, 3, 4, 5};
constexpr int8_t kPrismOffset[] = {0, 3, 7, 11, 15, 18};
constexpr int8_t kPrismEdges[] = {0, 1, 1, 2, 2, 0, 0, 3, 1, 4, 2, 5, 3, 4, 4, 5, 5, 3};

constexpr Topo kPyramidDown[] = {Topo::Quad, Topo::Triangle, Topo::Triangle, Topo::Triangle,
                                 Topo::Triangle};
constexpr int8_t kPyramidFaces[] = {0, 3, 2, 1, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
constexpr int8_t kPyramidOffset[] = {0, 4, 7, 10, 13, 16};
constexpr int8_t kPyramidEdges[] = {0, 1, 1, 2, 2, 3, 3, 0, 0, 4, 1, 4, 2, 4, 3, 4};

constexpr Table kTables[kTopoCount] = {
    {0, 1, "vertex", 0, kVertexDown, nullptr, nullptr, 0, nullptr},
    {1, 2, "edge", 2, kEdgeDown, kEdgeDownVerts, kEdgeDownOffset, 1, kEdgeEdges},
    {2, 3, "triangle", 3, kTriDown, kTriEdges, kTriOffset, 3, kTriEdges},
    {2, 4, "quad", 4, kQuadDown, kQuadEdges, kQuadOffset, 4, kQuadEdges},
    {3, 4, "tet", 4, kTetDown, kTetFaces, kTetOffset, 6, kTetEdges},
    {3, 6, "prism", 5, kPrismDown, kPrismFaces, kPrismOffset, 9, kPrismEdges},
    {3, 5, "pyramid", 5, kPyramidDown, kPyramidFaces, kPyramidOffset, 8, kPyramidEdges},
};

const Table& tableOf(Topo t) { return kTables[int(t)]; }

}  // namespace

// The inline tables of Topology.h must agree with these.
static_assert([] {
  for (int t = 0; t < kTopoCount; ++t) {
    if (kTables[t].dim != kDimOf[t] || kTables[t].vertexCount != kVertexCountOf[t] ||
        kTables[t].downCount != kDownCountOf[t])
      return false;
    for (int i = 0; i < kTables[t].downCount; ++i)
      if (kTables[t].downTopo[i] != kDownTopoOf[t][i]) return false;
  }
  return true;
}());
const char* nameOf(Topo t) { return tableOf(t).name; }


std::span<const int8_t> downVerticesOf(Topo t, int i) {
  const Table& tab = tableOf(t);
  GALM_DEBUG_CHECK(i >= 0 && i < tab.downCount, "down index out of range");
  return {tab.downVerts + tab.downOffset[i], size_t(tab.downOffset[i + 1] - tab.downOffset[i])};
}

int edgeCountOf(Topo t) { return tableOf(t).edgeCount; }

std::span<const int8_t> edgeVerticesOf(Topo t, int i) {
  const Table& tab = tableOf(t);
  GALM_DEBUG_CHECK(i >= 0 && i < tab.edgeCount, "edge index out of range");
  return {tab.edgeVerts + 2 * i, 2};
}

}  // namespace galm::mesh
