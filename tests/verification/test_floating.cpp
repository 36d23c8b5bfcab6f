// Reduced versions of the floating-body validation (scripts/validate.py --only floating runs the
// full ones at l0 = 0.005 m): a box of density rho/2 floats at half its height without drifting
// or rolling over; a fixed box feels the weight of the water it displaces; a light box
// (0.3 rho, added mass several times its mass) stays stable; a released box heaves at the
// natural period of linear theory (the project's radiation BEM).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "hywave/bem/radiation.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/probes/probes.hpp"
#include "hywave/stepper/mps_simulation.hpp"

using namespace hywave;

namespace {

/// A 1.2 m x 0.3 m tank at l0 = 0.01 m with a 0.2 m x 0.1 m box in the middle.
Case box_tank(const std::string& body_extra, double end) {
  return load_case_from_string(
      "spacing: 0.01\n"
      "time: {end: " + std::to_string(end) + ", dt_max: 1.0e-3}\n"
      "geometry:\n"
      "  channel: {length: 1.2, depth: 0.3, wall_height: 0.15}\n"
      "bodies:\n"
      "  - name: box\n"
      "    rectangle: {x: [0.5, 0.7], z: [-0.05, 0.05]}\n" + body_extra,
      "box_tank.yaml");
}

struct Stats {
  double mean = 0, max_abs = 0;
  int n = 0;
  void add(double v) {
    mean += (v - mean) / ++n;
    max_abs = std::max(max_abs, std::abs(v));
  }
};

}  // namespace

TEST(FloatingBox, HalfDensityBoxFloatsAtHalfItsHeight) {
  const Case c = box_tank("    density: 500\n", 2.0);
  MpsSimulation sim(c);
  Stats z, x, roll;
  while (sim.time() < c.time.end - 1e-9) {
    sim.advance(sim.next_dt());
    const auto& b = sim.bodies()[0];
    roll.add(b.angle());
    if (sim.time() < 0.5) continue;
    z.add(b.position().z);
    x.add(b.position().x - 0.6);
  }
  const double draft = 0.05 - z.mean;  // G at the box centre, bottom 0.05 m below it
  EXPECT_NEAR(draft, 0.05, 0.02 * 0.05) << "mean draft " << draft;  // issue: 2 %
  EXPECT_LT(std::abs(x.mean), 0.5 * c.spacing);  // no drift
  EXPECT_LT(roll.max_abs, 0.05);                 // nor rolling over: < 3 degrees
}

TEST(FloatingBox, FixedBoxFeelsTheWeightOfTheWaterItDisplaces) {
  // Settled water; the level is the one the fluid's pressure shows beside the box at the
  // depth of its bottom (the MPS hydrostatic level sits a fraction of l0 off z = 0).
  Case c = box_tank("    density: 500\n    motion: {sway: fixed, heave: fixed, roll: fixed}\n", 1.0);
  c.time.settle = 1.0;
  c.time.settle_damping = 0.15;
  MpsSimulation sim(c);
  sim.settle(c.time.settle, c.time.settle_damping);
  Stats fz, p_side;
  while (sim.time() < c.time.end - 1e-9) {
    sim.advance(sim.next_dt());
    if (sim.time() < 0.3) continue;
    fz.add(sim.bodies()[0].loads().fluid_force.z);
    p_side.add(0.5 * (probes::pressure_at(sim.particles(), sim.reference(), {0.25, -0.05}) +
                      probes::pressure_at(sim.particles(), sim.reference(), {0.95, -0.05})));
  }
  const double rho_g = 9810.0;
  const double level = p_side.mean / rho_g - 0.05;
  const double displaced = rho_g * 0.2 * (0.05 + level);
  // 1.6 % at this coarse l0 (5 particles over the draft); the 1 % target is checked at
  // l0 = 0.005 m by scripts/validate.py. A hull integral without the hydrostatic carry of the
  // wall row (l0/2 inside the hull) would be 10 % low.
  EXPECT_NEAR(fz.mean / displaced, 1.0, 0.025) << "fz " << fz.mean << " N/m, level " << level;
  EXPECT_NEAR(fz.mean / (rho_g * 0.2 * 0.05), 1.0, 0.04);  // and the calm level z = 0
}

TEST(FloatingBox, LightBoxIsStableAndFloatsHigh) {
  // Density 0.3 rho: the measured heave added mass (~28 kg/m in this tank) is ~5 times the
  // mass (6 kg/m); a plain staggered coupling diverges within a few steps.
  const Case c = box_tank("    density: 300\n    initial: {offset: [0, 0.02]}\n", 1.5);
  MpsSimulation sim(c);
  Stats z;
  while (sim.time() < c.time.end - 1e-9) {
    sim.advance(sim.next_dt());
    if (sim.time() > 0.7) z.add(sim.bodies()[0].position().z);
  }
  const auto& b = sim.bodies()[0];
  EXPECT_GT(b.added_mass()[1][1], 2.0 * c.bodies[0].mass);
  // Draft 0.03 m: G at z = +0.02 m (the level barely moves: the box started there).
  EXPECT_NEAR(z.mean, 0.02, 0.003);
  EXPECT_LT(std::abs(b.angle()), 0.1);
}

TEST(FloatingBox, HeaveDecayPeriodMatchesLinearTheory) {
  // The box of examples/floating_heave_decay.yaml (0.3 m x 0.15 m, 500 kg/m^3) at l0 = 0.01 m
  // in a 3 m hybrid channel, released 15 mm high; the time between the first two downward
  // zero crossings of the heave about its final level is the damped period.
  const Case c = load_case_from_string(
      "spacing: 0.01\n"
      "mps: {pressure_gradient: corrected_minimum}\n"
      "time: {end: 2.2, dt_max: 1.0e-3}\n"
      "geometry: {channel: {length: 3.0, depth: 0.5, wall_height: 0.15}}\n"
      "hybrid: true\n"
      "interface: {depth: 0.15}\n"
      "bodies:\n"
      "  - {name: box, rectangle: {x: [1.35, 1.65], z: [-0.075, 0.075]}, density: 500,\n"
      "     motion: {sway: fixed, roll: fixed}, initial: {offset: [0, 0.015]}}\n",
      "heave.yaml");
  MpsSimulation sim(c);
  std::vector<double> t, z;
  while (sim.time() < c.time.end - 1e-9) {
    sim.advance(sim.next_dt());
    t.push_back(sim.time());
    z.push_back(sim.bodies()[0].position().z);
  }
  // Linear theory: T = 2 pi sqrt((M + A(T)) / C), with the radiation BEM's added mass.
  const std::vector<Vec2> hull{{1.35, -0.075}, {1.65, -0.075}, {1.65, 0.075}, {1.35, 0.075}};
  const bem::RadiationSolver rad(hull, 0.5, {1.5, 0.0});
  const double mass = 500.0 * 0.3 * 0.15;
  const auto nat = bem::natural_period(rad, bem::Mode::Heave, mass,
                                       bem::heave_restoring(rad.section(), 1000.0));
  // Crossings of the level about which it settles: the mean over the second half-period on.
  double level = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0.6 * nat.period) level += (z[i] - level) / ++n;
  std::vector<double> down;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (z[i - 1] > level && z[i] <= level)
      down.push_back(t[i - 1] + (t[i] - t[i - 1]) * (z[i - 1] - level) / (z[i - 1] - z[i]));
  ASSERT_GE(down.size(), 2u);
  const double damped = down[1] - down[0];
  const double natural = damped * std::sqrt(1.0 - nat.damping_ratio * nat.damping_ratio);
  EXPECT_NEAR(natural / nat.period, 1.0, 0.10)
      << "measured " << natural << " s, theory " << nat.period << " s";
}
