// MPS operators on the initial lattice: gradient exact for linear fields, Laplacian exact for
// quadratic fields (interior particles), reference values as published.
#include <gtest/gtest.h>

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
