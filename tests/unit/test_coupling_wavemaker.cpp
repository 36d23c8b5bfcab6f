// Interface filters and the plunger's motion law.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hywave/coupling/interface.hpp"
#include "hywave/wavemakers/plunger.hpp"

using namespace hywave;

namespace {
std::vector<double> sample(int n, auto f) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = f(i);
  return v;
}
}  // namespace

TEST(InterfaceFilters, BinomialRemovesTheNodeToNodeWaveAndKeepsLinearFields) {
  const int n = 41;
  std::vector<double> out(n);
  const auto saw = sample(n, [](int i) { return (i % 2 ? -1.0 : 1.0); });
  coupling::binomial(saw, 5, out);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(out[i], 0.0, 1e-14);  // also at the mirrored ends
  const auto lin = sample(n, [](int i) { return 0.3 + 0.1 * i; });
  coupling::binomial(lin, 5, out);
  for (int i = 2; i < n - 2; ++i) EXPECT_NEAR(out[i], lin[i], 1e-12);
  // A resolved wave (20 nodes per wavelength) loses only 1 - cos^4(pi/20) = 5% of its amplitude.
  const auto wave = sample(n, [](int i) { return std::cos(2 * std::numbers::pi * i / 20.0); });
  coupling::binomial(wave, 5, out);
  EXPECT_NEAR(out[20], std::pow(std::cos(std::numbers::pi / 20.0), 4), 1e-12);
}

TEST(InterfaceFilters, SavitzkyGolayIsExactForQuadratics) {
  const int n = 30;
  std::vector<double> out(n);
  const auto q = sample(n, [](int i) { return 1.0 - 0.2 * i + 0.03 * i * i; });
  coupling::savitzky_golay(q, 7, out);
  for (int i = 3; i < n - 3; ++i) EXPECT_NEAR(out[i], q[i], 1e-11) << i;
  // ... and it does not remove the node-to-node wave, which is why it is not the default.
  const auto saw = sample(n, [](int i) { return (i % 2 ? -1.0 : 1.0); });
  coupling::savitzky_golay(saw, 5, out);
  EXPECT_GT(std::abs(out[10]), 0.3);
}

TEST(InterfaceFilters, RunningAverageIsTheWindowMean) {
  const std::vector<double> v{0, 1, 2, 10, 2, 1, 0};
  std::vector<double> out(v.size());
  coupling::running_average(v, 3, out);
  EXPECT_DOUBLE_EQ(out[3], 14.0 / 3.0);
  EXPECT_DOUBLE_EQ(out[0], 2.0 / 3.0);  // mirrored across the wall: (1 + 0 + 1) / 3
}

TEST(PlungerMotion, RampedSineWithConsistentVelocity) {
  WaveMakerSpec spec;
  spec.period = 0.8;
  spec.amplitude = 0.025;
  spec.ramp_periods = 2.0;
  const wavemakers::PlungerMotion m(spec);
  EXPECT_DOUBLE_EQ(m.displacement(0.0), 0.0);
  EXPECT_DOUBLE_EQ(m.velocity(0.0), 0.0);
  EXPECT_DOUBLE_EQ(m.ramp(1.6), 1.0);
  // After the ramp: the pure sine.
  EXPECT_NEAR(m.displacement(2.0 + 0.2), 0.025 * std::sin(2 * std::numbers::pi * 2.2 / 0.8),
              1e-15);
  // velocity is the derivative of displacement, during and after the ramp.
  for (double t : {0.1, 0.7, 1.59, 1.61, 3.3}) {
    const double h = 1e-6;
    const double fd = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h);
    EXPECT_NEAR(m.velocity(t), fd, 1e-7) << t;
  }
}
