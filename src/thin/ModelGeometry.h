#pragma once
/// \file ModelGeometry.h
/// The model's geometry seen through the mesh layer's EntityGeometry interface, so that the
/// local modifications of mesh/Modify.h move vertices along the true CAD edges and faces.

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

}  // namespace galm::thin
