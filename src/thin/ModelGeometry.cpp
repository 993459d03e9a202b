#include "thin/ModelGeometry.h"

#include "common/Check.h"

namespace galm::thin {

Vec3 ModelGeometry::point(EntityId on, const Vec2& param) const {
  GALM_CHECK(on.dim == 1 || on.dim == 2, "only model edges and faces have parameters");
  return on.dim == 1 ? model_.edgePoint(on.tag, param.x()) : model_.facePoint(on.tag, param);
}

Vec2 ModelGeometry::period(EntityId on) const {
  model::ParamRange r = model_.paramRange(on);
  return Vec2(r.periodic[0] ? r.period.x() : 0.0, r.periodic[1] ? r.period.y() : 0.0);
}

std::pair<Vec3, Vec2> closestOnEntity(const model::Model& model, EntityId on, const Vec3& x) {
  if (on.dim == 2) {
    model::ClosestPoint c = model.closestPointOnFace(on.tag, x);
    return {c.point, c.param};
  }
  if (on.dim == 1) {
    model::ClosestPoint c = model.closestPointOnEdge(on.tag, x);
    return {c.point, c.param};
  }
  return {x, Vec2::Zero()};
}

}  // namespace galm::thin
