// Verification of the linear radiation solver (hywave/bem/radiation.hpp).
//
// 1. Energy: B_kk = rho g c_g (|a+|^2 + |a-|^2), the damping from the body pressure equals the
//    energy flux of the radiated waves measured in the far field (Newman, "Marine
//    Hydrodynamics", sec. 6.18), within 1 %.
// 2. Reciprocity A_jk = A_kj, B_jk = B_kj (Green's theorem, Newman sec. 6.17) for an asymmetric
//    hull; for a hull symmetric about x = 0, heave decouples from sway and roll.
// 3. Independence of the truncation (worst phase of a residual reflection: lengths a quarter
//    wavelength apart) and of the mesh (element sizes halved), within 0.5 %.
// 4. High-frequency limit of a half-immersed circle: A_heave -> rho pi a^2 / 2 as K -> infinity
//    in deep water (Korotkin, "Added Masses of Ship Structures", Springer 2009, ch. 5, floating
//    cylinder: "Half-immersed cylinder ... has added mass lambda_33 = 0.5 pi R^2 rho"; also the
//    image argument: phi = 0 on z = 0 doubles the body into a full circle, whose added mass in an
//    unbounded fluid is rho pi a^2). The finite-depth excess decays as (a/h)^2.
// 5. Heave natural period of a rectangle B = 0.3 m, draft 0.075 m in h = 0.5 m: the iteration
//    returns T = 2 pi sqrt((M + A(2 pi / T)) / C) to 1e-6.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/radiation.hpp"
#include "hywave/wavemakers/linear_theory.hpp"

namespace hywave::bem {
namespace {

constexpr double kRho = 1000.0, kG = 9.81, kDepth = 0.5;

/// Rectangle of beam 0.3 m and draft 0.075 m (the tank's floating-body case), 0.05 m freeboard.
std::vector<Vec2> rectangle() { return {{-0.15, -0.075}, {0.15, -0.075}, {0.15, 0.05}, {-0.15, 0.05}}; }

double omega_of(double period) { return 2.0 * kPi / period; }

double radiated_flux_damping(const RadiationResult& r, int k) {
  return kRho * kG * r.group_velocity * (std::norm(r.wave_right[k]) + std::norm(r.wave_left[k]));
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(Radiation, Hydrostatics) {
  const auto rect = rectangle();
  const WettedSection s = hydrostatics(rect);
  EXPECT_NEAR(s.beam, 0.3, 1e-14);
  EXPECT_NEAR(s.draft, 0.075, 1e-14);
  EXPECT_NEAR(s.area, 0.3 * 0.075, 1e-14);
  EXPECT_NEAR(s.centroid.x, 0.0, 1e-14);
  EXPECT_NEAR(s.centroid.z, -0.0375, 1e-14);
  EXPECT_NEAR(s.waterplane_inertia, 0.3 * 0.3 * 0.3 / 12.0, 1e-15);
  // Wetted contour in the fluid domain's order: right waterline, down, under, up to the left.
  ASSERT_EQ(s.contour.size(), 4u);
  EXPECT_EQ(s.contour.front(), Vec2(0.15, 0.0));
  EXPECT_EQ(s.contour.back(), Vec2(-0.15, 0.0));
  // GM = I_wp / V + z_B - z_G = 0.1 - 0.0375 for G on the waterline.
  EXPECT_NEAR(roll_restoring(s, 0.0, kRho, kG), kRho * kG * 0.0225 * 0.0625, 1e-9);
  // Orientation does not matter.
  std::vector<Vec2> cw(rect.rbegin(), rect.rend());
  EXPECT_NEAR(hydrostatics(cw).area, s.area, 1e-15);
}

TEST(Radiation, RejectsBadInput) {
  const std::vector<Vec2> above{{-0.1, 0.01}, {0.1, 0.01}, {0.1, 0.2}, {-0.1, 0.2}};
  EXPECT_THROW(hydrostatics(above), std::invalid_argument);
  const std::vector<Vec2> line{{-0.1, -0.1}, {0.1, 0.1}};
  EXPECT_THROW(hydrostatics(line), std::invalid_argument);
  // Two hulls joined above water (a catamaran section): four waterline crossings.
  const std::vector<Vec2> cat{{-0.3, -0.1}, {-0.1, -0.1}, {-0.1, 0.1}, {0.1, 0.1},
                              {0.1, -0.1},  {0.3, -0.1},  {0.3, 0.2},  {-0.3, 0.2}};
  EXPECT_THROW(hydrostatics(cat), std::invalid_argument);
  const std::vector<Vec2> bowtie{{-0.1, -0.1}, {0.1, 0.1}, {0.1, -0.1}, {-0.1, 0.1}};
  EXPECT_THROW(hydrostatics(bowtie), std::invalid_argument);
  EXPECT_THROW(RadiationSolver(rectangle(), 0.07, Vec2()), std::invalid_argument);
  const RadiationSolver solver(rectangle(), kDepth, Vec2());
  EXPECT_THROW(solver.solve(0.0), std::invalid_argument);
  EXPECT_THROW(solver.solve(std::nan("")), std::invalid_argument);
  EXPECT_THROW(natural_period(solver, Mode::Sway, 1.0, 1.0), std::invalid_argument);
}

TEST(Radiation, DispersionRelation) {
  for (double t : {0.5, 1.0, 3.0, 10.0}) {
    const double w = omega_of(t);
    const double k = wavemakers::wavenumber(w, kDepth, kG);
    EXPECT_NEAR(kG * k * std::tanh(k * kDepth), w * w, 1e-12 * w * w);
  }
}

// 1. Damping from the body pressure = energy flux of the radiated waves, all three modes.
TEST(Radiation, DampingEqualsRadiatedEnergyFlux) {
  const RadiationSolver solver(rectangle(), kDepth, Vec2(0.0, 0.0));
  for (double t : {0.8, 1.5}) {
    const RadiationResult r = solver.solve(omega_of(t));
    for (int k = 0; k < 3; ++k) {
      const double b = r.damping(k, k), flux = radiated_flux_damping(r, k);
      std::printf("T = %.2f s mode %d: A = %.6g, B = %.6g, rho g c_g sum|a|^2 = %.6g (%+.3f %%)\n",
                  t, k, r.added_mass(k, k), b, flux, 100.0 * (flux / b - 1.0));
      EXPECT_GT(b, 0.0);
      EXPECT_LT(rel(flux, b), 0.01) << "T = " << t << " mode " << k;
    }
    EXPECT_GT(r.added_mass(1, 1), 0.0);
    // Symmetric hull: sway and heave waves are antisymmetric and symmetric.
    EXPECT_NEAR(std::abs(r.wave_right[1]), std::abs(r.wave_left[1]), 1e-6 * std::abs(r.wave_left[1]));
  }
}

// 2. Reciprocity for an asymmetric hull; decoupling for a symmetric one.
TEST(Radiation, SymmetricMatricesAndDecoupling) {
  const std::vector<Vec2> asym{{-0.15, 0.05}, {-0.15, -0.04}, {-0.05, -0.1}, {0.2, -0.05},
                               {0.2, 0.05}};
  const RadiationSolver solver(asym, kDepth, Vec2(0.02, -0.01));
  const RadiationResult r = solver.solve(omega_of(1.0));
  for (int j = 0; j < 3; ++j) {
    for (int k = j + 1; k < 3; ++k) {
      const double sa = std::sqrt(r.added_mass(j, j) * r.added_mass(k, k));
      const double sb = std::sqrt(r.damping(j, j) * r.damping(k, k));
      std::printf("asymmetric hull T = 1 s: A_%d%d = %.6g, A_%d%d = %.6g; B_%d%d = %.6g, "
                  "B_%d%d = %.6g\n", j, k, r.added_mass(j, k), k, j, r.added_mass(k, j), j, k,
                  r.damping(j, k), k, j, r.damping(k, j));
      EXPECT_LT(std::abs(r.added_mass(j, k) - r.added_mass(k, j)), 0.01 * sa);
      EXPECT_LT(std::abs(r.damping(j, k) - r.damping(k, j)), 0.01 * sb);
      // The coupling is real here (not a trivially symmetric zero).
      EXPECT_TRUE(std::abs(r.added_mass(j, k)) > 0.05 * sa || std::abs(r.damping(j, k)) > 0.05 * sb);
    }
    EXPECT_LT(rel(radiated_flux_damping(r, j), r.damping(j, j)), 0.01);
  }
  const RadiationResult s = RadiationSolver(rectangle(), kDepth, Vec2()).solve(omega_of(1.0));
  const double scale = std::sqrt(s.added_mass(0, 0) * s.added_mass(1, 1));
  EXPECT_LT(std::abs(s.added_mass(0, 1)), 1e-8 * scale);
  EXPECT_LT(std::abs(s.added_mass(1, 2)), 1e-8 * std::sqrt(s.added_mass(1, 1) * s.added_mass(2, 2)));
  EXPECT_LT(std::abs(s.damping(0, 1)), 1e-8 * std::sqrt(s.damping(0, 0) * s.damping(1, 1)));
  // Sway and roll do couple.
  EXPECT_GT(std::abs(s.damping(0, 2)), 0.1 * std::sqrt(s.damping(0, 0) * s.damping(2, 2)));
}

void expect_diagonals_agree(const RadiationResult& a, const RadiationResult& b, double tol,
                            const char* what, double tol_roll_damping) {
  for (int k = 0; k < 3; ++k) {
    std::printf("%s, mode %d: A %.6g vs %.6g (%+.3f %%), B %.6g vs %.6g (%+.3f %%)\n", what, k,
                a.added_mass(k, k), b.added_mass(k, k),
                100.0 * (a.added_mass(k, k) / b.added_mass(k, k) - 1.0), a.damping(k, k),
                b.damping(k, k), 100.0 * (a.damping(k, k) / b.damping(k, k) - 1.0));
    EXPECT_LT(rel(a.added_mass(k, k), b.added_mass(k, k)), tol) << what << " A mode " << k;
    EXPECT_LT(rel(a.damping(k, k), b.damping(k, k)), k == 2 ? tol_roll_damping : tol)
        << what << " B mode " << k;
  }
}

// 3a. Truncation: the beach start moved by a quarter wavelength (the worst phase for a residual
// reflection) and by a whole wavelength.
TEST(Radiation, IndependentOfTruncation) {
  const double w = omega_of(1.5);
  const RadiationSolver base(rectangle(), kDepth, Vec2());
  const RadiationResult r0 = base.solve(w);
  const double reach = r0.x_truncation_right - 0.15 - base.options().beach_wavelengths * r0.wavelength;
  for (double shift : {0.25, 1.0}) {
    RadiationOptions o;
    o.truncation_length = reach + shift * r0.wavelength;
    const RadiationResult r1 = RadiationSolver(rectangle(), kDepth, Vec2(), o).solve(w);
    expect_diagonals_agree(r1, r0, 0.005, shift < 0.5 ? "truncation + lambda/4" : "truncation + lambda",
                           0.005);
  }
}

// 3b. Mesh: every element size halved. Roll damping of this hull about its waterline centre is
// small (a near-node of the roll wave) and converges slowest (hull corners): 1 % allowed.
TEST(Radiation, ConvergedUnderRefinement) {
  const double w = omega_of(1.0);
  const RadiationResult coarse = RadiationSolver(rectangle(), kDepth, Vec2()).solve(w);
  RadiationOptions fine;
  fine.elements_per_wavelength *= 2.0;
  fine.elements_per_body_length *= 2.0;
  const RadiationResult r = RadiationSolver(rectangle(), kDepth, Vec2(), fine).solve(w);
  std::printf("elements: %d (default) vs %d (halved sizes)\n", coarse.n_elements, r.n_elements);
  expect_diagonals_agree(coarse, r, 0.005, "default vs halved element size", 0.01);
}

// 4. High-frequency heave added mass of a half-immersed circle -> rho pi a^2 / 2.
TEST(Radiation, HalfCircleHighFrequencyLimit) {
  const double a = 1.0;
  std::vector<Vec2> circle;
  const int n = 400;  // inscribed polygon: area deficit (2 pi / n)^2 / 6 = 4e-5
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * (i + 0.5) / n;
    circle.emplace_back(a * std::cos(t), a * std::sin(t));
  }
  const double exact = kRho * kPi * a * a / 2.0;
  const double inf = std::numeric_limits<double>::infinity();
  double excess[2];
  int i = 0;
  for (double h : {20.0, 40.0}) {
    const RadiationResult r = RadiationSolver(circle, h, Vec2()).solve(inf);
    excess[i++] = r.added_mass(1, 1) / exact - 1.0;
    std::printf("half circle, K -> inf, h = %g a: A_heave / (rho pi a^2 / 2) = %.6f, B = %g\n", h,
                r.added_mass(1, 1) / exact, r.damping(1, 1));
    EXPECT_EQ(r.damping(1, 1), 0.0);
  }
  EXPECT_LT(std::abs(excess[1]), 0.002);
  EXPECT_GT(excess[0], 0.0);
  // The bottom's effect falls off as (a / h)^2: halving a / h divides the excess by ~4.
  EXPECT_NEAR(excess[0] / excess[1], 4.0, 0.8);
}

// 5. Heave natural period of the rectangle, self-consistent to 1e-6.
TEST(Radiation, HeaveNaturalPeriodIsSelfConsistent) {
  const RadiationSolver solver(rectangle(), kDepth, Vec2());
  const double mass = kRho * solver.section().area;  // floating at rest: M = rho V
  const double c = heave_restoring(solver.section(), kRho, kG);
  const NaturalPeriod np = natural_period(solver, Mode::Heave, mass, c);
  const RadiationResult r = solver.solve(np.omega);
  const double t_check = 2.0 * kPi * std::sqrt((mass + r.added_mass(1, 1)) / c);
  std::printf("heave: M = %.4g kg/m, C = %.5g N/m^2, dry T = %.5f s; T_n = %.6f s, A33 = %.5g "
              "kg/m (%.3f M), B33 = %.5g kg/(m s), zeta = %.4f, %d solves\n",
              mass, c, 2.0 * kPi * std::sqrt(mass / c), np.period, np.added_mass,
              np.added_mass / mass, np.damping, np.damping_ratio, np.iterations);
  EXPECT_LT(std::abs(t_check - np.period), 1e-6 * np.period);
  EXPECT_NEAR(np.damping_ratio, r.damping(1, 1) / (2.0 * np.omega * (mass + r.added_mass(1, 1))),
              1e-12);
  EXPECT_GT(np.period, 2.0 * kPi * std::sqrt(mass / c));

  // Roll about G on the waterline: the same self-consistency.
  const RadiationSolver roll_solver(rectangle(), kDepth, Vec2(0.0, 0.0));
  const double inertia = mass * (0.3 * 0.3 + 0.075 * 0.075) / 12.0 + mass * 0.0375 * 0.0375;
  const double c_roll = roll_restoring(roll_solver.section(), 0.0, kRho, kG);
  const NaturalPeriod nr = natural_period(roll_solver, Mode::Roll, inertia, c_roll);
  const RadiationResult rr = roll_solver.solve(nr.omega);
  std::printf("roll about (0, 0): I = %.4g kg m, C = %.4g N m/m, T_n = %.5f s, A_roll = %.4g kg m,"
              " zeta = %.4f\n", inertia, c_roll, nr.period, nr.added_mass, nr.damping_ratio);
  EXPECT_LT(std::abs(2.0 * kPi * std::sqrt((inertia + rr.added_mass(2, 2)) / c_roll) - nr.period),
            1e-6 * nr.period);
}

}  // namespace
}  // namespace hywave::bem
