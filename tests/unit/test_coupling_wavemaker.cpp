// Interface filters and the plunger's motion law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "hywave/coupling/interface.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/wavemakers/plunger.hpp"
#include "hywave/wavemakers/wave_maker.hpp"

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

// The short-wave damping of the interface potential acts on physical scales: one step takes the
// same share off a 10 cm wave at l0 = 0.01 m (3-point filter) and at 0.005 m (9-point), removes
// the node-to-node wave at both, and leaves a 0.5 m wave all but untouched.
namespace {
/// Share of a wave of length `lambda` that one damping step at node spacing `l` removes,
/// measured at the middle node of a long sampled record (far from the mirrored ends).
double damped_share(double lambda, double l) {
  const int n = static_cast<int>(std::lround(2.0 / l)) + 1;
  const int mid = n / 2;
  auto phi =
      sample(n, [&](int i) { return std::cos(2 * std::numbers::pi * (i - mid) * l / lambda); });
  std::vector<double> work;
  coupling::damp_short_waves(phi, coupling::short_wave_damping_width(l), work);
  return 1.0 - phi[mid];
}
}  // namespace

TEST(InterfaceFilters, ShortWaveDampingActsOnTheSamePhysicalScalesAtEverySpacing) {
  EXPECT_EQ(coupling::short_wave_damping_width(0.02), 3);
  EXPECT_EQ(coupling::short_wave_damping_width(0.01), 3);
  EXPECT_EQ(coupling::short_wave_damping_width(0.005), 9);
  EXPECT_EQ(coupling::short_wave_damping_width(0.0025), 33);
  // The 3-point form at 0.01 m: sin^4(k l / 2).
  const double coarse = damped_share(0.1, 0.01);
  EXPECT_NEAR(coarse, std::pow(std::sin(std::numbers::pi * 0.01 / 0.1), 4), 1e-9);
  // At 0.005 m the same 10 cm wave loses the same share within 5 % (the 3-point filter there
  // would take sin^4(pi / 20) = 3.7e-4, 25 times less).
  const double fine = damped_share(0.1, 0.005);
  EXPECT_NEAR(fine / coarse, 1.0, 0.05) << coarse << " " << fine;
  // The node-to-node wave is removed whatever the width; a 0.5 m wave keeps all but 2e-5.
  for (double l : {0.01, 0.005, 0.0025}) {
    EXPECT_NEAR(damped_share(2.0 * l, l), 1.0, 1e-12) << l;
    EXPECT_LT(damped_share(0.5, l), 2e-5) << l;
  }
}

// The short-wave damping is a rate (one full application per kShortWaveReferenceStep), so a wave
// loses the same share per second of simulated time whatever the step: once per step, it lost
// six times less over the same time at dt = 3 ms than at 0.5 ms.
namespace {
double damped_share_over(double lambda, double l, double dt, double duration) {
  const int n = static_cast<int>(std::lround(2.0 / l)) + 1;
  const int mid = n / 2;
  auto phi =
      sample(n, [&](int i) { return std::cos(2 * std::numbers::pi * (i - mid) * l / lambda); });
  std::vector<double> work;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k)
    coupling::damp_short_waves_over(phi, coupling::short_wave_damping_width(l), dt, work);
  return 1.0 - phi[mid];
}
}  // namespace

TEST(InterfaceFilters, ShortWaveDampingIsARatePerSecondNotPerStep) {
  ASSERT_DOUBLE_EQ(coupling::kShortWaveReferenceStep, 1e-3);
  // At the reference step it is the single full application, bit for bit.
  {
    auto a = sample(201, [](int i) { return std::sin(0.3 * i) + 0.2 * ((i * 7) % 5); });
    auto b = a;
    std::vector<double> work;
    coupling::damp_short_waves(a, 9, work);
    coupling::damp_short_waves_over(b, 9, 1e-3, work);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  }
  // Over 6 ms a 10 cm wave loses the same share at every step, to the rate's first order: the
  // share per reference step is e = sin^4(pi / 10) = 0.0091, and the steps differ by O(e^2).
  for (double l : {0.01, 0.005}) {
    const double ref = damped_share_over(0.1, l, 1e-3, 6e-3);
    ASSERT_GT(ref, 0.04) << l;
    for (double dt : {0.5e-3, 0.75e-3, 1.5e-3, 2e-3, 3e-3})
      EXPECT_NEAR(damped_share_over(0.1, l, dt, 6e-3) / ref, 1.0, 0.02) << l << " " << dt;
  }
  // A long step is split into applications of strength <= 1, each a contraction: after a 10 ms
  // step the node-to-node wave is gone and a 5 cm one has not grown or changed sign.
  EXPECT_NEAR(damped_share_over(0.02, 0.01, 1e-2, 1e-2), 1.0, 1e-12);
  const double five_cm = damped_share_over(0.05, 0.01, 1e-2, 1e-2);
  EXPECT_GT(five_cm, 0.0);
  EXPECT_LT(five_cm, 1.0);
}

// The steady-flow high-pass of the interface (interface.mean_flow_time): the potential the BEM
// sees for a rate r(t) integrated with the stepper's dt is (s tau/(1 + s tau))^2 (1/s) r.
namespace {
/// Integrates one node's rate r(t) through the filter; returns the seen potential at each step.
std::vector<double> run_high_pass(double tau, double dt, int steps, auto rate,
                                  double window = 0.0) {
  coupling::SteadyFlowHighPass hp;
  hp.reset(1, tau, window);
  double phi = 0.0;
  std::vector<double> seen;
  for (int n = 0; n < steps; ++n) {
    const double r = rate((n + 1) * dt);
    phi += dt * hp.rate(0, r);
    const double raw[1] = {r}, p[1] = {phi};
    hp.update(raw, p, dt);
    seen.push_back(hp.seen(0, phi));
  }
  return seen;
}
}  // namespace

TEST(SteadyFlowHighPass, SteadyBiasDrivesNoLastingFlow) {
  // A constant rate bias r0 would make phi grow as r0 t; through the filter the potential peaks
  // near r0 tau / e at t = tau and then dies away like r0 t exp(-t/tau).
  const double tau = 10.0, dt = 1e-3, r0 = 0.005;
  const auto seen = run_high_pass(tau, dt, 100000, [&](double) { return r0; });
  double peak = 0.0;
  for (double v : seen) peak = std::max(peak, v);
  EXPECT_NEAR(peak, r0 * tau / std::exp(1.0), 0.01 * r0 * tau);
  EXPECT_NEAR(seen[9999], r0 * 10.0 * std::exp(-1.0), 0.01 * r0 * tau);  // t = tau
  EXPECT_LT(std::abs(seen.back()), 1e-3 * r0 * tau);                     // t = 10 tau
  // Without the filter the same bias accumulates without bound.
  const auto plain = run_high_pass(0.0, dt, 100000, [&](double) { return r0; });
  EXPECT_NEAR(plain.back(), r0 * 100.0, 1e-9);
}

TEST(SteadyFlowHighPass, WavesPassWithSmallPhaseLead) {
  // r = cos(w t): the plain integral is sin(w t)/w; through the filter, once its transient has
  // died out, amplitude (w tau)^2/(1 + (w tau)^2) / w and phase lead 2 atan(1/(w tau)).
  const double tau = 10.0, dt = 1e-3, T = 1.0, w = 2 * std::numbers::pi / T;
  const int steps = 150000;  // 15 tau: the transient (~ t exp(-t/tau)) is gone
  auto fit = [&](const std::vector<double>& y, double& amp, double& phase) {
    // a cos + b sin over the last 10 periods; y = amp sin(w t + phase)
    double cc = 0, cs = 0, ss = 0, yc = 0, ys = 0;
    for (int n = steps - 10000; n < steps; ++n) {
      const double t = (n + 1) * dt, c = std::cos(w * t), s = std::sin(w * t);
      cc += c * c, cs += c * s, ss += s * s, yc += y[n] * c, ys += y[n] * s;
    }
    const double det = cc * ss - cs * cs;
    const double a = (yc * ss - ys * cs) / det, b = (ys * cc - yc * cs) / det;
    amp = std::hypot(a, b);
    phase = std::atan2(a, b);
  };
  auto cosine = [&](double t) { return std::cos(w * t); };
  double amp, phase, amp0, phase0;
  fit(run_high_pass(tau, dt, steps, cosine), amp, phase);
  fit(run_high_pass(0.0, dt, steps, cosine), amp0, phase0);  // the stepper's own integration
  const double wt = w * tau;
  EXPECT_NEAR(amp / amp0, wt * wt / (1 + wt * wt), 1e-3);
  EXPECT_NEAR(phase - phase0, 2 * std::atan(1 / wt), 1e-3);
  EXPECT_LT(phase - phase0, 0.035);  // ~1.8 degrees at T = 1 s
}

TEST(SteadyFlowHighPass, PeriodicMeanRemovesASteadyBiasWithinAPeriod) {
  // interface.mean_flow_filter = periodic: a constant bias is gone one window after it appears.
  const double window = 0.7, dt = 1e-3, r0 = 0.005;
  const auto seen = run_high_pass(
      0.0, dt, 5000, [&](double) { return r0; }, window);
  double late = 0.0;
  for (int n = 2000; n < 5000; ++n) late = std::max(late, std::abs(seen[n]));
  EXPECT_LT(late, 1e-6 * r0 * window);
  const auto plain = run_high_pass(0.0, dt, 5000, [&](double) { return r0; });
  EXPECT_NEAR(plain.back(), r0 * 5.0, 1e-9);  // unfiltered: grows without bound
}

TEST(SteadyFlowHighPass, PeriodicMeanPassesTheWaveMakersPeriodUnchanged) {
  // A wave at the window's period, or at a harmonic, averages to zero over the window: through
  // the filter the potential is the plain integral (after the first window), in amplitude and
  // phase, unlike the exponential filter's phase lead. dt does not divide the bin width, so
  // steps straddle bin boundaries.
  const double T = 0.7, dt = 1.1e-3, w = 2 * std::numbers::pi / T;
  const int steps = 6000;
  for (double harmonic : {1.0, 2.0}) {
    auto wave = [&](double t) { return std::cos(harmonic * w * t) + 0.3 * std::sin(w * t); };
    const auto seen = run_high_pass(0.0, dt, steps, wave, T);
    const auto plain = run_high_pass(0.0, dt, steps, wave);
    // The plain integral's own mean over a period (its integration constant) is what the filter
    // removes: compare the two after subtracting it.
    double mean_plain = 0.0;
    const int per = static_cast<int>(std::lround(T / dt));
    for (int n = steps - per; n < steps; ++n) mean_plain += plain[n] / per;
    double worst = 0.0, scale = 0.0;
    for (int n = steps - 3 * per; n < steps; ++n) {
      worst = std::max(worst, std::abs(seen[n] - (plain[n] - mean_plain)));
      scale = std::max(scale, std::abs(plain[n] - mean_plain));
    }
    EXPECT_LT(worst, 5e-3 * scale) << "harmonic " << harmonic;
  }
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
  EXPECT_NEAR(m.displacement(2.0 + 0.2), 0.025 * std::sin(2 * std::numbers::pi * 2.2 / 0.8), 1e-15);
  // velocity is the derivative of displacement, during and after the ramp.
  for (double t : {0.1, 0.7, 1.59, 1.61, 3.3}) {
    const double h = 1e-6;
    const double fd = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h);
    EXPECT_NEAR(m.velocity(t), fd, 1e-7) << t;
  }
}

TEST(InterfaceRelaxation, TheRowUnderABodyIsRelaxedLikeTheEnds) {
  // A box over the middle of a 4 m hybrid channel, no wave maker: the relaxation weight is 1 at
  // the ends and under the box (its x-extent plus half of relaxation_length each side), 0 midway
  // between, and it follows the box when the box moves.
  const Case c = load_case_from_string(
      "spacing: 0.02\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 4.0, depth: 0.5, wall_height: 0.15}}\n"
      "hybrid: true\n"
      "interface: {depth: 0.16, relaxation_length: 0.3}\n"
      "bodies:\n"
      "  - {name: box, rectangle: {x: [1.8, 2.2], z: [-0.06, 0.06]}, density: 500}\n",
      "box.yaml");
  ParticleSet s = geometry::generate_particles(c);
  coupling::HybridInterface hi(c);
  hi.begin_step(s, 1e-3, c.gravity);
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(0.05), 1.0);  // left end
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(3.95), 1.0);  // right end
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(2.0), 1.0);   // under the box
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(1.75), 1.0);  // within half a zone length of its side
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(1.0), 0.0);   // between the zones
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(3.0), 0.0);
  // Halfway down the taper, measured from the body's outermost particle.
  double xb = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.group[i] >= geometry::kBodyGroupBase) xb = std::max(xb, s.position[i].x);
  EXPECT_NEAR(xb, 2.2, 0.02);
  EXPECT_NEAR(hi.relaxation_weight(xb + 0.225), 0.5, 1e-9);
  // Move the box 0.5 m to the right: the zone goes with it.
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.group[i] >= geometry::kBodyGroupBase) s.position[i].x += 0.5;
  hi.begin_step(s, 1e-3, c.gravity);
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(2.5), 1.0);
  EXPECT_DOUBLE_EQ(hi.relaxation_weight(1.6), 0.0);
}

// A piston in a hybrid channel: its face velocity below the interface is the lower region's
// left-wall flux, so at the wall the interface velocity is the paddle's, and the flow it drives
// fades into the tank (still water: the interface potential holds no waves).
TEST(PaddleBelowTheInterface, LeftWallCarriesThePaddleVelocity) {
  const Case c = load_case_from_string(
      "spacing: 0.01\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 2.0, depth: 0.5, wall_height: 0.1}}\n"
      "hybrid: true\n"
      "interface: {depth: 0.15, coupling: explicit}\n"
      "wavemaker: {type: piston, period: 1.0, stroke: 0.04, ramp_periods: 0}\n",
      "piston.yaml");
  const auto wm = wavemakers::make_wave_maker(c.wavemaker);
  ASSERT_TRUE(wm->has_face());
  ParticleSet s = geometry::generate_particles(c);
  coupling::HybridInterface still(c), moving(c);
  ParticleSet s2 = s;
  const double t = 0.1, dt = 1e-3;  // paddle velocity 0.02 * 2 pi cos(0.2 pi) = 0.102 m/s
  moving.prescribe_left_wall(*wm, t);
  still.begin_step(s, dt, c.gravity);
  moving.begin_step(s2, dt, c.gravity);
  const double u = wm->face_velocity(-0.3, t);
  EXPECT_NEAR(u, 0.04 * std::numbers::pi * std::cos(0.2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(moving.velocity_at(0.0).x, u, 1e-12);  // the corner: the wall's normal velocity
  EXPECT_NEAR(still.velocity_at(0.0).x, 0.0, 1e-12);
  // The interface holds the potential (uniform here), so the flow the paddle drives leaves the
  // lower region through it next to the paddle: the flux through the interface balances the
  // volume the paddle sweeps below it, u (h - d_bem), and it fades away from the paddle.
  double flux = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) flux += moving.velocity_at((i + 0.5) * 2.0 / n).z * 2.0 / n;
  const double swept = u * (0.5 - coupling::bem_interface_depth(0.15, 0.01));
  std::printf("[ measured ] interface flux %.5g m^2/s, swept %.5g m^2/s\n", flux, swept);
  // Measured -2.9 % at l0 = 0.01 m (-5.9 % at 0.02 m): first order, from the corner where the
  // fixed potential meets the moving wall (w is log-singular there and the corner value is the
  // smooth extrapolation of the nodes next to it, solver.hpp).
  EXPECT_NEAR(flux / swept, 1.0, 0.05) << flux << " " << swept;
  EXPECT_GT(moving.velocity_at(0.05).z, 0.0);
  EXPECT_LT(std::abs(moving.velocity_at(1.9).z), 0.02 * moving.velocity_at(0.05).z);
  EXPECT_NEAR(still.velocity_at(0.05).z, 0.0, 1e-12);
  // The interface row behind the paddle (x < 0) stays put, and nothing else in the group moved
  // differently from the still case but for the paddle's flow.
  for (std::size_t i = 0; i < s2.size(); ++i)
    if (s2.group[i] == geometry::kInterfaceGroup && s2.position[i].x < 0.0)
      EXPECT_EQ(s2.velocity[i].z, 0.0) << s2.position[i].x;
}
