#pragma once
/// \file SpatialOrder.h
/// An order of points along a space-filling curve (Morton, Z-order), so that items near in
/// space come near in the order. Building mesh entities in such an order keeps each batch of
/// the bulk build (Mesh::buildTets) a compact patch: its faces and edges are met again
/// within the batch, not searched for among the mesh's, and what it touches is in cache.

#include <cstddef>
#include <span>
#include <vector>

#include "common/Vec.h"

namespace galm {

/// The indices 0 .. points.size()-1 sorted by the Morton code of their point in the points'
/// bounding box (21 bits an axis), ties by index: a deterministic order, and the same for
/// a point set in other units (the box scales with it; only a point within round-off of a
/// cell's side, one in about 10^9, could fall to the other side).
std::vector<size_t> mortonOrder(std::span<const Vec3> points);

}  // namespace galm
