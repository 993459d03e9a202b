// The canonical frame of the fill's repair (CanonicalFrame.h).

#include "volume/CanonicalFrame.h"

#include "common/Normalise.h"

namespace galm::volume {

namespace {

Vec3 canonical(const Vec3& x, double factor) {
  return Vec3(canonicalCoordinate(factor * x.x()), canonicalCoordinate(factor * x.y()),
              canonicalCoordinate(factor * x.z()));
}

}  // namespace

CanonicalFrame::CanonicalFrame(mesh::Mesh& m, double factor)
    : m_(m), factor_(factor), vertices_(m.capacity(mesh::Topo::Vertex)),
      own_(size_t(vertices_)), canonical_(size_t(vertices_)) {
  for (mesh::Entity v : m_.entities(0)) {
    const size_t i = size_t(v.index);
    own_[i] = m_.point(v);
    canonical_[i] = canonical(own_[i], factor_);
    m_.setPoint(v, canonical_[i], m_.param(v));
  }
}

CanonicalFrame::~CanonicalFrame() {
  if (!restored_) restore();
}

ClosestPointFn CanonicalFrame::inFrame(ClosestPointFn closest) const {
  if (!closest) return closest;
  return [closest = std::move(closest), factor = factor_, projected = projected_](
             EntityId on, const Vec3& x, Vec3& point, Vec2& param) {
    Vec3 exact;
    if (!closest(on, x / factor, exact, param)) return false;
    point = canonical(exact, factor);
    (*projected)[Key(point.x(), point.y(), point.z())] = exact;
    return true;
  };
}

void CanonicalFrame::restore() {
  restored_ = true;
  for (mesh::Entity v : m_.entities(0)) {
    const size_t i = size_t(v.index);
    const Vec3& x = m_.point(v);
    Vec3 back = x / factor_;
    if (v.index < vertices_ && x == canonical_[i]) {
      back = own_[i];  // not moved by the repair
    } else if (m_.classification(v).dim < 3) {
      // On the model: where the projection put it, exactly (a split of a model face).
      const auto hit = projected_->find(Key(x.x(), x.y(), x.z()));
      if (hit != projected_->end()) back = hit->second;
    }
    m_.setPoint(v, back, m_.param(v));
  }
}

}  // namespace galm::volume
