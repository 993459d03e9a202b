#include "common/Predicates.h"

#include <mutex>

// libtet exports Shewchuk's predicates with C++ linkage (declared in tetgen.h). We declare
// the two we need here rather than include tetgen.h: TetGen's header belongs to src/volume.
void exactinit(int verbose, int noexact, int nofilter, double maxx, double maxy, double maxz);
double orient3d(double* pa, double* pb, double* pc, double* pd);

namespace galm {

namespace {
void initPredicates() {
  static std::once_flag once;
  // The bounding box only feeds TetGen's static filter, which orient3d() does not use.
  std::call_once(once, [] { ::exactinit(0, 0, 0, 1.0, 1.0, 1.0); });
}
}  // namespace

double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  initPredicates();
  double pa[3] = {a.x(), a.y(), a.z()}, pb[3] = {b.x(), b.y(), b.z()},
         pc[3] = {c.x(), c.y(), c.z()}, pd[3] = {d.x(), d.y(), d.z()};
  // Shewchuk's orient3d is positive when d lies below plane abc (abc counter-clockwise seen
  // from above), which is det[a-d, b-d, c-d] > 0 = -det[b-a, c-a, d-a]. Negate for galm's
  // convention that positive-volume tets give a positive value.
  return -::orient3d(pa, pb, pc, pd);
}

double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

}  // namespace galm
