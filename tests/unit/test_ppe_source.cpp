// The number-density part of the PPE source (pressure/ppe.cpp) on a block of still water: a
// particle's deficit or excess n* - n0 enters its row as relaxation / dt^2 (n* - n0) / n0, and
// pressure.near_surface_density = compression drops only the deficit of particles within re_n of
// the free surface.
#include <gtest/gtest.h>

#include <cmath>

#include "hywave/io/case.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/mps/stages.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/pressure/ppe.hpp"

using namespace hywave;

namespace {
struct Block {
  ParticleSet s;
  NeighborList nl;
  mps::ReferenceValues ref;
  std::size_t near_surface = 0;  // third layer from the top, mid-block: interior but deficient
  std::size_t deep = 0;          // in the middle of the block
};

// 30 x 20 fluid particles at rest, no walls: the top two layers (and the other edges) come out
// free surface at beta = 0.97 with re_n = 3.1 l0, the third layer interior with n* just below n0.
Block make_block() {
  Block b;
  const double l0 = 0.01;
  b.ref = mps::reference_values(l0, 3.1, 4.0);
  const int nx = 30, nz = 20;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i == nx / 2 && j == nz - 3) b.near_surface = b.s.size();
      if (i == nx / 2 && j == nz / 2) b.deep = b.s.size();
      b.s.push_back(Kind::Fluid, {i * l0, j * l0});
    }
  b.nl.build(b.s.position, b.ref.re_lap * 1.01);
  mps::update_number_density(b.s, b.nl, b.ref.re_n);
  pressure::detect_free_surface(b.s, b.ref.n0, 0.97);
  return b;
}

double source(const Block& b, std::size_t i, const std::string& near_surface_density) {
  PressureParameters p;
  p.near_surface_density = near_surface_density;
  pressure::PpeSystem sys;
  pressure::assemble_ppe(b.s, b.nl, b.ref, p, 1000.0, 0.0, 1.0e-3, sys);
  const std::int32_t r = sys.row_of[i];
  EXPECT_GE(r, 0) << "particle " << i << " has no row";
  return r >= 0 ? sys.b[std::size_t(r)] : NAN;
}
}  // namespace

TEST(PpeSource, NearSurfaceCompressionOnlyDropsTheDeficitThere) {
  Block b = make_block();
  const std::size_t i = b.near_surface, d = b.deep;
  ASSERT_FALSE(b.s.surface[i]);
  const double deficit = b.s.number_density[i] - b.ref.n0;
  ASSERT_LT(deficit, -1e-4 * b.ref.n0);  // the missing neighbours above
  ASSERT_NEAR(b.s.number_density[d], b.ref.n0, 1e-9 * b.ref.n0);
  const double weight = PressureParameters{}.relaxation / (1.0e-3 * 1.0e-3) / b.ref.n0;

  // Both sides: the deficit is a source (at rest the velocity divergence is zero).
  EXPECT_NEAR(source(b, i, "both"), weight * deficit, 1e-9 * std::abs(weight * deficit));
  EXPECT_DOUBLE_EQ(source(b, i, "compression"), 0.0);

  // An excess near the surface counts either way.
  b.s.number_density[i] = 1.01 * b.ref.n0;
  const double excess = weight * 0.01 * b.ref.n0;
  EXPECT_NEAR(source(b, i, "both"), excess, 1e-9 * excess);
  EXPECT_NEAR(source(b, i, "compression"), excess, 1e-9 * excess);

  // Away from the surface a deficit counts either way.
  b.s.number_density[d] = 0.99 * b.ref.n0;
  EXPECT_NEAR(source(b, d, "compression"), -excess, 1e-9 * excess);
  EXPECT_NEAR(source(b, d, "both"), -excess, 1e-9 * excess);
}

// mps.surface_detection = neighbor_count (pressure::keep_full_neighbourhoods_interior): a still
// block's two flagged top layers stay flagged (17 and 22 of the lattice's 28 neighbours), while an
// interior particle whose neighbours have spread (n* below beta n0, but all 28 there) is kept an
// unknown of the PPE; number density alone flags it.
TEST(SurfaceDetection, NeighbourCountKeepsSpreadInteriorParticlesAndTheCalmSurface) {
  Block b = make_block();
  ASSERT_EQ(b.ref.count0, 28);
  const int min_count = pressure::full_neighbourhood_count(b.ref, 0.85);
  ASSERT_EQ(min_count, 24);
  const int nx = 30, nz = 20;
  auto at = [&](int i, int j) { return std::size_t(j * nx + i); };
  // number density alone: the top two layers (away from the side edges) are surface, the third not
  for (int i = 5; i < nx - 5; ++i) {
    ASSERT_TRUE(b.s.surface[at(i, nz - 1)]) << i;
    ASSERT_TRUE(b.s.surface[at(i, nz - 2)]) << i;
    ASSERT_FALSE(b.s.surface[at(i, nz - 3)]) << i;
  }
  // spread the neighbours of the deep particle radially by 5 %: n* drops below 0.97 n0
  const Vec2 c = b.s.position[b.deep];
  for (std::size_t k = 0; k < b.s.size(); ++k) {
    const Vec2 d = b.s.position[k] - c;
    if (k != b.deep && norm(d) < 4.5 * b.ref.l0) b.s.position[k] = c + d * 1.05;
  }
  b.nl.build(b.s.position, b.ref.re_lap * 1.01);
  mps::update_number_density(b.s, b.nl, b.ref.re_n);
  pressure::detect_free_surface(b.s, b.ref.n0, 0.97);
  ASSERT_LT(b.s.number_density[b.deep], 0.97 * b.ref.n0);
  EXPECT_TRUE(b.s.surface[b.deep]);  // number density alone: a spurious free surface inside
  pressure::keep_full_neighbourhoods_interior(b.s, b.nl, b.ref.re_n, min_count);
  EXPECT_FALSE(b.s.surface[b.deep]);
  for (int i = 5; i < nx - 5; ++i) {
    EXPECT_TRUE(b.s.surface[at(i, nz - 1)]) << i;
    EXPECT_TRUE(b.s.surface[at(i, nz - 2)]) << i;
  }
  // the block's corners (11 neighbours) and side edges stay surface too
  EXPECT_TRUE(b.s.surface[at(0, nz - 1)]);
  EXPECT_TRUE(b.s.surface[at(0, nz / 2)]);
}
