// The pressure solvers behind the small LinearOperator interface, and the linear pieces the
// implicit MPS/BEM coupling is made of.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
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
  for (std::size_t i = 0; i < b.size(); ++i)
    r += (b[i] - ax[i]) * (b[i] - ax[i]), nb += b[i] * b[i];
  return std::sqrt(r / nb);
}
}  // namespace

TEST(PressureSolvers, BicgstabSolvesAnUnsymmetricSystemAndCgRefusesIt) {
  const int n = 200;
  TestOperator a(n, true);
  std::vector<double> b(n), x(n, 0.0);
  for (int i = 0; i < n; ++i) b[i] = std::sin(0.1 * i) + 0.3;
  auto bicg = pressure::make_pressure_solver(
      "bicgstab_jacobi", {.tolerance = 1e-10, .max_iterations = 1000, .amg_min_rows = 0});
  const auto info = bicg->solve(a, b, x);
  EXPECT_TRUE(info.converged);
  EXPECT_LT(residual(a, b, x), 1e-9);
  auto cg = pressure::make_pressure_solver(
      "cg_jacobi", {.tolerance = 1e-10, .max_iterations = 1000, .amg_min_rows = 0});
  EXPECT_THROW(cg->solve(a, b, x), std::invalid_argument);
}

TEST(PressureSolvers, GmresSolvesAnUnsymmetricSystemThroughItsRestarts) {
  // Jacobi-preconditioned, the 1D Laplacian of 200 unknowns needs far more than one cycle of 30
  // basis vectors: the restarts must carry the solution on, and the least-squares residual the
  // solver reports must be the true one.
  const int n = 200;
  TestOperator a(n, true);
  std::vector<double> b(n), x(n, 0.0);
  for (int i = 0; i < n; ++i) b[i] = std::sin(0.1 * i) + 0.3;
  auto gmres = pressure::make_pressure_solver(
      "gmres_jacobi", {.tolerance = 1e-10, .max_iterations = 5000, .amg_min_rows = 0});
  const auto info = gmres->solve(a, b, x);
  ASSERT_TRUE(info.converged);
  EXPECT_GT(info.iterations, 30);  // at least one restart
  const double r = residual(a, b, x);
  EXPECT_LT(r, 1e-9);
  EXPECT_LT(info.relative_residual, 1e-10);
  EXPECT_GT(r, 0.1 * info.relative_residual);
  // A warm start at the solution returns at once.
  const auto again = gmres->solve(a, b, x);
  EXPECT_EQ(again.iterations, 0);
}

TEST(PressureSolvers, AutoPicksByTheOperatorsSymmetry) {
  const int n = 150;
  for (bool unsym : {false, true}) {
    TestOperator a(n, unsym);
    std::vector<double> b(n, 1.0), x(n, 0.0);
    auto solver = pressure::make_pressure_solver(
        "auto", {.tolerance = 1e-10, .max_iterations = 1000, .amg_min_rows = 0});
    EXPECT_TRUE(solver->solve(a, b, x).converged);
    EXPECT_LT(residual(a, b, x), 1e-9);
  }
}

namespace {
/// The five-point Laplacian on an m x m grid with Dirichlet boundaries (SPD), plus a small
/// diagonal shift, as CSR: a pressure matrix in miniature.
pressure::CsrMatrix grid_laplacian(int m) {
  pressure::CsrMatrix a;
  a.rows = std::size_t(m) * m;
  a.row_start.push_back(0);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const auto add = [&](int ii, int jj, double v) {
        if (ii < 0 || jj < 0 || ii >= m || jj >= m) return;
        a.col.push_back(std::uint32_t(ii * m + jj));
        a.val.push_back(v);
      };
      add(i - 1, j, -1.0), add(i, j - 1, -1.0), add(i, j, 4.0 + 1e-6), add(i, j + 1, -1.0),
          add(i + 1, j, -1.0);
      a.row_start.push_back(std::uint32_t(a.col.size()));
    }
  return a;
}
}  // namespace

TEST(PressureSolvers, AmgPreconditioningKeepsTheIterationCountSmall) {
  if (!pressure::amg_available()) GTEST_SKIP() << "built without hypre";
  // Jacobi-CG needs O(m) iterations on the m x m Laplacian; one AMG V-cycle per iteration makes
  // the count nearly independent of m. Both must reach the same solution.
  for (int m : {40, 120}) {
    const pressure::CsrMatrix a = grid_laplacian(m);
    const pressure::CsrOperator op(a);
    std::vector<double> b(a.rows);
    for (std::size_t i = 0; i < a.rows; ++i) b[i] = std::sin(0.37 * double(i)) + 0.5;
    std::vector<double> xj(a.rows, 0.0), xa(a.rows, 0.0), xb(a.rows, 0.0);
    const auto jac =
        pressure::make_pressure_solver(
            "cg_jacobi", {.tolerance = 1e-10, .max_iterations = 5000, .amg_min_rows = 0})
            ->solve(op, b, xj);
    const auto amg = pressure::make_pressure_solver(
                         "cg_amg", {.tolerance = 1e-10, .max_iterations = 5000, .amg_min_rows = 0})
                         ->solve(op, b, xa);
    const auto bic =
        pressure::make_pressure_solver(
            "bicgstab_amg", {.tolerance = 1e-10, .max_iterations = 5000, .amg_min_rows = 0})
            ->solve(op, b, xb);
    ASSERT_TRUE(jac.converged && amg.converged && bic.converged);
    EXPECT_LT(residual(op, b, xa), 1e-9);
    EXPECT_LT(residual(op, b, xb), 1e-9);
    EXPECT_LT(amg.iterations, 25) << "m = " << m;
    EXPECT_GT(jac.iterations, 4 * amg.iterations) << "m = " << m;
    double dmax = 0.0;
    for (std::size_t i = 0; i < a.rows; ++i) dmax = std::max(dmax, std::abs(xa[i] - xj[i]));
    EXPECT_LT(dmax, 1e-6);
  }
}

namespace {
/// Counts the operator products a solver asks for.
class CountingOperator final : public pressure::LinearOperator {
 public:
  explicit CountingOperator(const pressure::CsrMatrix& a) : a_(a), op_(a) {}
  std::size_t rows() const override { return op_.rows(); }
  void multiply(std::span<const double> x, std::span<double> y) const override {
    ++products;
    op_.multiply(x, y);
  }
  void diagonal(std::span<double> d) const override { op_.diagonal(d); }
  bool symmetric() const override { return false; }
  const pressure::CsrMatrix* sparse_part() const override { return &a_; }
  mutable int products = 0;

 private:
  const pressure::CsrMatrix& a_;
  pressure::CsrOperator op_;
};
}  // namespace

TEST(PressureSolvers, GmresNeedsOneOperatorProductPerIteration) {
  if (!pressure::amg_available()) GTEST_SKIP() << "built without hypre";
  // Why GMRES is the coupled hybrid PPE's solver: one product (and one V-cycle) per iteration
  // against BiCGSTAB's two. On this Laplacian the two need about as many products; on the coupled
  // channel GMRES needs about 15 % fewer (docs/PERFORMANCE.md).
  const pressure::CsrMatrix a = grid_laplacian(100);
  std::vector<double> b(a.rows);
  for (std::size_t i = 0; i < a.rows; ++i) b[i] = std::cos(0.21 * double(i)) + 0.2;
  const pressure::SolverOptions o{.tolerance = 1e-10, .max_iterations = 500, .amg_min_rows = 0};
  CountingOperator g(a), s(a);
  std::vector<double> xg(a.rows, 0.0), xs(a.rows, 0.0);
  const auto ig = pressure::make_pressure_solver("gmres_amg", o)->solve(g, b, xg);
  const auto is = pressure::make_pressure_solver("bicgstab_amg", o)->solve(s, b, xs);
  ASSERT_TRUE(ig.converged && is.converged);
  EXPECT_LT(ig.iterations, 30);              // one cycle: no restart
  EXPECT_EQ(g.products, ig.iterations + 1);  // + the initial residual
  EXPECT_LE(g.products, s.products);
  EXPECT_LT(residual(g, b, xg), 1e-9);
  double dmax = 0.0;
  for (std::size_t i = 0; i < a.rows; ++i) dmax = std::max(dmax, std::abs(xg[i] - xs[i]));
  EXPECT_LT(dmax, 1e-6);
}

TEST(PressureSolvers, AutoTakesAmgFromItsSizeThresholdOn) {
  if (!pressure::amg_available()) GTEST_SKIP() << "built without hypre";
  const pressure::CsrMatrix a = grid_laplacian(100);
  const pressure::CsrOperator op(a);
  std::vector<double> b(a.rows, 1.0);
  const auto iterations = [&](const char* name, long min_rows) {
    std::vector<double> x(a.rows, 0.0);
    return pressure::make_pressure_solver(
               name, {.tolerance = 1e-10, .max_iterations = 5000, .amg_min_rows = min_rows})
        ->solve(op, b, x)
        .iterations;
  };
  EXPECT_EQ(iterations("auto", 10000), iterations("cg_amg", 0));     // 10^4 rows: AMG
  EXPECT_EQ(iterations("auto", 10001), iterations("cg_jacobi", 0));  // below the threshold
}

TEST(PressureSolvers, AReusedAmgHierarchyFollowsRowsByTheirKeys) {
  if (!pressure::amg_available()) GTEST_SKIP() << "built without hypre";
  // Solve 1 sets up the hierarchy on the m x m grid with key = grid index. Solve 2 gets the same
  // grid with its rows shuffled (a neighbour-list rebuild reorders particles; a reversal would
  // not do, it maps the grid onto itself), the last 12 rows removed (now Dirichlet, as particles
  // that became free surface; few enough, <= 16, for the hierarchy to be reused rather than
  // set up afresh) and slightly different weights: reusing the hierarchy through the keys must
  // converge in about as many iterations as a fresh set-up; a map that ignored the keys would
  // not.
  const int m = 80;
  const pressure::CsrMatrix a1 = grid_laplacian(m);
  std::vector<std::int64_t> keys1(a1.rows);
  for (std::size_t i = 0; i < a1.rows; ++i) keys1[i] = std::int64_t(i);
  std::vector<std::int64_t> keys2;
  for (std::int64_t k = 0; k < std::int64_t(m) * m - 12; ++k) keys2.push_back(k);
  std::mt19937 rng(12345);
  std::shuffle(keys2.begin(), keys2.end(), rng);
  std::vector<std::int32_t> row_of(a1.rows, -1);
  for (std::size_t r = 0; r < keys2.size(); ++r) row_of[keys2[r]] = std::int32_t(r);
  pressure::CsrMatrix a2;
  a2.rows = keys2.size();
  a2.row_start.push_back(0);
  for (std::int64_t k : keys2) {
    // Edge weights 1 +- 2 % (symmetric in the two rows), the diagonal changed by as much: the
    // matrix of particles that have moved a little.
    std::size_t diag = 0;
    double shift = 0.0;
    for (auto e = a1.row_start[k]; e < a1.row_start[k + 1]; ++e) {
      const std::int64_t j = a1.col[e];
      if (j == k) diag = a2.val.size();
      const double dw = j == k ? 0.0 : 0.02 * std::sin(double(j + k));
      shift += dw;
      const std::int32_t c = row_of[j];
      if (c < 0) continue;
      a2.col.push_back(std::uint32_t(c));
      a2.val.push_back(a1.val[e] - dw);
    }
    a2.val[diag] += shift;
    a2.row_start.push_back(std::uint32_t(a2.col.size()));
  }
  const pressure::SolverOptions o{.tolerance = 1e-10, .max_iterations = 5000, .amg_reuse = 8};
  auto reused = pressure::make_pressure_solver("cg_amg", o);
  std::vector<double> b1(a1.rows, 1.0), x1(a1.rows, 0.0), b2(a2.rows), x2(a2.rows, 0.0);
  for (std::size_t r = 0; r < a2.rows; ++r) b2[r] = std::cos(0.01 * double(keys2[r]));
  ASSERT_TRUE(reused->solve(pressure::CsrOperator(a1, true, keys1), b1, x1).converged);
  const pressure::CsrOperator op2(a2, true, keys2);
  const auto second = reused->solve(op2, b2, x2);
  ASSERT_TRUE(second.converged);
  EXPECT_LT(residual(op2, b2, x2), 1e-9);
  std::vector<double> x3(a2.rows, 0.0);
  const auto fresh = pressure::make_pressure_solver("cg_amg", o)->solve(op2, b2, x3);
  EXPECT_LE(second.iterations, 2 * fresh.iterations + 2);
  std::vector<double> x4(a2.rows, 0.0);
  const auto jacobi = pressure::make_pressure_solver("cg_jacobi", o)->solve(op2, b2, x4);
  EXPECT_GT(jacobi.iterations, 3 * second.iterations);
}

TEST(PressureSolvers, AmgRefusesAnOperatorWithoutASparseMatrix) {
  if (!pressure::amg_available()) GTEST_SKIP() << "built without hypre";
  TestOperator a(50, false);
  std::vector<double> b(50, 1.0), x(50, 0.0);
  EXPECT_THROW(pressure::make_pressure_solver(
                   "cg_amg", {.tolerance = 1e-10, .max_iterations = 100, .amg_min_rows = 0})
                   ->solve(a, b, x),
               std::invalid_argument);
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
  // Q is applied in single precision (solver.hpp): each entry is rounded by at most half a float
  // epsilon, so dw may differ by eps/2 sum_j |Q_ij dphi_j| (sums in double), beyond the 1e-10 of
  // the two double solves.
  const Eigen::MatrixXd abs_q = bem.interface_flux_operator().cwiseAbs();
  const double half_eps = 0.5 * double(std::numeric_limits<float>::epsilon());
  const double w_scale = (abs_q * (phi2 - phi1).cwiseAbs()).maxCoeff();
  EXPECT_LT((dw - (w2 - w1)).cwiseAbs().maxCoeff(), half_eps * w_scale + 1e-10);
  // At a still vertical wall u = 0 at the corner.
  EXPECT_EQ(u1(0), 0.0);
  EXPECT_EQ(u1(ni - 1), 0.0);
  // A constant potential moves nothing (the rigid-body identity).
  bem.interface_velocity_response(Eigen::VectorXd::Constant(ni, 3.0), du, dw);
  EXPECT_LT(dw.cwiseAbs().maxCoeff(), half_eps * 3.0 * abs_q.rowwise().sum().maxCoeff() + 1e-9);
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
