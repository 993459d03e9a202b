#include "attrib/SpacingLaws.h"

// Node spacing laws of thesis section 5.8. The formulas, the accepted parameter combinations
// and the reading chosen for the exponential law are documented in docs/spacing-laws.md;
// the comments here say why the code does what it does.

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include "common/Error.h"

namespace galm::attrib {

const char* nameOf(GrowthLaw law) {
  switch (law) {
    case GrowthLaw::Geometric: return "geometric";
    case GrowthLaw::Exponential: return "exponential";
    case GrowthLaw::Adaptive: return "adaptive";
  }
  return "geometric";
}

std::vector<double> LayerStack::heights() const {
  std::vector<double> h;
  h.reserve(thickness.size());
  double sum = 0;
  for (double t : thickness) h.push_back(sum += t);
  return h;
}

namespace {

// Ten significant digits: enough to show why two values differ by more than the 1e-6
// consistency tolerance, while 0.02 still prints as "0.02".
std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The laws' arguments come from an attribute file: a bad combination is an input error.
[[noreturn]] void fail(const std::string& why) { throw Error(ErrorKind::Input, why); }

bool close(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

double checkLength(const char* what, double v) {
  if (!std::isfinite(v) || v <= 0)
    fail(std::string(what) + " must be a finite positive length, got " + num(v));
  return v;
}

double checkRatio(double r) {
  // NaN fails r >= 1 and lands here too; +inf is rejected separately.
  if (!(r >= 1)) fail("ratio must be >= 1, got " + num(r));
  if (!std::isfinite(r)) fail("ratio must be finite, got " + num(r));
  return r;
}

int checkCount(int n) {
  if (n < 1) fail("count must be at least 1, got " + std::to_string(n));
  if (n > kMaxLayerCount)
    fail("count " + std::to_string(n) + " is too large (at most " +
         std::to_string(kMaxLayerCount) + ")");
  return n;
}

// The thesis rounds a spatially varying count to the nearest integer; halves round away
// from zero (3.5 -> 4), which std::llround does.
int roundCount(double c) {
  if (!std::isfinite(c)) fail("count must be a finite number, got " + num(c));
  if (std::abs(c) > 2.0 * kMaxLayerCount)
    fail("count " + num(c) + " is too large (at most " + std::to_string(kMaxLayerCount) + ")");
  const long long n = std::llround(c);
  if (n < 1) {
    if (c == static_cast<double>(n)) fail("count must be at least 1, got " + num(c));
    fail("count must be at least 1, got " + num(c) + " (rounds to " + std::to_string(n) + ")");
  }
  return checkCount(static_cast<int>(n));
}

// s(r) = 1 + r + ... + r^(n-1) and s'(r) by Horner's scheme. All terms are positive, so
// there is no cancellation near r = 1 (where the closed form (r^n - 1)/(r - 1) loses every
// digit) and the relative error stays at a few n * eps.
void series(double r, int n, double& s, double& ds) {
  s = 1;
  ds = 0;
  for (int k = 1; k < n; ++k) {
    ds = ds * r + s;
    s = s * r + 1;
  }
}

double seriesSum(double r, int n) {
  double s, ds;
  series(r, n, s, ds);
  return s;
}

// t_k = t0 r^k. pow rather than repeated multiplication, so the last layer carries one
// rounding error, not n.
LayerStack geometricStack(double first, double ratio, int count) {
  LayerStack st;
  st.first = first;
  st.ratio = ratio;
  st.count = count;
  st.thickness.resize(count);
  double sum = 0;
  for (int k = 0; k < count; ++k) sum += st.thickness[k] = first * std::pow(ratio, k);
  if (!std::isfinite(sum))
    fail("layers overflow: first " + num(first) + " with ratio " + num(ratio) + " over " +
         std::to_string(count) + " layers");
  st.total = sum;
  return st;
}

// For the laws that derive the total (and ratio) themselves, a user-given value is
// redundant: accept it when it agrees, refuse it otherwise rather than silently ignore it.
void checkDerived(const LayerParams& p, const LayerStack& st, const char* law) {
  if (p.total && !close(*p.total, st.total, kConsistencyTolerance))
    fail(std::string("over-determined: the ") + law + " law gives total " + num(st.total) +
         " from first and count, not " + num(*p.total));
  if (p.ratio && !close(*p.ratio, st.ratio, kConsistencyTolerance))
    fail(std::string("over-determined: the ") + law + " law gives ratio " + num(st.ratio) +
         " from first and count, not " + num(*p.ratio));
}

LayerStack resolveGeometric(const LayerParams& p) {
  const char* notEnough =
      "not enough parameters: give first with ratio and count, total and count, or total "
      "and ratio";
  if (!p.first) fail(notEnough);
  const double t0 = *p.first;
  if (p.ratio && p.count) {
    const int n = roundCount(*p.count);
    LayerStack st = geometricStack(t0, *p.ratio, n);
    // All four: the given t0, r and n define the layers; T must agree with them.
    if (p.total && !close(st.total, *p.total, kConsistencyTolerance))
      fail("over-determined: first, total, ratio and count all given and inconsistent "
           "(first " + num(t0) + ", ratio " + num(*p.ratio) + " and count " +
           std::to_string(n) + " give total " + num(st.total) + ", not " + num(*p.total) +
           ")");
    return st;
  }
  if (p.total && p.count) {
    const int n = roundCount(*p.count);
    return geometricStack(t0, solveGeometricRatio(t0, *p.total, n), n);
  }
  if (p.total && p.ratio) {
    const double T = *p.total;
    int n = solveGeometricCount(t0, T, *p.ratio);
    // The real-valued count is rounded, so t0, T and r cannot all hold. t0 (set by the
    // wall resolution, e.g. y+) and T (set by the geometry and the isotropic mesh) are kept
    // exactly; r is re-solved for the rounded n and lands close to the given one. Rounding
    // up can ask for more layers than T / t0 (only possible for r very close to 1): then n
    // drops to floor(T / t0), the most layers that fit with r >= 1.
    const double fit = std::floor(T / t0 * (1 + 1e-12));
    if (n > fit) n = static_cast<int>(fit);
    return geometricStack(t0, solveGeometricRatio(t0, T, n), n);
  }
  fail(notEnough);
}

}  // namespace

double geometricTotal(double first, double ratio, int count) {
  checkLength("first layer thickness", first);
  checkRatio(ratio);
  checkCount(count);
  const double T = first * seriesSum(ratio, count);
  if (!std::isfinite(T))
    fail("total overflows: first " + num(first) + " with ratio " + num(ratio) + " over " +
         std::to_string(count) + " layers");
  return T;
}

double solveGeometricRatio(double first, double total, int count) {
  checkLength("first layer thickness", first);
  checkLength("total thickness", total);
  checkCount(count);
  if (count == 1) {
    // One layer is t0 whatever r is; T must be t0 (to the consistency tolerance).
    if (close(total, first, kConsistencyTolerance)) return 1.0;
    if (first > total)
      fail("first layer " + num(first) + " is thicker than the total " + num(total));
    fail("one layer needs total == first, got first " + num(first) + " and total " +
         num(total));
  }
  if (first > total)
    fail("first layer " + num(first) + " is thicker than the total " + num(total));
  const int n = count;
  const double S = total / first;  // target s(r) = sum of r^k, k < n
  // T = n t0 (to rounding noise: 3 * 0.01 != 0.03 in binary) means uniform layers; return
  // exactly 1 rather than whatever Newton would make of a residual of a few ulps.
  if (close(S, n, 1e-12)) return 1.0;
  if (S < n)
    fail("first + total + count need total >= count * first (ratio >= 1): total " +
         num(total) + " < " + std::to_string(n) + " * " + num(first));

  // s(r) is increasing and convex on r >= 1 (positive coefficients), so Newton started to
  // the right of the root decreases monotonically onto it without overshoot. Both bounds
  // below are above the root:
  //   s(r) >= r^(n-1)                  -> r <= S^(1/(n-1))
  //   s(r) >= n + n(n-1)/2 (r-1)       -> r <= 1 + 2 (S-n) / (n (n-1))
  // the second is tight near r = 1 (T just above n t0), the first for large T.
  // A lower bound for the bracket: s(r) <= n r^(n-1) -> r >= (S/n)^(1/(n-1)).
  const double nm1 = n - 1.0;
  double hi = std::min(std::pow(S, 1.0 / nm1), 1.0 + 2.0 * (S - n) / (n * nm1));
  double lo = std::max(1.0, std::pow(S / n, 1.0 / nm1));
  if (hi < lo) hi = lo;  // only through rounding of the bounds
  hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
  double r = hi;
  // Safeguard: any Newton step leaving the bracket (rounding near convergence, or a flat
  // derivative) is replaced by bisection, so 200 iterations are far more than enough
  // (bisection alone narrows a bracket of width <= S to an ulp in about 1100 steps of
  // the worst case, but Newton converges quadratically in < 10 from this start).
  for (int it = 0; it < 200; ++it) {
    double s, ds;
    series(r, n, s, ds);
    const double g = s - S;
    if (g == 0) return r;
    if (g > 0) hi = r; else lo = r;
    double next = r - g / ds;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    // Converged when the step is below 1e-15 relative (well inside the 1e-12 contract),
    // or the bracket has closed to adjacent doubles.
    if (std::abs(next - r) <= 1e-15 * r || hi - lo <= 4 * std::numeric_limits<double>::epsilon() * hi) {
      r = next;
      break;
    }
    r = next;
  }
  return r;
}

int solveGeometricCount(double first, double total, double ratio) {
  checkLength("first layer thickness", first);
  checkLength("total thickness", total);
  checkRatio(ratio);
  if (first > total)
    fail("first layer " + num(first) + " is thicker than the total " + num(total));
  const double S = total / first;
  // Eq. 5.3 inverted: r^n = 1 + S (r - 1), n = log(1 + S (r-1)) / log(r); log1p keeps it
  // accurate for r near 1, and r = 1 exactly is the limit n = S.
  const double d = ratio - 1;
  const double n = d == 0 ? S : std::log1p(S * d) / std::log1p(d);
  return roundCount(std::max(n, 1.0));
}

LayerStack resolveLayers(const LayerParams& params, double localMeshSize, double alpha) {
  // Validate every given value first, so the message names the bad value rather than a
  // consequence of it.
  if (params.first) checkLength("first layer thickness", *params.first);
  if (params.total) checkLength("total thickness", *params.total);
  if (params.ratio) checkRatio(*params.ratio);
  if (params.count) roundCount(*params.count);
  if (params.first && params.total && *params.first > *params.total &&
      !(params.count && roundCount(*params.count) == 1 &&
        close(*params.total, *params.first, kConsistencyTolerance)))
    fail("first layer " + num(*params.first) + " is thicker than the total " +
         num(*params.total));

  switch (params.law) {
    case GrowthLaw::Geometric: return resolveGeometric(params);

    case GrowthLaw::Exponential: {
      // Eqs. 5.4-5.6 raise the first layer thickness (a length) to powers, which depends
      // on the unit of length: t0 = 0.01 m gives layers shrinking as 0.01^k, the same t0 as
      // 10 mm layers growing as 10^k. The closest sound reading keeps the structure of
      // eqs. 5.5-5.6 -- a geometric series whose base depends on nothing but the law --
      // with the dimensionless base of the exponential, e:
      //   t_i = t0 e^i,  T = t0 (e^n - 1) / (e - 1).
      // It is determined by t0 and n alone, as the thesis requires, and grows much faster
      // than the user ratios of the geometric law (r = e = 2.718), the shape of Fig. 5.11b.
      // docs/spacing-laws.md lists the readings rejected.
      if (!params.first || !params.count)
        fail("not enough parameters: the exponential law needs first and count");
      LayerStack st =
          geometricStack(*params.first, std::numbers::e, roundCount(*params.count));
      checkDerived(params, st, "exponential");
      return st;
    }

    case GrowthLaw::Adaptive: {
      if (!params.first || !params.count)
        fail("not enough parameters: the adaptive law needs first and count");
      if (!std::isfinite(localMeshSize) || localMeshSize <= 0)
        fail("the adaptive law needs a local mesh size > 0, got " + num(localMeshSize));
      if (!std::isfinite(alpha) || alpha <= 0 || alpha > 1)
        fail("alpha must be in (0, 1], got " + num(alpha));
      const double t0 = *params.first;
      const int n = roundCount(*params.count);
      // Last layer t_{n-1} = t0 r^(n-1) = alpha h  ->  r = (alpha h / t0)^(1/(n-1)).
      // When alpha h <= t0 the isotropic mesh is already as fine as the first layer; a
      // ratio < 1 would make layers shrink away from the wall, so the layers stay uniform
      // (r = 1) instead of failing: the size varies over the surface and a throw would
      // abort the whole mesh for one fine spot. A single layer has no ratio (r = 1).
      const double target = alpha * localMeshSize;
      const double r = (n == 1 || target <= t0) ? 1.0 : std::pow(target / t0, 1.0 / (n - 1));
      LayerStack st = geometricStack(t0, r, n);
      checkDerived(params, st, "adaptive");
      return st;
    }
  }
  fail("unknown growth law");
}

double firstLayerFromYPlus(double yPlus, double reynolds, double referenceLength) {
  if (!std::isfinite(yPlus) || yPlus <= 0) fail("y+ must be positive and finite, got " + num(yPlus));
  if (!std::isfinite(reynolds) || reynolds <= 0)
    fail("Reynolds number must be positive and finite, got " + num(reynolds));
  checkLength("reference length", referenceLength);
  // y+ = y u_tau / nu with u_tau = U sqrt(Cf / 2) (wall shear tau_w = Cf rho U^2 / 2) and
  // nu = U L / Re, so y = y+ nu / u_tau = y+ L / (Re sqrt(Cf / 2)); Cf from White's
  // turbulent flat-plate correlation Cf = 0.026 Re^(-1/7) evaluated at Re_L.
  const double cf = 0.026 * std::pow(reynolds, -1.0 / 7.0);
  return yPlus * referenceLength / (reynolds * std::sqrt(0.5 * cf));
}

}  // namespace galm::attrib
