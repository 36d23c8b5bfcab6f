// Initial particle arrangement: counts, spacing, wall layers and the solid side.
#include <gtest/gtest.h>

#include <cmath>

#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/case_loader.hpp"

using namespace hywave;

namespace {
Case tank_case(double l0, const std::string& extra_wall = "") {
  return load_case_from_string(
      "spacing: " + std::to_string(l0) +
          "\n"
          "time: {end: 0.1}\n"
          "geometry:\n"
          "  fluid:\n"
          "    - rectangle: {x: [0.0, 1.0], z: [0.0, 2.0]}\n"
          "  walls:\n"
          "    - points: [[0, 3], [0, 0], [4, 0], [4, 3]]\n" +
          extra_wall,
      "test.yaml");
}
}  // namespace

TEST(Lattice, DamBreakColumnHasTheExpectedCounts) {
  const Case c = tank_case(0.01);
  const ParticleSet s = geometry::generate_particles(c);
  EXPECT_EQ(s.count(Kind::Fluid), 100u * 200u);
  // Wall layer: the polyline's length in spacings plus the two outer corners of the U.
  const int layers = geometry::default_wall_layers(c.mps.re_number_density, c.mps.re_laplacian);
  EXPECT_EQ(layers, 5);  // 3.1 + 1 rounded up
  EXPECT_EQ(s.count(Kind::Wall), 300u + 400u + 300u + 2u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec2 r = s.position[i];
    if (s.kind[i] == Kind::Fluid) {
      EXPECT_TRUE(r.x > 0 && r.x < 1 && r.z > 0 && r.z < 2);
    } else {
      // Solid particles lie outside the tank's interior and within `layers` spacings of it.
      EXPECT_TRUE(r.x < 0 || r.x > 4 || r.z < 0) << r.x << " " << r.z;
      EXPECT_TRUE(r.x > -layers * 0.01 && r.x < 4 + layers * 0.01 && r.z > -layers * 0.01);
    }
  }
}

TEST(Lattice, FluidSitsHalfASpacingFromTheWall) {
  const ParticleSet s = geometry::generate_particles(tank_case(0.02));
  double min_x = 1e9, min_z = 1e9;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid) {
      min_x = std::min(min_x, s.position[i].x);
      min_z = std::min(min_z, s.position[i].z);
    }
  EXPECT_NEAR(min_x, 0.01, 1e-12);
  EXPECT_NEAR(min_z, 0.01, 1e-12);
}

TEST(Lattice, ExplicitSolidSideMatchesAutomatic) {
  Case c = tank_case(0.02);
  const std::size_t n_auto = geometry::generate_particles(c).size();
  c.walls[0].solid_side = "right";  // walking down, along the floor, then up: solid on the right
  EXPECT_EQ(geometry::generate_particles(c).size(), n_auto);
  c.walls[0].solid_side = "left";  // solid inside the tank: it swallows the fluid
  const ParticleSet wrong = geometry::generate_particles(c);
  EXPECT_LT(wrong.count(Kind::Fluid), 50u * 100u);
}

TEST(Lattice, TinyBlockIsRejectedWithItsLine) {
  const std::string text =
      "spacing: 0.1\n"
      "time: {end: 0.1}\n"
      "geometry:\n"
      "  fluid:\n"
      "    - rectangle: {x: [0.0, 1.0], z: [0.0, 1.0]}\n"
      "    - rectangle: {x: [2.0, 2.01], z: [0.0, 0.01]}\n";
  const Case c = load_case_from_string(text, "tiny.yaml");
  try {
    geometry::generate_particles(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "tiny.yaml");
    EXPECT_EQ(e.line(), 6);
  }
}

TEST(Lattice, HybridChannelHasAnInterfaceRowAndAWedge) {
  const Case c = load_case_from_string(
      "spacing: 0.01\n"
      "time: {end: 0.1}\n"
      "geometry: {channel: {length: 2.0, depth: 0.5, wall_height: 0.1}}\n"
      "hybrid: true\n"
      "interface: {depth: 0.15}\n"
      "wavemaker: {period: 1.0, amplitude: 0.02, draft: 0.08, width: 0.3, top: 0.1}\n",
      "channel.yaml");
  const ParticleSet s = geometry::generate_particles(c);
  std::size_t interface_row = 0, interface_dummies = 0, wedge = 0, fluid = 0;
  double left_low = 0.0, right_low = 0.0;  // lowest fixed particle behind each end wall
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec2 r = s.position[i];
    if (s.group[i] == geometry::kFixed && r.x < 0.0) left_low = std::min(left_low, r.z);
    if (s.group[i] == geometry::kFixed && r.x > 2.0) right_low = std::min(right_low, r.z);
    if (s.group[i] == geometry::kInterfaceGroup) {
      EXPECT_TRUE(r.x > 0.0 && r.x < 2.0 && r.z < -0.15);
      if (s.kind[i] == Kind::Wall) {
        ++interface_row;
        EXPECT_NEAR(r.z, -0.155, 1e-12);
      } else {
        ++interface_dummies;
      }
    }
    if (s.group[i] == geometry::kWaveMakerGroup) ++wedge;
    if (s.kind[i] == Kind::Fluid) {
      ++fluid;
      EXPECT_GT(r.z, -0.15);  // particles only above the interface
      // none inside the wedge: above the line from the apex (0, -0.08) to (0.3, 0.1)
      EXPECT_FALSE(r.x < 0.3 && r.z > -0.08 + 0.6 * r.x + 1e-9) << r.x << " " << r.z;
    }
  }
  // The end walls reach below the row's dummies (5 layers, down to z = -0.2) by half the
  // interface depth, so that the row can sink at a wall without opening a gap round the wall's
  // lower end (lattice.cpp, hybrid_end_wall_low): their lowest lattice row is z = -0.275.
  EXPECT_NEAR(left_low, -0.275, 1e-9);
  EXPECT_NEAR(right_low, -0.275, 1e-9);
  EXPECT_EQ(interface_row, 200u);  // one per spacing along the 2 m interface
  EXPECT_EQ(interface_dummies, 200u * 4u);  // the remaining layers below it
  EXPECT_GT(wedge, 30u);
  // 15 rows of 200 above the interface, less what the wedge displaces below z = 0: a triangle
  // 0.08 m deep and 0.133 m wide, 0.0053 m^2, about 53 lattice points.
  EXPECT_LT(fluid, 3000u);
  EXPECT_GT(fluid, 3000u - 80u);

  // The same case without the hybrid: particles to the bottom and no interface group.
  Case pure = c;
  pure.hybrid = false;
  const ParticleSet p = geometry::generate_particles(pure);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NE(p.group[i], geometry::kInterfaceGroup);
  EXPECT_GT(p.count(Kind::Fluid), 200u * 50u - 80u);
}

TEST(Lattice, PistonPaddleReplacesTheLeftWallAndItsFloorReachesBehindIt) {
  // Stroke 0.06 m: the paddle travels 0.03 m either way; 5 layers (re = 3.1 l0) of 0.01 m.
  const std::string base =
      "spacing: 0.01\n"
      "time: {end: 0.1}\n"
      "geometry: {channel: {length: 2.0, depth: 0.4, wall_height: 0.1}}\n"
      "interface: {depth: 0.15}\n";
  for (const bool hybrid : {false, true}) {
    const Case c = load_case_from_string(
        base + (hybrid ? "hybrid: true\n" : "") + "wavemaker: {type: piston, period: 1.0, stroke: 0.06}\n",
        "piston.yaml");
    const ParticleSet s = geometry::generate_particles(c);
    const double floor = hybrid ? -0.15 : -0.4;
    std::size_t paddle_wall = 0, paddle = 0;
    double floor_x_min = 1.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Vec2 r = s.position[i];
      if (s.group[i] == geometry::kWaveMakerGroup) {
        ++paddle;
        EXPECT_TRUE(r.x < 0.0 && r.x > -0.05 && r.z > floor && r.z < 0.1) << r.x << " " << r.z;
        if (s.kind[i] == Kind::Wall) {
          ++paddle_wall;
          EXPECT_NEAR(r.x, -0.005, 1e-12);
        }
      }
      // Nothing fixed on the left above the floor: the paddle is the whole left wall there.
      if (s.group[i] == geometry::kFixed && r.x < 0.0) EXPECT_LT(r.z, floor) << r.x << " " << r.z;
      const bool floor_group = hybrid ? s.group[i] == geometry::kInterfaceGroup
                                      : s.group[i] == geometry::kFixed && r.z < floor;
      if (floor_group) floor_x_min = std::min(floor_x_min, r.x);
      if (s.kind[i] == Kind::Fluid) EXPECT_GT(r.x, 0.0);
    }
    const int rows = hybrid ? 25 : 50;  // from z = -d (or -h) to the wall top 0.1 m
    EXPECT_EQ(paddle_wall, static_cast<std::size_t>(rows)) << hybrid;
    EXPECT_EQ(geometry::default_wall_layers(3.1, 3.1), 5);
    EXPECT_EQ(paddle, 5u * rows) << hybrid;
    // The floor under the paddle reaches its travel (0.03 m) plus the layers (0.05 m) behind x = 0.
    EXPECT_LT(floor_x_min, -0.08) << hybrid;
  }
}
