#include "layers/StarKernel.h"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

namespace galm::layers {

std::optional<Vec3> kernelCentre(const std::vector<HalfSpace>& halfSpaces, const Vec3& near, double reach) {
  // Variables x, y, z (relative to `near`, to keep the numbers small) and the depth t:
  // maximise t subject to n_k · x - t >= n_k · (p_k - near) with unit n_k, |x_i| <= reach.
  using Program = CGAL::Quadratic_program<double>;
  Program lp(CGAL::LARGER, false, 0, false, 0);
  int row = 0;
  for (const HalfSpace& h : halfSpaces) {
    const double length = h.normal.norm();
    if (!(length > 0)) return std::nullopt;
    const Vec3 n = h.normal / length;
    for (int i = 0; i < 3; ++i) lp.set_a(i, row, n[i]);
    lp.set_a(3, row, -1.0);
    lp.set_b(row, n.dot(h.point - near));
    ++row;
  }
  for (int i = 0; i < 3; ++i) {
    lp.set_l(i, true, -reach);
    lp.set_u(i, true, reach);
  }
  lp.set_l(3, true, 0.0);
  lp.set_u(3, true, reach);
  lp.set_c(3, -1.0);
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if (!s.is_optimal()) return std::nullopt;
  double v[4];
  int i = 0;
  for (auto it = s.variable_values_begin(); it != s.variable_values_end() && i < 4; ++it, ++i)
    v[i] = CGAL::to_double(*it);
  if (i < 4 || !(v[3] > 0)) return std::nullopt;
  return near + Vec3(v[0], v[1], v[2]);
}

}  // namespace galm::layers
