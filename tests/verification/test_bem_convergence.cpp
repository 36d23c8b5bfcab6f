// Verification of the lower-region BEM (hywave/bem/solver.hpp) against exact harmonic fields.
//
// 1. phi = cos(kx) cosh(k(z+h)), k = m pi / Lx: zero flux on x = 0, Lx and z = -h; exact interface
//    flux dphi/dz(x, -d) = k cos(kx) sinh(k(h-d)). Linear elements promise O(h^2) for smooth
//    data; observed: O(h^2) away from the corners, O(h^0.8..1) in the max norm, the max being at
//    the two nodes next to each interface/wall corner (see tools/bem_convergence). The asserted
//    orders are those minus a margin: interior >= 1.8, max norm >= 0.6.
// 2. A field with nonzero flux on every wall, to check the prescribed-Neumann data path.
// 3. solve() is deterministic; interior representation formula and interface interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"

namespace hywave::bem {
namespace {

constexpr double kLx = 5.0, kH = 0.5, kD = 0.15;

LowerRegionSolver make_solver(int n_interface) {
  const double dx = kLx / n_interface;
  const int nv = std::max(2, static_cast<int>(std::lround((kH - kD) / dx)));
  return LowerRegionSolver(rectangular_lower_region(kLx, kH, kD, n_interface, nv));
}

struct Errors {
  double max_all = 0.0;
  double max_interior = 0.0;  // 0.1 Lx <= x <= 0.9 Lx
};

Errors standing_wave_errors(LowerRegionSolver& s, int m) {
  const double k = m * kPi / kLx;
  const Eigen::VectorXd& x = s.interface_x();
  Eigen::VectorXd phi(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    phi(i) = std::cos(k * x(i)) * std::cosh(k * (kH - kD));
  s.solve(phi);
  Errors e;
  const double scale = k * std::sinh(k * (kH - kD));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double err =
        std::abs(s.interface_flux()(i) - k * std::cos(k * x(i)) * std::sinh(k * (kH - kD))) / scale;
    e.max_all = std::max(e.max_all, err);
    if (x(i) >= 0.1 * kLx && x(i) <= 0.9 * kLx) e.max_interior = std::max(e.max_interior, err);
  }
  return e;
}

TEST(BemConvergence, StandingWaveInterfaceFlux) {
  const std::vector<int> ns = {100, 200, 400};
  for (int m : {1, 3}) {
    std::vector<Errors> errs;
    std::vector<double> hs;
    for (int n : ns) {
      LowerRegionSolver s = make_solver(n);
      errs.push_back(standing_wave_errors(s, m));
      hs.push_back(kLx / n);
    }
    const double order_all =
        std::log(errs.front().max_all / errs.back().max_all) / std::log(hs.front() / hs.back());
    const double order_in =
        std::log(errs[1].max_interior / errs[2].max_interior) / std::log(hs[1] / hs[2]);
    RecordProperty("m" + std::to_string(m) + "_order_max", std::to_string(order_all));
    RecordProperty("m" + std::to_string(m) + "_order_interior", std::to_string(order_in));
    EXPECT_GE(order_in, 1.8) << "m = " << m;
    EXPECT_GE(order_all, 0.6) << "m = " << m;
    EXPECT_LT(errs.back().max_all, 3e-3) << "m = " << m;
    EXPECT_LT(errs.back().max_interior, 2e-4) << "m = " << m;
  }
}

// phi = sin(k x + 0.4) cosh(k (z + h)) + 0.3 (x^2 - z^2) + 0.2 x: harmonic, flux nonzero on all
// of x = 0, x = Lx and z = -h.
struct Field {
  double k = 1.3;
  double phi(Vec2 p) const {
    return std::sin(k * p.x + 0.4) * std::cosh(k * (p.z + kH)) + 0.3 * (p.x * p.x - p.z * p.z) +
           0.2 * p.x;
  }
  Vec2 grad(Vec2 p) const {
    return Vec2(k * std::cos(k * p.x + 0.4) * std::cosh(k * (p.z + kH)) + 0.6 * p.x + 0.2,
                k * std::sin(k * p.x + 0.4) * std::sinh(k * (p.z + kH)) - 0.6 * p.z);
  }
};

double solve_field(LowerRegionSolver& s, const Field& f, double* wall_phi_err = nullptr) {
  const Eigen::VectorXd& x = s.interface_x();
  Eigen::VectorXd phi(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) phi(i) = f.phi(Vec2(x(i), -kD));
  const std::vector<Vec2> pts = s.wall_slot_points();
  Eigen::VectorXd q(s.n_walls());
  for (int k = 0; k < s.n_walls(); ++k) {
    const Element& e = s.mesh()[s.wall_elements()[k / 2]];
    q(k) = dot(f.grad(pts[k]), e.normal);
  }
  s.solve(phi, q);
  double err = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    err = std::max(err, std::abs(s.interface_flux()(i) - f.grad(Vec2(x(i), -kD)).z));
  }
  if (wall_phi_err != nullptr) {
    *wall_phi_err = 0.0;
    for (int k = 0; k < s.n_wall_nodes(); ++k) {
      const Vec2 p = s.node_positions()[s.wall_nodes()[k]];
      *wall_phi_err = std::max(*wall_phi_err, std::abs(s.wall_potential()(k) - f.phi(p)));
    }
  }
  return err;
}

TEST(BemConvergence, PrescribedWallFlux) {
  const Field f;
  const double scale = 3.0;  // ~ max |grad phi| over the region
  double wall_err_coarse = 0.0, wall_err_fine = 0.0;
  LowerRegionSolver coarse = make_solver(100);
  LowerRegionSolver fine = make_solver(200);
  const double e1 = solve_field(coarse, f, &wall_err_coarse) / scale;
  const double e2 = solve_field(fine, f, &wall_err_fine) / scale;
  RecordProperty("flux_err_coarse", std::to_string(e1));
  RecordProperty("flux_err_fine", std::to_string(e2));
  RecordProperty("wall_phi_err_coarse", std::to_string(wall_err_coarse));
  RecordProperty("wall_phi_err_fine", std::to_string(wall_err_fine));
  EXPECT_LT(e2, 1e-2);
  EXPECT_GE(std::log(e1 / e2) / std::log(2.0), 0.6);
  EXPECT_LT(wall_err_fine, 1e-3);
  EXPECT_GE(std::log(wall_err_coarse / wall_err_fine) / std::log(2.0), 1.5);
  // Dropping the wall flux must change the answer (the Neumann data is really used).
  Eigen::VectorXd phi(fine.n_interface());
  for (int i = 0; i < phi.size(); ++i) phi(i) = f.phi(Vec2(fine.interface_x()(i), -kD));
  fine.solve(phi);
  double diff = 0.0;
  for (int i = 0; i < phi.size(); ++i) {
    diff = std::max(
        diff, std::abs(fine.interface_flux()(i) - f.grad(Vec2(fine.interface_x()(i), -kD)).z));
  }
  EXPECT_GT(diff, 0.1);
}

TEST(BemSolver, RepeatedSolveIsIdentical) {
  const Field f;
  LowerRegionSolver s = make_solver(100);
  solve_field(s, f);
  const Eigen::VectorXd q1 = s.interface_flux();
  const Eigen::VectorXd p1 = s.wall_potential();
  const Eigen::VectorXd u1 = s.interface_u();
  const double* data = s.interface_flux().data();
  for (int r = 0; r < 3; ++r) solve_field(s, f);
  EXPECT_EQ(s.interface_flux().data(), data);  // preallocated buffers are reused
  for (int i = 0; i < q1.size(); ++i) {
    EXPECT_EQ(s.interface_flux()(i), q1(i));
    EXPECT_EQ(s.interface_u()(i), u1(i));
  }
  for (int i = 0; i < p1.size(); ++i) EXPECT_EQ(s.wall_potential()(i), p1(i));
  // Back-substitution agrees with Eigen's own solve of the same system, via linearity:
  // solve(a + b) = solve(a) + solve(b).
  Eigen::VectorXd a = Eigen::VectorXd::Random(s.n_interface());
  Eigen::VectorXd b = Eigen::VectorXd::Random(s.n_interface());
  s.solve(a);
  const Eigen::VectorXd qa = s.interface_flux();
  s.solve(b);
  const Eigen::VectorXd qb = s.interface_flux();
  s.solve(a + b);
  EXPECT_LT((s.interface_flux() - qa - qb).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(BemSolver, InteriorFieldAndInterfaceVelocity) {
  const Field f;
  LowerRegionSolver s = make_solver(200);
  solve_field(s, f);
  for (Vec2 p : {Vec2(2.5, -0.3), Vec2(0.7, -0.25), Vec2(4.2, -0.4)}) {
    EXPECT_NEAR(s.potential_at(p), f.phi(p), 1e-4);
    const Vec2 g = s.gradient_at(p);
    EXPECT_NEAR(g.x, f.grad(p).x, 2e-3);
    EXPECT_NEAR(g.z, f.grad(p).z, 2e-3);
  }
  // Interface velocity at arbitrary x (between nodes), away from the corner nodes.
  for (double x : {0.513, 1.2345, 2.0, 3.77, 4.61}) {
    const Vec2 v = s.interface_velocity_at(x);
    const Vec2 ex = f.grad(Vec2(x, -kD));
    EXPECT_NEAR(v.x, ex.x, 1e-3) << x;
    EXPECT_NEAR(v.z, ex.z, 1e-3) << x;
  }
  std::vector<double> xs = {0.0, 1.0, 5.0};
  std::vector<Vec2> out(3);
  s.interface_velocity_at(xs, out);
  EXPECT_NEAR(out[1].x, f.grad(Vec2(1.0, -kD)).x, 1e-3);
  EXPECT_NEAR(out[2].x, f.grad(Vec2(5.0, -kD)).x, 1e-2);  // one-sided at the wall
}

TEST(BemSolver, PistonWallSlots) {
  LowerRegionSolver s = make_solver(50);
  const auto left = s.wall_slots(Tag::LeftWall);
  const auto bottom = s.wall_slots(Tag::Bottom);
  EXPECT_EQ(static_cast<int>(left.size()), 2 * s.mesh().count(Tag::LeftWall));
  EXPECT_EQ(static_cast<int>(bottom.size()), 2 * s.mesh().count(Tag::Bottom));
  EXPECT_EQ(s.n_interface(), 51);
  EXPECT_EQ(s.interface_x()(0), 0.0);
  EXPECT_EQ(s.interface_x()(50), kLx);
  // Uniform horizontal flow phi = U x: q = -U on the left wall (a piston moving at U), +U on the
  // right wall, 0 on the bottom; the interface flux must vanish and u = U.
  const double u = 0.3;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(s.n_walls());
  for (int k : left) q(k) = -u;
  for (int k : s.wall_slots(Tag::RightWall)) q(k) = u;
  Eigen::VectorXd phi = u * s.interface_x();
  s.solve(phi, q);
  EXPECT_LT(s.interface_flux().cwiseAbs().maxCoeff(), 1e-10);
  for (int i = 0; i < s.n_interface(); ++i) EXPECT_NEAR(s.interface_u()(i), u, 1e-12);
}

}  // namespace
}  // namespace hywave::bem
