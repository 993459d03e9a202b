// Node spacing laws of thesis section 5.8 (attrib/SpacingLaws.h): every law against
// hand-computed values (arithmetic in the comments), the thesis examples of Fig. 5.11 a-e,
// every combination of given parameters, Newton accuracy, and every error message.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iomanip>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "attrib/SpacingLaws.h"
#include "ExpectError.h"

using namespace galm::attrib;

namespace {

// Relative closeness, printed with both values on failure.
::testing::AssertionResult relClose(double actual, double expected, double rel) {
  if (std::abs(actual - expected) <= rel * std::abs(expected))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << std::setprecision(17) << actual << " expected " << expected
         << " (rel " << std::abs(actual - expected) / std::abs(expected) << " > " << rel
         << ")";
}

// Runs fn and checks it throws an input error (galm::Error) whose message contains `part`.
void expectInvalid(const std::function<void()>& fn, const std::string& part) {
  try {
    fn();
  } catch (const galm::Error& e) {
    EXPECT_EQ(e.kind(), galm::ErrorKind::Input) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << part << "\"";
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return;
  }
  ADD_FAILURE() << "no exception; expected one containing \"" << part << "\"";
}

LayerParams geo(std::optional<double> first, std::optional<double> total,
                std::optional<double> ratio, std::optional<double> count) {
  LayerParams p;
  p.first = first;
  p.total = total;
  p.ratio = ratio;
  p.count = count;
  p.law = GrowthLaw::Geometric;
  return p;
}

LayerParams withLaw(GrowthLaw law, double first, double count) {
  LayerParams p;
  p.first = first;
  p.count = count;
  p.law = law;
  return p;
}

// Independent reference for eq. 5.2: the sum t0 r^k in long double.
double referenceTotal(double t0, double r, int n) {
  long double s = 0, p = 1;
  for (int k = 0; k < n; ++k, p *= r) s += p;
  return static_cast<double>(t0 * s);
}

// Structural invariants of every resolved stack.
void expectConsistent(const LayerStack& st) {
  ASSERT_EQ(st.thickness.size(), static_cast<size_t>(st.count));
  ASSERT_GE(st.count, 1);
  EXPECT_EQ(st.thickness.front(), st.first);
  double sum = 0;
  for (double t : st.thickness) sum += t;
  EXPECT_TRUE(relClose(st.total, sum, 1e-14));
  const auto h = st.heights();
  ASSERT_EQ(h.size(), st.thickness.size());
  EXPECT_TRUE(relClose(h.back(), st.total, 1e-14));
  for (size_t k = 1; k < st.thickness.size(); ++k)
    EXPECT_GE(st.thickness[k], st.thickness[k - 1] * (1 - 1e-15)) << "layer " << k;
}

}  // namespace

TEST(SpacingLaws, Names) {
  EXPECT_STREQ(nameOf(GrowthLaw::Geometric), "geometric");
  EXPECT_STREQ(nameOf(GrowthLaw::Exponential), "exponential");
  EXPECT_STREQ(nameOf(GrowthLaw::Adaptive), "adaptive");
  EXPECT_EQ(kAdaptiveAlpha, 0.5);
}

// ---------------------------------------------------------------- geometric combinations

TEST(SpacingLaws, GeometricFirstRatioCount) {
  // t0 = 0.01, r = 1.2, n = 5: t = 0.01, 0.012, 0.0144, 0.01728, 0.020736;
  // T = 0.01 (1 + 1.2 + 1.44 + 1.728 + 2.0736) = 0.01 * 7.4416 = 0.074416.
  const LayerStack st = resolveLayers(geo(0.01, {}, 1.2, 5));
  expectConsistent(st);
  ASSERT_EQ(st.count, 5);
  const double expected[] = {0.01, 0.012, 0.0144, 0.01728, 0.020736};
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(relClose(st.thickness[k], expected[k], 1e-14)) << k;
  EXPECT_TRUE(relClose(st.total, 0.074416, 1e-14));
  EXPECT_EQ(st.ratio, 1.2);
  EXPECT_EQ(st.first, 0.01);
  // Heights: 0.01, 0.022, 0.0364, 0.05368, 0.074416.
  const double heights[] = {0.01, 0.022, 0.0364, 0.05368, 0.074416};
  const auto h = st.heights();
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(relClose(h[k], heights[k], 1e-14)) << k;
  EXPECT_TRUE(relClose(geometricTotal(0.01, 1.2, 5), 0.074416, 1e-14));
}

TEST(SpacingLaws, GeometricFirstTotalCountClosedForms) {
  // n = 2: T = t0 (1 + r) -> r = T / t0 - 1 = 0.025 / 0.01 - 1 = 1.5.
  EXPECT_TRUE(relClose(solveGeometricRatio(0.01, 0.025, 2), 1.5, 1e-14));
  // n = 3, r = 2: T = 0.01 (1 + 2 + 4) = 0.07.
  const LayerStack st = resolveLayers(geo(0.01, 0.07, {}, 3));
  expectConsistent(st);
  EXPECT_TRUE(relClose(st.ratio, 2.0, 1e-13));
  EXPECT_TRUE(relClose(st.thickness[2], 0.04, 1e-13));
  EXPECT_TRUE(relClose(st.total, 0.07, 1e-13));
}

TEST(SpacingLaws, GeometricFirstTotalRatio) {
  // Exact: t0 = 0.01, T = 0.074416, r = 1.2 -> n = log(1 + 7.4416 * 0.2) / log 1.2
  //   = log(2.48832) / log(1.2) = log(1.2^5) / log(1.2) = 5.
  EXPECT_EQ(solveGeometricCount(0.01, 0.074416, 1.2), 5);
  LayerStack st = resolveLayers(geo(0.01, 0.074416, 1.2, {}));
  expectConsistent(st);
  EXPECT_EQ(st.count, 5);
  EXPECT_TRUE(relClose(st.ratio, 1.2, 1e-12));
  // Rounded: r = 1.25 -> n = log(1 + 7.4416 * 0.25) / log 1.25 = log 2.8604 / log 1.25
  //   = 1.05096 / 0.22314 = 4.7098 -> 5 layers; t0 and T are kept, r is re-solved for
  //   n = 5, which is the 1.2 above.
  EXPECT_EQ(solveGeometricCount(0.01, 0.074416, 1.25), 5);
  st = resolveLayers(geo(0.01, 0.074416, 1.25, {}));
  expectConsistent(st);
  EXPECT_EQ(st.count, 5);
  EXPECT_TRUE(relClose(st.ratio, 1.2, 1e-12));
  EXPECT_TRUE(relClose(st.total, 0.074416, 1e-12));
  EXPECT_EQ(st.first, 0.01);
  // r = 1: n = T / t0 = 3.6 -> 4; 3.4 -> 3.
  EXPECT_EQ(solveGeometricCount(0.01, 0.036, 1.0), 4);
  EXPECT_EQ(solveGeometricCount(0.01, 0.034, 1.0), 3);
  // Rounding up past T / t0: T / t0 = 2.6, r = 1.0001 -> n = log1p(2.6e-4) / log1p(1e-4)
  //   = 2.59979 -> 3, but 3 layers of >= 0.01 exceed 0.026; the resolver drops to
  //   floor(2.6) = 2 layers, r = 2.6 - 1 = 1.6.
  EXPECT_EQ(solveGeometricCount(0.01, 0.026, 1.0001), 3);
  st = resolveLayers(geo(0.01, 0.026, 1.0001, {}));
  expectConsistent(st);
  EXPECT_EQ(st.count, 2);
  EXPECT_TRUE(relClose(st.ratio, 1.6, 1e-13));
  // T = t0: one layer whatever the ratio.
  EXPECT_EQ(solveGeometricCount(0.01, 0.01, 1.5), 1);
  st = resolveLayers(geo(0.01, 0.01, 1.5, {}));
  EXPECT_EQ(st.count, 1);
  EXPECT_EQ(st.total, 0.01);
}

TEST(SpacingLaws, GeometricAllFour) {
  // Consistent (T = 0.074416, see above): accepted, layers from t0, r, n.
  LayerStack st = resolveLayers(geo(0.01, 0.074416, 1.2, 5));
  expectConsistent(st);
  EXPECT_EQ(st.count, 5);
  EXPECT_EQ(st.ratio, 1.2);
  // Within 1e-6 relative: accepted.
  st = resolveLayers(geo(0.01, 0.074416 * (1 + 5e-7), 1.2, 5));
  EXPECT_EQ(st.count, 5);
  // Beyond: refused.
  expectInvalid([] { resolveLayers(geo(0.01, 0.074416 * (1 + 2e-6), 1.2, 5)); },
                "over-determined: first, total, ratio and count all given and inconsistent");
  expectInvalid([] { resolveLayers(geo(0.01, 0.08, 1.2, 5)); }, "give total 0.074416");
}

TEST(SpacingLaws, NotEnoughParameters) {
  const std::string msg =
      "not enough parameters: give first with ratio and count, total and count, or total and "
      "ratio";
  expectInvalid([] { resolveLayers(geo({}, {}, {}, {})); }, msg);
  expectInvalid([] { resolveLayers(geo(0.01, {}, {}, {})); }, msg);
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, {})); }, msg);
  expectInvalid([] { resolveLayers(geo(0.01, {}, {}, 5)); }, msg);
  expectInvalid([] { resolveLayers(geo(0.01, 0.1, {}, {})); }, msg);
  // The thesis requires the first layer: total + ratio + count is not enough.
  expectInvalid([] { resolveLayers(geo({}, 0.1, 1.2, 5)); }, msg);
  expectInvalid([] {
    LayerParams p;
    p.law = GrowthLaw::Exponential;
    p.first = 0.01;
    resolveLayers(p);
  }, "not enough parameters: the exponential law needs first and count");
  expectInvalid([] {
    LayerParams p;
    p.law = GrowthLaw::Adaptive;
    p.count = 5;
    resolveLayers(p, 0.3);
  }, "not enough parameters: the adaptive law needs first and count");
}

// ---------------------------------------------------------------- Newton's method

TEST(SpacingLaws, NewtonReproducesTotal) {
  // Sweep n and r, from r just above 1 to large ratios: solve r from T = sum t0 r^k, check r
  // and that T is reproduced from the solved r to 1e-12 relative.
  const int counts[] = {2, 3, 4, 5, 7, 10, 20, 50, 100};
  const double ratios[] = {1 + 1e-9, 1 + 1e-6, 1.001, 1.05, 1.2, 1.5, 2.0, 3.0, 10.0};
  for (int n : counts)
    for (double r : ratios) {
      const double t0 = 1e-3;
      const double T = referenceTotal(t0, r, n);
      const double solved = solveGeometricRatio(t0, T, n);
      EXPECT_TRUE(relClose(referenceTotal(t0, solved, n), T, 1e-12)) << "n " << n << " r " << r;
      EXPECT_TRUE(relClose(solved - 1, r - 1, 1e-6)) << "n " << n << " r " << r;
      EXPECT_TRUE(relClose(solved, r, 1e-12)) << "n " << n << " r " << r;
      const LayerStack st = resolveLayers(geo(t0, T, {}, n));
      EXPECT_TRUE(relClose(st.total, T, 1e-12)) << "n " << n << " r " << r;
    }
}

TEST(SpacingLaws, RatioOneExactly) {
  // T = n t0 -> r = 1 exactly (3 * 0.01 is not 0.03 in binary: the tolerance absorbs it).
  EXPECT_EQ(solveGeometricRatio(0.01, 0.03, 3), 1.0);
  EXPECT_EQ(solveGeometricRatio(0.01, 0.05, 5), 1.0);
  EXPECT_EQ(solveGeometricRatio(0.1, 0.7, 7), 1.0);
  const LayerStack st = resolveLayers(geo(0.01, 0.03, {}, 3));
  EXPECT_EQ(st.ratio, 1.0);
  for (double t : st.thickness) EXPECT_EQ(t, 0.01);
  EXPECT_TRUE(relClose(geometricTotal(0.01, 1.0, 3), 0.03, 1e-15));
  // Just above: T = 0.03 (1 + 1e-9). s(r) = 3 + 3d + d^2 with d = r - 1, so
  // 3d + d^2 = 3e-9 -> d = 1e-9 (d^2 negligible).
  const double r = solveGeometricRatio(0.01, 0.03 * (1 + 1e-9), 3);
  EXPECT_GT(r, 1.0);
  EXPECT_TRUE(relClose(r - 1, 1e-9, 1e-6));
}

TEST(SpacingLaws, SingleLayer) {
  EXPECT_EQ(solveGeometricRatio(0.01, 0.01, 1), 1.0);
  LayerStack st = resolveLayers(geo(0.01, 0.01, {}, 1));
  ASSERT_EQ(st.count, 1);
  EXPECT_EQ(st.thickness[0], 0.01);
  EXPECT_EQ(st.ratio, 1.0);
  // first + ratio + count, n = 1: T = t0.
  st = resolveLayers(geo(0.02, {}, 1.5, 1));
  EXPECT_EQ(st.total, 0.02);
  // count 1.4 rounds to 1.
  st = resolveLayers(geo(0.02, 0.02, {}, 1.4));
  EXPECT_EQ(st.count, 1);
  expectInvalid([] { solveGeometricRatio(0.01, 0.02, 1); },
                "one layer needs total == first, got first 0.01 and total 0.02");
  expectInvalid([] { resolveLayers(geo(0.01, 0.02, {}, 1)); }, "one layer needs total == first");
}

// ---------------------------------------------------------------- errors

TEST(SpacingLaws, Errors) {
  expectInvalid([] { resolveLayers(geo(0.02, 0.01, {}, 3)); },
                "first layer 0.02 is thicker than the total 0.01");
  expectInvalid([] { resolveLayers(geo(0.02, 0.01, 1.2, {})); },
                "first layer 0.02 is thicker than the total 0.01");
  expectInvalid([] { solveGeometricRatio(0.02, 0.01, 3); },
                "first layer 0.02 is thicker than the total 0.01");
  expectInvalid([] { solveGeometricCount(0.02, 0.01, 1.2); },
                "first layer 0.02 is thicker than the total 0.01");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, 0)); }, "count must be at least 1, got 0");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, -3)); }, "count must be at least 1, got -3");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, 0.4)); },
                "count must be at least 1, got 0.4 (rounds to 0)");
  expectInvalid([] { solveGeometricRatio(0.01, 0.1, 0); }, "count must be at least 1, got 0");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, NAN)); }, "count must be a finite number");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 1.2, 1e9)); }, "is too large");
  expectInvalid([] { resolveLayers(geo(0.01, {}, 0.9, 5)); }, "ratio must be >= 1, got 0.9");
  expectInvalid([] { resolveLayers(geo(0.01, 0.1, 0.9, {})); }, "ratio must be >= 1, got 0.9");
  expectInvalid([] { solveGeometricCount(0.01, 0.1, 0.9); }, "ratio must be >= 1, got 0.9");
  expectInvalid([] { resolveLayers(geo(0.01, {}, NAN, 5)); }, "ratio must be >= 1, got nan");
  expectInvalid([] { resolveLayers(geo(0.01, {}, INFINITY, 5)); }, "ratio must be finite");
  // T = 0.03 < n t0 = 0.04.
  expectInvalid([] { resolveLayers(geo(0.01, 0.03, {}, 4)); },
                "first + total + count need total >= count * first (ratio >= 1)");
  expectInvalid([] { solveGeometricRatio(0.01, 0.03, 4); },
                "first + total + count need total >= count * first (ratio >= 1)");
  // Non-finite or non-positive thicknesses.
  for (double bad : {0.0, -0.01, double(NAN), double(INFINITY)}) {
    expectInvalid([bad] { resolveLayers(geo(bad, {}, 1.2, 5)); },
                  "first layer thickness must be a finite positive length");
    expectInvalid([bad] { resolveLayers(geo(0.01, bad, {}, 5)); },
                  "total thickness must be a finite positive length");
    expectInvalid([bad] { solveGeometricRatio(bad, 0.1, 5); }, "first layer thickness");
    expectInvalid([bad] { solveGeometricRatio(0.01, bad, 5); }, "total thickness");
    expectInvalid([bad] { solveGeometricCount(0.01, bad, 1.2); }, "total thickness");
    expectInvalid([bad] { geometricTotal(bad, 1.2, 5); }, "first layer thickness");
  }
  // 10^400 overflows a double.
  expectInvalid([] { resolveLayers(geo(0.01, {}, 10.0, 400)); }, "layers overflow");
  expectInvalid([] { geometricTotal(0.01, 10.0, 400); }, "total overflows");
}

// ---------------------------------------------------------------- Fig. 5.11

TEST(SpacingLaws, Fig5_11a_Geometric) {
  // t0 = 0.01, n = 5 (caption); T chosen 0.074416 = 0.01 * 7.4416 -> r = 1.2 (see above).
  LayerStack st = resolveLayers(geo(0.01, 0.074416, {}, 5));
  expectConsistent(st);
  EXPECT_TRUE(relClose(st.ratio, 1.2, 1e-12));
  EXPECT_TRUE(relClose(st.thickness[4], 0.020736, 1e-12));
  // T = 0.1: 1 + r + r^2 + r^3 + r^4 = 10. r = 1.35: 1 + 1.35 + 1.8225 + 2.460375 + 3.32150625
  // = 9.954 < 10; r = 1.36: 1 + 1.36 + 1.8496 + 2.515456 + 3.42102016 = 10.146 > 10, so
  // r in (1.35, 1.36); linear interpolation 1.35 + 0.01 * 0.046 / 0.192 = 1.3524, and the
  // bisection reference is 1.3523950218323741.
  st = resolveLayers(geo(0.01, 0.1, {}, 5));
  expectConsistent(st);
  EXPECT_GT(st.ratio, 1.35);
  EXPECT_LT(st.ratio, 1.36);
  EXPECT_TRUE(relClose(st.ratio, 1.3523950218323741, 1e-12));
  EXPECT_TRUE(relClose(referenceTotal(0.01, st.ratio, 5), 0.1, 1e-12));
}

TEST(SpacingLaws, Fig5_11b_Exponential) {
  // t0 = 0.01, n = 5, t_i = t0 e^i: 0.01, 0.0271828183, 0.0738905610, 0.2008553692,
  // 0.5459815003; T = 0.01 (e^5 - 1) / (e - 1) = 0.01 * 147.4131591 / 1.7182818285
  // = 0.8579102488.
  const LayerStack st = resolveLayers(withLaw(GrowthLaw::Exponential, 0.01, 5));
  expectConsistent(st);
  ASSERT_EQ(st.count, 5);
  const double expected[] = {0.01, 0.027182818284590453, 0.07389056098930649,
                             0.20085536923187663, 0.5459815003314423};
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(relClose(st.thickness[k], expected[k], 1e-14)) << k;
  EXPECT_TRUE(relClose(st.total, 0.8579102488372159, 1e-14));
  EXPECT_TRUE(relClose(st.ratio, std::numbers::e, 1e-15));
  EXPECT_TRUE(relClose(st.thickness[4] / st.thickness[3], std::numbers::e, 1e-14));
  // Determined by t0 and n alone; grows faster than Fig. 5.11a (r = 1.2 and 1.35 there).
  EXPECT_GT(st.ratio, 1.36);
  // Count rounded: 2.5 -> 3 layers, T = 0.01 (1 + 2.7182818 + 7.3890561) = 0.1110733793.
  const LayerStack st3 = resolveLayers(withLaw(GrowthLaw::Exponential, 0.01, 2.5));
  EXPECT_EQ(st3.count, 3);
  EXPECT_TRUE(relClose(st3.total, 0.11107337927389695, 1e-14));
  // A redundant total or ratio must agree with the law.
  LayerParams p = withLaw(GrowthLaw::Exponential, 0.01, 5);
  p.total = 0.8579102488;
  EXPECT_EQ(resolveLayers(p).count, 5);
  p.total = 0.5;
  expectInvalid([p] { resolveLayers(p); },
                "over-determined: the exponential law gives total 0.8579102488");
  p.total.reset();
  p.ratio = 1.2;
  expectInvalid([p] { resolveLayers(p); }, "over-determined: the exponential law gives ratio");
  expectInvalid([] { resolveLayers(withLaw(GrowthLaw::Exponential, 0.01, 0)); },
                "count must be at least 1, got 0");
}

TEST(SpacingLaws, Fig5_11c_Adaptive) {
  // t0 = 0.01, n = 5, h_av = 0.32: alpha h = 0.16, r = (0.16 / 0.01)^(1/4) = 16^(1/4) = 2;
  // t = 0.01, 0.02, 0.04, 0.08, 0.16 (last = alpha h); T = 0.31.
  LayerStack st = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), 0.32);
  expectConsistent(st);
  EXPECT_TRUE(relClose(st.ratio, 2.0, 1e-14));
  EXPECT_TRUE(relClose(st.thickness[4], 0.16, 1e-14));
  EXPECT_TRUE(relClose(st.total, 0.31, 1e-14));
  // h_av = 0.10125: alpha h = 0.050625 = 0.01 * 5.0625 = 0.01 * 1.5^4 -> r = 1.5;
  // T = 0.01 (1 + 1.5 + 2.25 + 3.375 + 5.0625) = 0.131875. T = f(h_av) as in the caption.
  st = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), 0.10125);
  EXPECT_TRUE(relClose(st.ratio, 1.5, 1e-14));
  EXPECT_TRUE(relClose(st.total, 0.131875, 1e-14));
  // T grows with h_av.
  double previous = 0;
  for (double h : {0.03, 0.05, 0.1, 0.2, 0.4, 0.8}) {
    const LayerStack s = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), h);
    expectConsistent(s);
    EXPECT_TRUE(relClose(s.thickness.back(), 0.5 * h, 1e-13)) << h;
    EXPECT_GT(s.total, previous) << h;
    previous = s.total;
  }
  // alpha = 1: h = 0.16, t0 = 0.01, n = 5 -> r = 16^(1/4) = 2 again.
  st = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), 0.16, 1.0);
  EXPECT_TRUE(relClose(st.ratio, 2.0, 1e-14));
  // alpha h <= t0 (0.5 * 0.015 = 0.0075 < 0.01, and 0.5 * 0.02 = 0.01): uniform layers,
  // r = 1, T = 5 * 0.01.
  for (double h : {0.015, 0.02}) {
    st = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), h);
    EXPECT_EQ(st.ratio, 1.0) << h;
    EXPECT_TRUE(relClose(st.total, 0.05, 1e-15)) << h;
  }
  // One layer: r = 1, t = t0.
  st = resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 1), 0.32);
  EXPECT_EQ(st.count, 1);
  EXPECT_EQ(st.ratio, 1.0);
  EXPECT_EQ(st.total, 0.01);
  // Count rounded: 4.6 -> 5.
  EXPECT_EQ(resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 4.6), 0.32).count, 5);
  // Errors.
  for (double h : {0.0, -1.0, double(NAN), double(INFINITY)})
    expectInvalid([h] { resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), h); },
                  "the adaptive law needs a local mesh size > 0");
  expectInvalid([] { resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5)); },
                "the adaptive law needs a local mesh size > 0, got 0");
  expectInvalid([] { resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), 0.3, 0.0); },
                "alpha must be in (0, 1], got 0");
  expectInvalid([] { resolveLayers(withLaw(GrowthLaw::Adaptive, 0.01, 5), 0.3, 1.5); },
                "alpha must be in (0, 1], got 1.5");
  LayerParams p = withLaw(GrowthLaw::Adaptive, 0.01, 5);
  p.ratio = 2.0;
  EXPECT_TRUE(relClose(resolveLayers(p, 0.32).ratio, 2.0, 1e-14));
  p.ratio = 1.2;
  expectInvalid([p] { resolveLayers(p, 0.32); }, "over-determined: the adaptive law gives ratio 2");
  p.ratio.reset();
  p.total = 0.2;
  expectInvalid([p] { resolveLayers(p, 0.32); }, "over-determined: the adaptive law gives total 0.31");
}

namespace {
// Fig. 5.11d: T(x) = 0.03 + x^(1/3) e^(x^(1/3)) / (4e) (the caller evaluates expressions).
double fig5_11dTotal(double x) {
  const double u = std::cbrt(x);
  return 0.03 + u * std::exp(u) / (4 * std::numbers::e);
}
// Fig. 5.11e: t0(x) = 0.005 + x^(1/5) e^(x^(1/5)) / (50e).
double fig5_11eFirst(double x) {
  const double u = std::pow(x, 0.2);
  return 0.005 + u * std::exp(u) / (50 * std::numbers::e);
}
}  // namespace

TEST(SpacingLaws, Fig5_11d_VaryingTotal) {
  // t0 = 0.01, n = 4: 1 + r + r^2 + r^3 = T / 0.01.
  struct Case { double x, total, ratio; };
  const Case cases[] = {
      // x = 0.001: u = 0.1, T = 0.03 + 0.1 e^(0.1 - 1) / 4 = 0.03 + 0.025 * 0.4065697
      //   = 0.0401642415; just above n t0 = 0.04, so r barely above 1:
      //   3d + 3d^2 + d^3 = 0.0164242 -> d ~ 0.0054747/ (1 + ...) = 0.00273.
      {0.001, 0.04016424149351498, 1.0027323775671992},
      // x = 0.008: u = 0.2, T = 0.03 + 0.05 e^(-0.8) = 0.03 + 0.05 * 0.4493290 = 0.0524665.
      {0.008, 0.05246644820586108, 1.184130881324161},
      // x = 0.125: u = 0.5, T = 0.03 + 0.125 e^(-0.5) = 0.03 + 0.125 * 0.6065307 = 0.1058163.
      {0.125, 0.10581633246407918, 1.7059995001567632},
      // x = 1: u = 1, T = 0.03 + 1/4 = 0.28 -> r^3 + r^2 + r + 1 = 28: r = 2.6 gives 27.936,
      //   r = 2.61 gives 28.1716 -> r ~ 2.6 + 0.01 * 0.064 / 0.2356 = 2.60272; bisection
      //   reference 2.6024149797279894.
      {1.0, 0.28, 2.6024149797279894},
  };
  double previous = 1.0;
  for (const Case& c : cases) {
    const double T = fig5_11dTotal(c.x);
    EXPECT_TRUE(relClose(T, c.total, 1e-14)) << c.x;
    const LayerStack st = resolveLayers(geo(0.01, T, {}, 4));
    expectConsistent(st);
    EXPECT_EQ(st.count, 4);
    EXPECT_TRUE(relClose(st.ratio, c.ratio, 1e-12)) << c.x;
    EXPECT_TRUE(relClose(referenceTotal(0.01, st.ratio, 4), T, 1e-12)) << c.x;
    EXPECT_GT(st.ratio, previous) << c.x;  // T grows with x, so does r
    previous = st.ratio;
  }
  // x = 0: T = 0.03 < n t0 = 0.04 -- the thesis' expression is infeasible at the very end
  // of its range; the law says so rather than produce shrinking layers.
  expectInvalid([] { resolveLayers(geo(0.01, fig5_11dTotal(0.0), {}, 4)); },
                "first + total + count need total >= count * first (ratio >= 1)");
}

TEST(SpacingLaws, Fig5_11e_VaryingFirstAndCount) {
  // t0(x) above, n(x) = 5 - 3x rounded to the nearest integer (halves up), t_i = r t_{i-1}
  // with r held at 1.2 (the caption gives no total). T = t0 * s_n with s_n = sum 1.2^k:
  // s_2 = 2.2, s_3 = 3.64, s_4 = 5.368, s_5 = 7.4416.
  struct Case { double x, first; int count; double total; };
  const Case cases[] = {
      // x = 0: t0 = 0.005, n = 5, T = 0.005 * 7.4416 = 0.037208.
      {0.0, 0.005, 5, 0.037208},
      // x = 0.5: u = 0.5^0.2 = 0.8705506, t0 = 0.005 + 0.8705506 e^(-0.1294494) / 50
      //   = 0.005 + 0.8705506 * 0.8785790 / 50 = 0.0202969; n = 3.5 -> 4;
      //   T = 5.368 * 0.0202969491 = 0.1089540.
      {0.5, 0.020296949061028885, 4, 0.10895402255960308},
      // x = 0.6: n = 3.2 -> 3; t0 = 0.0213863, T = 3.64 t0 = 0.0778463.
      {0.6, 0.02138633245120217, 3, 0.0778462501223759},
      // x = 1: t0 = 0.005 + 1/50 = 0.025, n = 2, T = 0.025 * 2.2 = 0.055.
      {1.0, 0.025, 2, 0.055},
  };
  for (const Case& c : cases) {
    const double t0 = fig5_11eFirst(c.x);
    EXPECT_TRUE(relClose(t0, c.first, 1e-14)) << c.x;
    const LayerStack st = resolveLayers(geo(t0, {}, 1.2, 5 - 3 * c.x));
    expectConsistent(st);
    EXPECT_EQ(st.count, c.count) << c.x;
    EXPECT_TRUE(relClose(st.total, c.total, 1e-13)) << c.x;
  }
  // The count steps 5 -> 4 -> 3 -> 2 at x = 1/6, 1/2, 5/6 (5 - 3x = 4.5, 3.5, 2.5).
  for (double x = 0; x <= 1.0; x += 0.01) {
    const double c = 5 - 3 * x;
    const int expected = c >= 4.5 ? 5 : c >= 3.5 ? 4 : c >= 2.5 ? 3 : 2;
    EXPECT_EQ(resolveLayers(geo(fig5_11eFirst(x), {}, 1.2, c)).count, expected) << x;
  }
  // Same variation with the total of Fig. 5.11d: at x = 0, 1 + r + ... + r^4 = 0.03 / 0.005
  // = 6 (feasible: >= 5); at x = 1, n = 2, r = 0.28 / 0.025 - 1 = 10.2.
  LayerStack st = resolveLayers(geo(fig5_11eFirst(0), fig5_11dTotal(0), {}, 5));
  EXPECT_TRUE(relClose(referenceTotal(0.005, st.ratio, 5), 0.03, 1e-12));
  st = resolveLayers(geo(fig5_11eFirst(1), fig5_11dTotal(1), {}, 5 - 3.0));
  EXPECT_EQ(st.count, 2);
  EXPECT_TRUE(relClose(st.ratio, 10.2, 1e-12));
}

// ---------------------------------------------------------------- y+

TEST(SpacingLaws, FirstLayerFromYPlus) {
  // y+ = 1, Re = 1e6, L = 1: Re^(-1/7) = 10^(-6/7) = 0.1389495494;
  // Cf = 0.026 * 0.1389495494 = 0.0036126883; sqrt(Cf / 2) = sqrt(0.0018063441) = 0.0425011;
  // y = 1 * 1 / (1e6 * 0.0425011) = 2.352880e-5.
  EXPECT_TRUE(relClose(firstLayerFromYPlus(1, 1e6, 1), 2.352879860611332e-05, 1e-12));
  // Linear in y+ and L.
  EXPECT_TRUE(relClose(firstLayerFromYPlus(30, 1e6, 2), 60 * 2.352879860611332e-05, 1e-12));
  // Re = 1e7 (L = 1, y+ = 1): Re^(-1/7) = 10^-1 = 0.1, Cf = 0.0026, sqrt(0.0013) = 0.0360555,
  // y = 1 / (1e7 * 0.0360555) = 2.773501e-6.
  EXPECT_TRUE(relClose(firstLayerFromYPlus(1, 1e7, 1), 1.0 / (1e7 * std::sqrt(0.0013)), 1e-12));
  EXPECT_TRUE(relClose(firstLayerFromYPlus(1, 1e7, 1), 2.773501e-6, 1e-6));
  // The result feeds the laws as the first layer.
  const LayerStack st = resolveLayers(geo(firstLayerFromYPlus(1, 1e7, 1), {}, 1.2, 10));
  EXPECT_EQ(st.count, 10);
  for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    expectInvalid([bad] { firstLayerFromYPlus(bad, 1e6, 1); }, "y+ must be positive and finite");
    expectInvalid([bad] { firstLayerFromYPlus(1, bad, 1); },
                  "Reynolds number must be positive and finite");
    expectInvalid([bad] { firstLayerFromYPlus(1, 1e6, bad); },
                  "reference length must be a finite positive length");
  }
}
