#pragma once
/// \file EntityId.h
/// Model entities as values: (dimension, 0-based tag), as PUMI's gmi, Omega_h's ClassPair
/// and Gmsh's dimTags do. Outside the OCCT adapter, model entities are only ever EntityIds.

#include <compare>
#include <cstdint>
#include <functional>
#include <string>

namespace galm {

/// A model entity: dim 0..3 (vertex, edge, face, region), tag 0-based within its dimension.
struct EntityId {
  int dim = -1;  ///< 0 vertex, 1 edge, 2 face, 3 region; -1 for "no entity"
  int tag = -1;  ///< 0-based, stable for a given input file

  /// True for a real entity (not the default "none").
  bool valid() const { return dim >= 0 && tag >= 0; }
  auto operator<=>(const EntityId&) const = default;
};

/// "V3", "E12", "F0", "R1" (for messages and reports).
std::string toString(EntityId id);

/// A model face use: the side of face `face` whose normal is `side` times the face's normal.
/// The use bounds the region that lies on that side (thesis 3.2.1, ARCHITECTURE.md).
struct FaceUse {
  int face = -1;  ///< face tag
  int side = +1;  ///< +1 or -1
  auto operator<=>(const FaceUse&) const = default;
};

}  // namespace galm

template <>
struct std::hash<galm::EntityId> {
  size_t operator()(const galm::EntityId& e) const noexcept {
    return std::hash<int64_t>()((int64_t(e.dim) << 32) ^ int64_t(uint32_t(e.tag)));
  }
};
