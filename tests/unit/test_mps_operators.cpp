// MPS operators on the initial lattice: gradient exact for linear fields, Laplacian exact for
// quadratic fields (interior particles), reference values as published.
#include <gtest/gtest.h>

#include <cmath>

#include "hywave/mps/kernel.hpp"
#include "hywave/mps/operators.hpp"

using namespace hywave;

namespace {
struct Lattice {
  std::vector<Vec2> pos;
  std::size_t centre = 0;
};
// (2m+1)^2 particles around the origin, spacing l0, slightly rotated and shifted when asked.
Lattice make_lattice(double l0, int m) {
  Lattice L;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      if (i == 0 && j == 0) L.centre = L.pos.size();
      L.pos.push_back({0.3 + i * l0, -0.2 + j * l0});
    }
  return L;
}
}  // namespace

TEST(MpsKernel, WeightFunction) {
  EXPECT_DOUBLE_EQ(mps::weight(0.5, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(mps::weight(2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(mps::weight(3.0, 2.0), 0.0);
}

TEST(MpsKernel, ReferenceValuesOfTheSquareLattice) {
  // re = 2.1 l0 reaches the 12 neighbours at distances 1, sqrt2 and 2 (in l0).
  const double l0 = 0.01;
  const auto ref = mps::reference_values(l0, 2.1, 2.1);
  const double expected_n0 = 4 * (2.1 - 1) + 4 * (2.1 / std::sqrt(2.0) - 1) + 4 * (2.1 / 2 - 1);
  EXPECT_NEAR(ref.n0, expected_n0, 1e-12);
  const double wr2 = (4 * (2.1 - 1) * 1 + 4 * (2.1 / std::sqrt(2.0) - 1) * 2 + 4 * (0.05) * 4) *
                     l0 * l0;
  EXPECT_NEAR(ref.lambda, wr2 / expected_n0, 1e-15);
  const auto ref4 = mps::reference_values(l0, 2.1, 4.0);
  EXPECT_NEAR(ref4.n0, expected_n0, 1e-12);
  EXPECT_GT(ref4.n0_lap, ref.n0_lap);
}

class OperatorExactness : public ::testing::TestWithParam<double> {};

TEST_P(OperatorExactness, GradientOfLinearAndLaplacianOfQuadraticFields) {
  const double l0 = 0.02, re_over_l0 = GetParam();
  const auto L = make_lattice(l0, 6);
  const auto ref = mps::reference_values(l0, re_over_l0, re_over_l0);
  NeighborList nl;
  nl.build(L.pos, ref.re_n * 1.01);
  auto all = [](std::size_t) { return true; };

  const double a = 1.7, b = -0.6, c0 = 3.0;
  auto lin = [&](std::size_t j) { return c0 + a * L.pos[j].x + b * L.pos[j].z; };
  const std::size_t i = L.centre;
  const Vec2 g = mps::gradient_at(i, L.pos, nl, lin, lin(i), ref.re_n, ref.n0, all);
  EXPECT_NEAR(g.x, a, 1e-10);
  EXPECT_NEAR(g.z, b, 1e-10);

  // f = Axx x^2 + Axz x z + Azz z^2 + linear: lap f = 2 Axx + 2 Azz.
  const double axx = 2.5, axz = -1.3, azz = 0.7;
  auto quad = [&](std::size_t j) {
    const Vec2 r = L.pos[j];
    return axx * r.x * r.x + axz * r.x * r.z + azz * r.z * r.z + a * r.x + b * r.z;
  };
  const double lap =
      mps::laplacian_at<double>(i, L.pos, nl, quad, ref.re_lap, ref.n0_lap, ref.lambda, all);
  EXPECT_NEAR(lap, 2 * axx + 2 * azz, 1e-8);

  // A wrong normalisation (the number density of the other radius) must be visible.
  const auto other = mps::reference_values(l0, re_over_l0 + 1.0, re_over_l0 + 1.0);
  const double wrong =
      mps::laplacian_at<double>(i, L.pos, nl, quad, ref.re_lap, other.n0_lap, other.lambda, all);
  EXPECT_GT(std::abs(wrong - (2 * axx + 2 * azz)), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Radii, OperatorExactness, ::testing::Values(2.1, 3.1, 4.0));

// The operators' blocked, vectorised visit (for_each_within) over the near list gives the very
// numbers of a plain loop over the full list (same terms, same order), on a jittered cloud whose
// neighbour counts are not multiples of the block.
TEST(MpsOperators, BlockedVisitOverTheNearListEqualsAPlainLoopBitForBit) {
  const double l0 = 0.01;
  const auto ref = mps::reference_values(l0, 2.1, 4.0);
  std::vector<Vec2> pos;
  unsigned seed = 12345;
  auto jitter = [&] {
    seed = seed * 1103515245u + 12345u;
    return (double((seed >> 8) & 0xffff) / 65535.0 - 0.5) * 0.3 * l0;
  };
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 40; ++i) pos.push_back({i * l0 + jitter(), j * l0 + jitter()});
  const double skin = 0.5 * l0;
  NeighborList nl;
  nl.build(pos, ref.re_lap + skin, ref.re_n + skin, skin);
  ASSERT_GT(nl.near_cutoff(), 0.0);
  std::vector<double> f(pos.size());
  for (std::size_t j = 0; j < pos.size(); ++j) f[j] = std::sin(3.0 * pos[j].x) + pos[j].z * pos[j].z;
  auto all = [](std::size_t) { return true; };
  auto field = [&](std::size_t j) { return f[j]; };
  for (std::size_t i = 0; i < pos.size(); ++i) {
    double n = 0.0, lap = 0.0;
    Vec2 g{0.0, 0.0};
    const double rn2 = ref.re_n * ref.re_n, rl2 = ref.re_lap * ref.re_lap;
    for (std::uint32_t j : nl.of(i)) {  // the loops the operators had
      const Vec2 d = pos[j] - pos[i];
      const double r2 = norm2(d);
      if (r2 < rn2) {
        n += ref.re_n / std::sqrt(r2) - 1.0;
        g += d * ((f[j] - f[i]) * (ref.re_n / std::sqrt(r2) - 1.0) / r2);
      }
      if (r2 < rl2) lap += (f[j] - f[i]) * (ref.re_lap / std::sqrt(r2) - 1.0);
    }
    ASSERT_EQ(mps::number_density_at(i, pos, nl, ref.re_n, all), n) << i;
    const Vec2 gg = mps::gradient_at(i, pos, nl, field, f[i], ref.re_n, ref.n0, all);
    ASSERT_EQ(gg.x, g.x * (mps::kDim / ref.n0)) << i;
    ASSERT_EQ(gg.z, g.z * (mps::kDim / ref.n0)) << i;
    ASSERT_EQ(mps::laplacian_at<double>(i, pos, nl, field, ref.re_lap, ref.n0_lap, ref.lambda, all),
              lap * (2.0 * mps::kDim / (ref.lambda * ref.n0_lap)))
        << i;
  }
}
