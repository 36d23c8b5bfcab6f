// The pressure solvers behind the small LinearOperator interface, and the linear pieces the
// implicit MPS/BEM coupling is made of.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"
#include "hywave/pressure/solver.hpp"

using namespace hywave;

namespace {
/// A 1D Laplacian (SPD) plus, optionally, a dense rank-one unsymmetric term u v^T.
class TestOperator final : public pressure::LinearOperator {
 public:
  TestOperator(int n, bool unsymmetric) : n_(n), unsymmetric_(unsymmetric) {}
  std::size_t rows() const override { return n_; }
  void multiply(std::span<const double> x, std::span<double> y) const override {
    double vx = 0.0;
    for (int i = 0; i < n_; ++i) vx += (i % 3 == 0 ? 0.5 : 0.1) * x[i];
    for (int i = 0; i < n_; ++i) {
      y[i] = 2.5 * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n_ ? x[i + 1] : 0.0);
      if (unsymmetric_) y[i] += (i < n_ / 4 ? 0.2 : 0.0) * vx;
    }
  }
  void diagonal(std::span<double> d) const override {
    for (int i = 0; i < n_; ++i) d[i] = 2.5;
  }
  bool symmetric() const override { return !unsymmetric_; }

 private:
  int n_;
  bool unsymmetric_;
};

double residual(const pressure::LinearOperator& a, const std::vector<double>& b,
                const std::vector<double>& x) {
  std::vector<double> ax(b.size());
  a.multiply(x, ax);
  double r = 0.0, nb = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) r += (b[i] - ax[i]) * (b[i] - ax[i]), nb += b[i] * b[i];
  return std::sqrt(r / nb);
}
}  // namespace

TEST(PressureSolvers, BicgstabSolvesAnUnsymmetricSystemAndCgRefusesIt) {
  const int n = 200;
  TestOperator a(n, true);
  std::vector<double> b(n), x(n, 0.0);
  for (int i = 0; i < n; ++i) b[i] = std::sin(0.1 * i) + 0.3;
  auto bicg = pressure::make_pressure_solver("bicgstab_jacobi", 1e-10, 1000);
  const auto info = bicg->solve(a, b, x);
  EXPECT_TRUE(info.converged);
  EXPECT_LT(residual(a, b, x), 1e-9);
  auto cg = pressure::make_pressure_solver("cg_jacobi", 1e-10, 1000);
  EXPECT_THROW(cg->solve(a, b, x), std::invalid_argument);
}

TEST(PressureSolvers, AutoPicksByTheOperatorsSymmetry) {
  const int n = 150;
  for (bool unsym : {false, true}) {
    TestOperator a(n, unsym);
    std::vector<double> b(n, 1.0), x(n, 0.0);
    auto solver = pressure::make_pressure_solver("auto", 1e-10, 1000);
    EXPECT_TRUE(solver->solve(a, b, x).converged);
    EXPECT_LT(residual(a, b, x), 1e-9);
  }
}

TEST(BemResponse, FluxOperatorIsTheLinearMapOfTheSolve) {
  // interface_velocity_response must equal the difference of two full solves (walls still).
  const double lx = 2.0, h = 0.5, d = 0.15;
  bem::LowerRegionSolver bem(bem::rectangular_lower_region(lx, h, d, 80, 12, 0));
  const int ni = bem.n_interface();
  Eigen::VectorXd phi1(ni), phi2(ni);
  for (int k = 0; k < ni; ++k) {
    const double x = bem.interface_x()(k);
    phi1(k) = std::cos(std::numbers::pi * x / lx) + 0.1 * x * x;
    phi2(k) = phi1(k) + 0.05 * std::cos(3 * std::numbers::pi * x / lx);
  }
  bem.solve(phi1);
  const Eigen::VectorXd u1 = bem.interface_u(), w1 = bem.interface_w();
  bem.solve(phi2);
  const Eigen::VectorXd u2 = bem.interface_u(), w2 = bem.interface_w();
  Eigen::VectorXd du, dw;
  bem.interface_velocity_response(phi2 - phi1, du, dw);
  EXPECT_LT((du - (u2 - u1)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((dw - (w2 - w1)).cwiseAbs().maxCoeff(), 1e-10);
  // At a still vertical wall u = 0 at the corner.
  EXPECT_EQ(u1(0), 0.0);
  EXPECT_EQ(u1(ni - 1), 0.0);
  // A constant potential moves nothing (the rigid-body identity).
  bem.interface_velocity_response(Eigen::VectorXd::Constant(ni, 3.0), du, dw);
  EXPECT_LT(dw.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BemResponse, LagrangeWeightsReproduceCubics) {
  std::vector<double> x{0.0, 0.1, 0.25, 0.4, 0.6, 0.7};
  for (double xq : {0.0, 0.05, 0.33, 0.65, 0.7}) {
    double w[4];
    const int first = bem::lagrange_cubic_weights(x, xq, w);
    double v = 0.0;
    for (int a = 0; a < 4; ++a) {
      const double xa = x[first + a];
      v += w[a] * (1.0 - 2.0 * xa + 3.0 * xa * xa * xa);
    }
    EXPECT_NEAR(v, 1.0 - 2.0 * xq + 3.0 * xq * xq * xq, 1e-12) << xq;
  }
}
