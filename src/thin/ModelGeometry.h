#pragma once
/// \file ModelGeometry.h
/// The model's geometry seen through the mesh layer's EntityGeometry interface, so that the
/// local modifications of mesh/Modify.h move vertices along the true CAD edges and faces.

#include <utility>

#include "mesh/Modify.h"
#include "model/Model.h"

namespace galm::thin {

/// mesh::EntityGeometry over a model::Model (which must outlive it).
class ModelGeometry : public mesh::EntityGeometry {
 public:
  /// Wraps `model`.
  explicit ModelGeometry(const model::Model& model) : model_(model) {}
  /// Point of model edge or face `on` at `param` (u on an edge, (u, v) on a face).
  Vec3 point(EntityId on, const Vec2& param) const override;
  /// Periods of the edge or face in u and v (0 where not periodic).
  Vec2 period(EntityId on) const override;

 private:
  const model::Model& model_;
};

/// The point of model entity `on` closest to x and its parameters (u on an edge, (u, v) on a
/// face); x itself, with zero parameters, on a model vertex or in a region.
std::pair<Vec3, Vec2> closestOnEntity(const model::Model& model, EntityId on, const Vec3& x);

}  // namespace galm::thin
