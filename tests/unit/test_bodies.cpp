// Unit tests of rigid bodies (bodies/rigid_body.hpp) and their case keys: polygon mass
// properties, the loader's body defaults and refusals, rigid particle motion, the pressure
// integral on the hull, forced motion and moorings.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hywave/bodies/rigid_body.hpp"
#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/geometry/polygon.hpp"
#include "hywave/io/case_loader.hpp"

using namespace hywave;

namespace {

std::string tank_with(const std::string& body) {
  return "spacing: 0.01\n"
         "time: {end: 0.1}\n"
         "geometry:\n"
         "  channel: {length: 1.2, depth: 0.3, wall_height: 0.15}\n"
         "bodies:\n" +
         body;
}

void expect_input_error(const std::string& text, const std::string& key, const std::string& what) {
  try {
    load_case_from_string(text, "case.yaml");
    ADD_FAILURE() << "no error; expected " << key << ": " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
}

/// The particles of case c and its first body, attached to them.
struct BodyOnLattice {
  ParticleSet s;
  bodies::RigidBody body;
  explicit BodyOnLattice(const Case& c)
      : s(geometry::generate_particles(c)),
        body(c.bodies[0], geometry::kBodyGroupBase, 1000.0, c.spacing) {
    body.attach(s);
  }
};

}  // namespace

TEST(BodyGeometry, AreaPropertiesOfRectangleAndTriangle) {
  // Rectangle 0.3 x 0.1: centroid at its centre, polar moment A (b^2 + h^2) / 12.
  const std::vector<Vec2> rect{{1.0, -0.05}, {1.3, -0.05}, {1.3, 0.05}, {1.0, 0.05}};
  const auto r = geometry::area_properties(rect);
  EXPECT_NEAR(r.area, 0.03, 1e-14);
  EXPECT_NEAR(r.centroid.x, 1.15, 1e-12);
  EXPECT_NEAR(r.centroid.z, 0.0, 1e-12);
  EXPECT_NEAR(r.polar_moment, 0.03 * (0.09 + 0.01) / 12.0, 1e-14);
  // Clockwise right triangle with legs a = 0.6 (x), b = 0.3 (z): centroid at (a/3, b/3),
  // polar moment about the centroid A (a^2 + b^2) / 18.
  const std::vector<Vec2> tri{{0.0, 0.0}, {0.0, 0.3}, {0.6, 0.0}};
  const auto t = geometry::area_properties(tri);
  EXPECT_NEAR(t.area, 0.09, 1e-14);
  EXPECT_NEAR(t.centroid.x, 0.2, 1e-12);
  EXPECT_NEAR(t.centroid.z, 0.1, 1e-12);
  EXPECT_NEAR(t.polar_moment, 0.09 * (0.36 + 0.09) / 18.0, 1e-14);
}

TEST(BodyCase, UniformBodyMassPropertiesAndDefaults) {
  const Case c = load_case_from_string(
      tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"
                "    density: 500\n"
                "    motion: {sway: fixed}\n"
                "    moorings: [{attachment: [0.5, 0.0], anchor: [0.1, 0.0], stiffness: 20}]\n"),
      "case.yaml");
  ASSERT_EQ(c.bodies.size(), 1u);
  const BodySpec& b = c.bodies[0];
  EXPECT_EQ(b.name, "body0");
  EXPECT_NEAR(b.mass, 500 * 0.02, 1e-12);
  EXPECT_NEAR(b.center_of_gravity.x, 0.6, 1e-12);
  EXPECT_NEAR(b.inertia, 10.0 * (0.04 + 0.01) / 12.0, 1e-12);
  EXPECT_EQ(b.sway.mode, "fixed");
  EXPECT_EQ(b.heave.mode, "free");
  ASSERT_EQ(b.moorings.size(), 1u);
  EXPECT_EQ(b.moorings[0].stiffness, 20.0);
  // The resolved case reads back to the same body.
  const Case again = load_case_from_string(resolved_case_yaml(c), "resolved.yaml");
  ASSERT_EQ(again.bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(again.bodies[0].mass, b.mass);
  EXPECT_DOUBLE_EQ(again.bodies[0].inertia, b.inertia);
  EXPECT_EQ(again.bodies[0].sway.mode, "fixed");
  EXPECT_EQ(again.bodies[0].moorings.size(), 1u);
}

TEST(BodyCase, RefusesImpossibleBodies) {
  expect_input_error(tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"
                               "    density: 500\n    mass: 3\n"),
                     "bodies[0].mass", "not both");
  expect_input_error(tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"),
                     "bodies[0]", "give 'density' or 'mass'");
  expect_input_error(tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"
                               "    density: 500\n    motion: {heave: forced}\n"),
                     "bodies[0].forced", "give forced.heave");
  expect_input_error(tank_with("  - rectangle: {x: [1.0, 1.3], z: [-0.05, 0.05]}\n"
                               "    density: 500\n"),
                     "bodies[0].hull", "end walls");
  expect_input_error(tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.35, 0.05]}\n"
                               "    density: 500\n"),
                     "bodies[0].hull", "bottom");
  expect_input_error(tank_with("  - hull: [[0.5, 0], [0.7, 0], [0.5, 0.1], [0.7, 0.1]]\n"
                               "    density: 500\n"),
                     "bodies[0].hull", "self-intersecting");
  expect_input_error(tank_with("  - {name: a, rectangle: {x: [0.3, 0.5], z: [-0.05, 0.05]}, "
                               "density: 500}\n"
                               "  - {name: b, rectangle: {x: [0.51, 0.7], z: [-0.05, 0.05]}, "
                               "density: 500}\n"),
                     "bodies[1].hull", "overlaps body 'a'");
  expect_input_error(tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"
                               "    density: 500\n    motion: {roll: wobbly}\n"),
                     "bodies[0].motion.roll", "free");
}

TEST(RigidBody, MovesItsParticlesRigidlyAndForcedMotionFollowsItsLaw) {
  Case c = load_case_from_string(
      tank_with("  - rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n"
                "    density: 500\n"
                "    motion: {sway: fixed, heave: forced, roll: forced}\n"
                "    forced:\n"
                "      heave: {amplitude: 0.02, period: 0.8, ramp_periods: 0}\n"
                "      roll: {amplitude: 0.1, period: 1.0, phase: 0.5, ramp_periods: 0}\n"),
      "case.yaml");
  BodyOnLattice lattice(c);
  auto& [s, body] = lattice;
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.group[i] == geometry::kBodyGroupBase) mine.push_back(i);
  ASSERT_GT(mine.size(), 50u);
  const auto before = s.position;
  const double t = 0.3, dt = 1e-3;
  body.move(t, dt, s);
  EXPECT_NEAR(body.position().z, 0.02 * std::sin(2 * std::numbers::pi * t / 0.8), 1e-12);
  EXPECT_NEAR(body.angle(), 0.1 * std::sin(2 * std::numbers::pi * t + 0.5), 1e-12);
  EXPECT_NEAR(body.velocity().z, 0.02 * 2 * std::numbers::pi / 0.8 *
                                     std::cos(2 * std::numbers::pi * t / 0.8), 1e-12);
  // Distances between body particles are kept; fluid particles are not touched.
  for (std::size_t k = 1; k < mine.size(); k += 7) {
    const std::size_t i = mine[0], j = mine[k];
    EXPECT_NEAR(norm(s.position[i] - s.position[j]), norm(before[i] - before[j]), 1e-12);
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid) ASSERT_EQ(s.position[i], before[i]);
  // Particle velocities are the rigid velocity field: v = V + omega x (r - r_G).
  for (std::size_t i : mine) {
    const Vec2 d = s.position[i] - body.position();
    const Vec2 v = body.velocity() + Vec2{-body.angular_velocity() * d.z,
                                          body.angular_velocity() * d.x};
    ASSERT_NEAR(norm(s.velocity[i] - v), 0.0, 1e-12);
  }
}

TEST(RigidBody, HydrostaticPressureGivesArchimedesAndNoMoment) {
  // A box entirely under water: with the wall particles' pressure rho g (-z), the hull integral
  // is rho g times the hull's area, upward, with no horizontal force and no moment about the
  // centroid; a wrong normal, segment length or hydrostatic carry breaks it.
  Case c = load_case_from_string(
      tank_with("  - hull: [[0.5, -0.2], [0.7, -0.2], [0.72, -0.1], [0.48, -0.1]]\n"
                "    density: 700\n"),
      "case.yaml");
  BodyOnLattice lattice(c);
  auto& [s, body] = lattice;
  std::vector<double> p(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) p[i] = 9810.0 * -s.position[i].z;
  Vec2 f;
  double m = 0.0;
  body.pressure_loads(s, p, 9.81, 3.1 * c.spacing, true, f, m);
  const double area = geometry::area_properties(c.bodies[0].hull).area;  // trapezium
  EXPECT_NEAR(f.z, 9810.0 * area, 1e-9 * 9810.0 * area);
  EXPECT_NEAR(f.x, 0.0, 1e-9 * f.z);
  // Moment of buoyancy about the centre of gravity (the centroid, uniform body): zero.
  EXPECT_NEAR(m, 0.0, 1e-9 * f.z * 0.1);
  // A uniform pressure on a closed hull has no resultant at all.
  std::fill(p.begin(), p.end(), 1234.0);
  body.pressure_loads(s, p, 0.0, 3.1 * c.spacing, true, f, m);
  EXPECT_NEAR(norm(f), 0.0, 1e-9 * 1234.0);
}

TEST(RigidBody, MooringSpringPullsBackAndPretensionsCancel) {
  // Two opposite lines with pretension 5 N/m and stiffness 40 N/m each: at an offset dx the net
  // force is -80 dx, the pretensions cancel; a free body accelerates accordingly (no fluid).
  Case c = load_case_from_string(
      tank_with("  - rectangle: {x: [0.5, 0.7], z: [0.02, 0.1]}\n"
                "    mass: 4\n"
                "    motion: {heave: fixed, roll: fixed}\n"
                "    initial: {offset: [0.01, 0]}\n"
                "    moorings:\n"
                "      - {attachment: [0.5, 0.06], anchor: [0.1, 0.06], stiffness: 40, "
                "pretension: 5}\n"
                "      - {attachment: [0.7, 0.06], anchor: [1.1, 0.06], stiffness: 40, "
                "pretension: 5, damping: 2}\n"),
      "case.yaml");
  BodyOnLattice lattice(c);
  auto& [s, body] = lattice;
  for (auto& f : s.surface) f = 1;  // dry: no fluid load
  const double dt = 1e-3;
  body.update(s, 9.81, 0.031, dt, dt);
  EXPECT_NEAR(body.loads().mooring_x, -80.0 * 0.01, 1e-12);
  EXPECT_NEAR(body.loads().mooring_moment, 0.0, 1e-12);  // lines at the height of G
  EXPECT_NEAR(body.velocity().x, -80.0 * 0.01 / 4.0 * dt, 1e-12);
  EXPECT_EQ(body.velocity().z, 0.0);  // heave fixed: gravity does not move it
}

TEST(BodyGeometry, ClipBelowKeepsTheSubmergedPart) {
  // A square [0, 1] x [-0.6, 0.4] cut at z = 0: the part below is 1 x 0.6.
  const std::vector<Vec2> sq{{0, -0.6}, {1, -0.6}, {1, 0.4}, {0, 0.4}};
  const auto wet = geometry::clip_below(sq, 0.0);
  EXPECT_NEAR(geometry::area_properties(wet).area, 0.6, 1e-14);
  EXPECT_NEAR(geometry::area_properties(wet).centroid.z, -0.3, 1e-14);
  EXPECT_TRUE(geometry::clip_below(sq, -1.0).empty());
  EXPECT_NEAR(geometry::area_properties(geometry::clip_below(sq, 2.0)).area, 1.0, 1e-14);
}

TEST(BodyGeometry, HullEdgeOnALatticeRowKeepsItsWallRow) {
  // Edges at z = -0.09 and 0.01 lie between lattice rows ((j + 1/2) l0, l0 = 0.01 m); edges at
  // -0.085 and 0.015 run through rows. Either way the hull's bottom has a row of wall particles
  // (the first floating_greenwater run lost it to rounding and sank), and check names the edges.
  const std::pair<const char*, std::size_t> cases[] = {{"[-0.09, 0.01]", 0}, {"[-0.085, 0.015]", 2}};
  for (const auto& [z, edges_on_rows] : cases) {
    SCOPED_TRACE(z);
    const Case c = load_case_from_string(
        tank_with(std::string("  - {rectangle: {x: [0.5, 0.7], z: ") + z + "}, density: 900}\n"),
        "case.yaml");
    const ParticleSet s = geometry::generate_particles(c);
    const double bottom = c.bodies[0].hull[0].z;
    int bottom_walls = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.group[i] == geometry::kBodyGroupBase && s.kind[i] == Kind::Wall &&
          s.position[i].z < bottom + c.spacing && s.position[i].x > 0.52 && s.position[i].x < 0.68)
        ++bottom_walls;
    EXPECT_GE(bottom_walls, 15);
    EXPECT_EQ(geometry::hull_edges_on_lattice(c.bodies[0], c.spacing).size(), edges_on_rows);
  }
}
