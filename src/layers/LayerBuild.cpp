// Phase 2 of the layer stage: the mesh entities of the layers (LayerBuild.h).
#include "layers/LayerBuild.h"

#include <algorithm>
#include <array>

#include "common/Memory.h"
#include "common/Parallel.h"
#include "common/Predicates.h"
#include "common/SpatialOrder.h"
#include "layers/LayerCells.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

// The vertices of every curve's nodes (node 0 is the base vertex), with their parameters
// on the model face or edge they lie on.
void createNodeVertices(mesh::Mesh& m, const model::Model& model, LayerResult& result) {
  const std::vector<GrowthCurve>& curves = result.curves;
  result.nodeVertices.resize(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    auto& nodes = result.nodeVertices[c];
    nodes.push_back(curves[c].base);
    for (size_t k = 1; k < curves[c].nodes.size(); ++k) {
      const EntityId on = curves[c].classification[k];
      const Vec2 param = on.dim == 2   ? model.closestPointOnFace(on.tag, curves[c].nodes[k]).param
                         : on.dim == 1 ? model.closestPointOnEdge(on.tag, curves[c].nodes[k]).param
                                       : Vec2::Zero();
      nodes.push_back(m.createVertex(curves[c].nodes[k], on, param));
    }
  }
}

// The tets of every cell from its template, made all at once (Mesh::buildTets); counts the
// prisms, cells and transitions (7.8) and records the prism cells for the hybrid merge.
// Returns the tets made.
std::vector<Entity> buildCellTets(mesh::Mesh& m, const std::vector<CurveTriangle>& triangles,
                                  LayerResult& result) {
  const std::vector<GrowthCurve>& curves = result.curves;
  // Four lookups a tet: a lambda here, not the std::function of applyFacePlans.
  auto vertexOf = [&result](const NodeKey& k) {
    return k.curve < 0 ? Entity{Topo::Vertex, k.level} : result.nodeVertices[k.curve][k.level];
  };
  // The columns in Morton order of their base triangles' centroids: the surface mesher's
  // triangle order need not be compact in space, and in a scattered order most faces of a
  // batch of the bulk build would be searched for among the earlier batches' faces.
  std::vector<Vec3> centroid(triangles.size());
  parallelFor(triangles.size(), 4096, [&](size_t ti) {
    Vec3 c = Vec3::Zero();
    for (const int k : triangles[ti].curves) c += m.point(curves[size_t(k)].base);
    centroid[ti] = c / 3.0;
  });
  const std::vector<size_t> order = mortonOrder(centroid);
  // The cells' tets from their templates in parallel, a chunk of columns at a time, each
  // chunk into its own buffers with what its columns add besides their tets; then copied
  // into the lists the bulk build takes, in column order.
  constexpr size_t kColumnsPerChunk = 1024;
  struct ChunkOut {
    std::vector<std::array<Entity, 4>> tets;
    std::vector<EntityId> region;
    std::vector<int> layer;
    int prisms = 0, layerCells = 0, transitionCells = 0, typeI = 0, typeII = 0;
    std::vector<std::pair<std::array<Entity, 6>, int>> prismCells;
  };
  std::vector<ChunkOut> chunks((order.size() + kColumnsPerChunk - 1) / kColumnsPerChunk);
  parallelChunks(order.size(), kColumnsPerChunk, [&](size_t begin, size_t end) {
    ChunkOut& c = chunks[begin / kColumnsPerChunk];
    // Room for three tets a cell, reserved once: growing the buffers by doubling took as
    // long as the templates (each step a fresh block, its pages faulted in).
    size_t most = 0;
    for (size_t k = begin; k < end; ++k) most += 3 * size_t(cellCount(curves, triangles[order[k]].curves));
    c.tets.reserve(most), c.region.reserve(most), c.layer.reserve(most);
    for (size_t k = begin; k < end; ++k) {
      const CurveTriangle& t = triangles[order[k]];
      const int n = cellCount(curves, t.curves);
      for (int l = 0; l < n; ++l) {
        const CellTetKeys tets = cellTetKeys(curves, t.curves, l);
        for (int i = 0; i < tets.count; ++i) {
          const auto& keys = tets.tets[size_t(i)];
          c.tets.push_back({vertexOf(keys[0]), vertexOf(keys[1]), vertexOf(keys[2]), vertexOf(keys[3])});
          c.region.push_back(EntityId{3, t.region});
          c.layer.push_back(l);
        }
        if (t.kind == ConstructKind::Prism && isFullPrism(curves, t.curves, l)) ++c.prisms;
        if (tets.count > 0) ++c.layerCells;
        if (tets.count == 3) {
          std::array<NodeKey, 6> keys;
          bool rising = true;
          for (int i = 0; i < 3; ++i) {
            keys[size_t(i)] = nodeKeyOf(curves, t.curves[size_t(i)], l);
            keys[size_t(3 + i)] = nodeKeyOf(curves, t.curves[size_t(i)], l + 1);
            rising = rising && curves[size_t(t.curves[size_t(i)])].layerCount() > l;
          }
          std::array<NodeKey, 6> sorted = keys;
          std::sort(sorted.begin(), sorted.end());
          if (rising && std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) {
            std::array<Entity, 6> cell;
            for (int i = 0; i < 6; ++i) cell[size_t(i)] = vertexOf(keys[size_t(i)]);
            c.prismCells.emplace_back(cell, l);
          }
        }
        int clamped = 0;  // curves already at their top: a transition cell (7.8)
        for (int cv : t.curves) clamped += curves[cv].layerCount() <= l;
        if (clamped > 0 && tets.count > 0) {
          ++c.transitionCells;
          c.typeI += clamped == 2 && tets.count == 1;
          c.typeII += clamped == 1 && tets.count == 2;
        }
      }
    }
  });

  std::vector<size_t> offset(chunks.size() + 1, 0);
  for (size_t k = 0; k < chunks.size(); ++k) offset[k + 1] = offset[k] + chunks[k].tets.size();
  // Faulted in on all threads, then filled in parallel.
  std::vector<std::array<Entity, 4>> tetVertices;
  std::vector<EntityId> tetRegion;
  std::vector<int> tetLayer;
  resizePrefaulted(tetVertices, offset.back());
  resizePrefaulted(tetRegion, offset.back());
  resizePrefaulted(tetLayer, offset.back());
  parallelFor(chunks.size(), 1, [&](size_t k) {
    ChunkOut& c = chunks[k];
    std::copy(c.tets.begin(), c.tets.end(), tetVertices.begin() + ptrdiff_t(offset[k]));
    std::copy(c.region.begin(), c.region.end(), tetRegion.begin() + ptrdiff_t(offset[k]));
    std::copy(c.layer.begin(), c.layer.end(), tetLayer.begin() + ptrdiff_t(offset[k]));
    c.tets = {}, c.region = {}, c.layer = {};
  });

  size_t prismCells = result.prismCells.size();
  for (const ChunkOut& c : chunks) prismCells += c.prismCells.size();
  result.prismCells.reserve(prismCells);
  prefault(result.prismCells.data() + result.prismCells.size(),
           (prismCells - result.prismCells.size()) * sizeof(result.prismCells[0]));
  for (const ChunkOut& c : chunks) {
    result.prisms += c.prisms;
    result.layerCells += c.layerCells;
    result.counts.transitionCells += c.transitionCells;
    result.counts.transitionsTypeI += c.typeI;
    result.counts.transitionsTypeII += c.typeII;
    result.prismCells.insert(result.prismCells.end(), c.prismCells.begin(), c.prismCells.end());
  }
  chunks = {};
  const std::vector<Entity> madeTets = m.buildTets(tetVertices, tetRegion);
  resizePrefaulted(result.layerOfTet, std::max(result.layerOfTet.size(), size_t(m.capacity(Topo::Tet))), -1);
  parallelFor(madeTets.size(), 16384, [&](size_t i) { result.layerOfTet[size_t(madeTets[i].index)] = tetLayer[i]; });
  result.layerTets += int(madeTets.size());
  return madeTets;
}

// The faces left for the volume fill (see below) into result.exposed.
void findExposedFaces(const mesh::Mesh& m, const std::vector<UseColumn>& columns,
                      const std::vector<Entity>& madeTets, LayerResult& result) {
  // The faces left for the volume fill: faces of layer tets with no second tet that are not
  // on the model (layer tops, and the faces of empty cells passed through to them), and the
  // triangles of layered face uses whose columns carry no tets at all. Taken from the tets
  // themselves, so that however cells collapse nothing is missed.
  // A face with one tet upward is a face of that tet only, so each is met once: the tets
  // are taken in parallel chunks, each chunk's faces kept in its order, joined in order.
  constexpr size_t kTetsPerChunk = 16384;
  std::vector<std::vector<ExposedFace>> exposedOfChunk((madeTets.size() + kTetsPerChunk - 1) / kTetsPerChunk);
  parallelChunks(madeTets.size(), kTetsPerChunk, [&](size_t begin, size_t end) {
    std::vector<ExposedFace>& out = exposedOfChunk[begin / kTetsPerChunk];
    for (size_t i = begin; i < end; ++i) {
      const Entity tet = madeTets[i];
      for (const Entity f : m.downs(tet)) {
        if (m.classification(f).dim == 2) continue;
        int tets = 0;
        for (const Entity r : m.up(f)) tets += r.topo == Topo::Tet;
        if (tets != 1) continue;
        const auto fv = m.vertices(f);
        Entity apex{};
        for (const Entity v : m.vertices(tet))
          if (v != fv[0] && v != fv[1] && v != fv[2]) apex = v;
        // The tet lies on the side its apex is on; the cavity on the other.
        const bool tetAbove = orient3d(m.point(fv[0]), m.point(fv[1]), m.point(fv[2]), m.point(apex)) > 0;
        out.push_back(ExposedFace{f, m.classification(tet).tag, tetAbove ? -1 : +1});
      }
    }
  });
  for (const std::vector<ExposedFace>& faces : exposedOfChunk)
    result.exposed.insert(result.exposed.end(), faces.begin(), faces.end());
  for (const UseColumn& col : columns) {
    bool hasTet = false;
    for (const Entity r : m.up(col.use.face))
      if (r.topo == Topo::Tet) {
        const auto fv = m.vertices(col.use.face);
        Entity apex{};
        for (const Entity v : m.vertices(r))
          if (v != fv[0] && v != fv[1] && v != fv[2]) apex = v;
        const int side =
            orient3d(m.point(fv[0]), m.point(fv[1]), m.point(fv[2]), m.point(apex)) > 0 ? +1 : -1;
        hasTet = hasTet || side == col.use.side;
      }
    if (!hasTet) result.exposed.push_back(ExposedFace{col.use.face, col.region, col.use.side});
  }
}

}  // namespace

void buildLayerMesh(mesh::Mesh& m, const model::Model& model,
                    const std::vector<CurveTriangle>& triangles,
                    const std::vector<UseColumn>& columns, const RetriangulationPlans& plans,
                    LayerResult& result) {
  createNodeVertices(m, model, result);
  auto vertexOf = [&](const NodeKey& k) {
    return k.curve < 0 ? Entity{Topo::Vertex, k.level} : result.nodeVertices[k.curve][k.level];
  };
  // The faces without layers take the layers' faces on them into their surface meshes.
  result.footprint = applyFacePlans(m, plans, vertexOf);
  result.counts.retriangulatedFaces = int(plans.plans.size());
  result.counts.footprintTriangles = int(result.footprint.size());

  const std::vector<Entity> madeTets = buildCellTets(m, triangles, result);
  findExposedFaces(m, columns, madeTets, result);
  result.layerOfTet.resize(m.capacity(Topo::Tet), -1);
}

}  // namespace galm::layers
