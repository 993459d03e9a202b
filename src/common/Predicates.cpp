#include "common/Predicates.h"

#include <mutex>

// libtet exports Shewchuk's predicates with C++ linkage (declared in tetgen.h). We declare
// the two we need here rather than include tetgen.h: TetGen's header belongs to src/volume.
void exactinit(int verbose, int noexact, int nofilter, double maxx, double maxy, double maxz);
double orient3dadapt(double* pa, double* pb, double* pc, double* pd, double permanent);

namespace galm {

namespace detail {

double orient3dAdaptive(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double permanent) {
  // exactinit sets the splitter and the error bounds B and C that orient3dadapt reads; they
  // do not depend on its box (which only sets the static filter galm does not use).
  static std::once_flag once;
  std::call_once(once, [] { ::exactinit(0, 0, 1, 1.0, 1.0, 1.0); });
  double pa[3] = {a.x(), a.y(), a.z()}, pb[3] = {b.x(), b.y(), b.z()},
         pc[3] = {c.x(), c.y(), c.z()}, pd[3] = {d.x(), d.y(), d.z()};
  return ::orient3dadapt(pa, pb, pc, pd, permanent);
}

}  // namespace detail

double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

}  // namespace galm
