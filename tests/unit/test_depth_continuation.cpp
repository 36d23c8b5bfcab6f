// The dummies' velocity below the interface row (coupling/depth_continuation.hpp): the lower
// region's flow continued to a depth a must match potential-flow theory for a resolved wave,
// at the end walls too, and leave node-scale noise alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hywave/coupling/depth_continuation.hpp"

namespace {

using hywave::coupling::DepthContinuation;

/// Standing wave phi = cos(kx) cosh(k(z + H)) in a tank with walls at the first and last node,
/// row at z = 0: the largest error of the continued (u, w) against the exact ones at depth a,
/// over all nodes, relative to the largest exact change of u with depth. The filter's response
/// cos^(w-1)(k h / 2) on a sinusoid is divided out.
double worst_error(int nodes, double h, int mode, double H, double a, int width) {
  const double L = (nodes - 1) * h, k = mode * std::numbers::pi / L;
  Eigen::VectorXd u(nodes), w(nodes);
  for (int i = 0; i < nodes; ++i) {
    const double x = i * h;
    u[i] = -k * std::sin(k * x) * std::cosh(k * H);
    w[i] = k * std::cos(k * x) * std::sinh(k * H);
  }
  DepthContinuation dc(static_cast<std::size_t>(nodes), h, width);
  dc.prepare(u, w);
  const double gain = std::pow(std::cos(0.5 * k * h), width - 1);
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < nodes; ++i) {
    const double x = i * h;
    const double du = -k * std::sin(k * x) * (std::cosh(k * (H - a)) - std::cosh(k * H));
    const double dw = k * std::cos(k * x) * (std::sinh(k * (H - a)) - std::sinh(k * H));
    const auto n = static_cast<std::size_t>(i);
    worst = std::max({worst, std::abs(dc.du(n, a) / gain - du), std::abs(dc.dw(n, a) / gain - dw)});
    scale = std::max({scale, std::abs(du), std::abs(dw)});
  }
  return worst / scale;
}

TEST(DepthContinuation, ResolvedWaveMatchesPotentialFlowInDeepWater) {
  // 100 nodes per wavelength (the T = 1 s channel's wave has 150 at l0 = 1 cm), a = 1-3 spacings:
  // 0.13-0.69 % measured; a first-order series would miss by ~k a / 2, 9.4 % at a = 3 spacings.
  for (double a : {0.01, 0.02, 0.03})
    EXPECT_LT(worst_error(401, 0.01, 8, 2.0, a, 31), 0.012) << "a = " << a;
}

TEST(DepthContinuation, ResolvedWaveMatchesPotentialFlowInShallowerWater) {
  // k H = 0.6-1.3: the continuation uses the flow's identities, not a deep-water decay.
  for (double H : {0.1, 0.2})
    EXPECT_LT(worst_error(401, 0.01, 8, H, 0.03, 31), 0.012) << "H = " << H;
}

TEST(DepthContinuation, ShorterWaveIsStillSecondOrderAccurate) {
  // 25 nodes per wavelength, k a = 0.75: the series' error ~(k a)^2/6 = 9 % of the change
  // (12.5 % measured, with the differences' own error); a first-order series would miss by
  // ~k a / 2 = 38 %.
  const double e = worst_error(401, 0.01, 32, 2.0, 0.03, 31);
  EXPECT_GT(e, 0.02);  // the third-order term is there ...
  EXPECT_LT(e, 0.2);   // ... and no larger than the series says
}

TEST(DepthContinuation, NodeScaleNoiseKeepsTheRowsVelocity) {
  const int n = 201;
  Eigen::VectorXd u(n), w(n);
  for (int i = 0; i < n; ++i) u[i] = w[i] = (i % 2 == 0 ? 1.0 : -1.0);
  DepthContinuation dc(n, 0.01, 31);
  dc.prepare(u, w);
  // Second differences multiply it by 4/h^2 = 4e4: the low-pass must remove that entirely away
  // from the ends (at the ends the odd continuation of u is not a pure alternation).
  for (std::size_t i = 20; i + 20 < n; ++i) {
    EXPECT_NEAR(dc.du(i, 0.03), 0.0, 1e-9) << i;
    EXPECT_NEAR(dc.dw(i, 0.03), 0.0, 1e-9) << i;
  }
}

TEST(DepthContinuation, WeightZeroLeavesTheRowsVelocity) {
  const int n = 101;
  std::vector<double> weight(n, 1.0);
  for (int i = 0; i < 30; ++i) weight[static_cast<std::size_t>(i)] = 0.0;
  Eigen::VectorXd u(n), w(n);
  for (int i = 0; i < n; ++i) u[i] = std::sin(0.1 * i), w[i] = std::cos(0.1 * i);
  DepthContinuation dc(n, 0.01, 31, weight);
  dc.prepare(u, w);
  for (std::size_t i = 0; i < 30; ++i) EXPECT_EQ(dc.du(i, 0.02), 0.0);
  EXPECT_GT(std::abs(dc.du(60, 0.02)), 1e-3);
}

TEST(DepthContinuation, RefusesBadLayouts) {
  EXPECT_THROW(DepthContinuation(2, 0.01, 31), std::invalid_argument);
  EXPECT_THROW(DepthContinuation(50, 0.01, 30), std::invalid_argument);
  EXPECT_THROW(DepthContinuation(50, 0.0, 31), std::invalid_argument);
}

}  // namespace
