// The multigrid V-cycle that applies an AMG hierarchy (pressure/multigrid_cycle.hpp), on a
// geometric hierarchy built here: the 1D Dirichlet Laplacian, linear interpolation, Galerkin
// coarse operators A_{l+1} = P^T A_l P.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "hywave/pressure/linear_operator.hpp"
#include "hywave/pressure/multigrid_cycle.hpp"
#include "hywave/pressure/preconditioner.hpp"
#include "hywave/pressure/row_dot.hpp"
#include "hywave/pressure/solver.hpp"

using namespace hywave;
using pressure::CsrMatrix;

namespace {

/// A rows x ? CSR matrix whose row i is filled by row(i, add), add(j, value) appending an entry.
template <class Row>
CsrMatrix build_csr(std::size_t rows, Row row) {
  CsrMatrix m;
  m.rows = rows;
  m.row_start.push_back(0);
  auto add = [&m](std::size_t j, double v) {
    m.col.push_back(std::uint32_t(j));
    m.val.push_back(v);
  };
  for (std::size_t i = 0; i < rows; ++i) {
    row(i, add);
    m.row_start.push_back(std::uint32_t(m.col.size()));
  }
  return m;
}

CsrMatrix from_dense(const std::vector<std::vector<double>>& d) {
  return build_csr(d.size(), [&](std::size_t i, auto add) {
    for (std::size_t j = 0; j < d[i].size(); ++j)
      if (d[i][j] != 0.0) add(j, d[i][j]);
  });
}

/// n x n tridiagonal (-1, 2, -1): the 1D Laplacian with Dirichlet ends.
CsrMatrix laplacian(std::size_t n) {
  return build_csr(n, [n](std::size_t i, auto add) {
    if (i > 0) add(i - 1, -1.0);
    add(i, 2.0);
    if (i + 1 < n) add(i + 1, -1.0);
  });
}

/// Linear interpolation from the (n - 1) / 2 odd points of an n-point grid (n odd).
CsrMatrix interpolation(std::size_t n) {
  return build_csr(n, [n](std::size_t i, auto add) {
    if (i % 2 == 1) {
      add(i / 2, 1.0);
    } else {
      if (i > 0) add(i / 2 - 1, 0.5);
      if (i + 1 < n) add(i / 2, 0.5);
    }
  });
}

/// C = P^T A P by sparse products (row-wise accumulation).
CsrMatrix galerkin(const CsrMatrix& a, const CsrMatrix& p, std::size_t nc) {
  const CsrMatrix pt = pressure::transpose(p, nc);
  std::vector<double> acc(a.rows, 0.0), acc2(nc, 0.0);
  return build_csr(nc, [&](std::size_t r, auto add) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (std::uint32_t k = pt.row_start[r]; k < pt.row_start[r + 1]; ++k)  // row r of P^T A
      for (std::uint32_t q = a.row_start[pt.col[k]]; q < a.row_start[pt.col[k] + 1]; ++q)
        acc[a.col[q]] += pt.val[k] * a.val[q];
    std::fill(acc2.begin(), acc2.end(), 0.0);
    for (std::size_t i = 0; i < a.rows; ++i)
      if (acc[i] != 0.0)
        for (std::uint32_t q = p.row_start[i]; q < p.row_start[i + 1]; ++q)
          acc2[p.col[q]] += acc[i] * p.val[q];
    for (std::size_t j = 0; j < nc; ++j)
      if (std::abs(acc2[j]) > 1e-14) add(j, acc2[j]);
  });
}

/// Levels of the 1D Laplacian on n = 2^k - 1 points down to `coarsest` points.
pressure::VCycle geometric_cycle(std::size_t n, std::size_t coarsest) {
  std::vector<CsrMatrix> a{laplacian(n)}, p;
  while (a.back().rows > coarsest) {
    const std::size_t nf = a.back().rows, nc = (nf - 1) / 2;
    p.push_back(interpolation(nf));
    a.push_back(galerkin(a[a.size() - 1], p.back(), nc));
  }
  pressure::VCycle v;
  v.build(std::move(a), std::move(p));
  return v;
}

/// A fixed V-cycle as a preconditioner of the library's conjugate gradients.
class CyclePreconditioner final : public pressure::Preconditioner {
 public:
  explicit CyclePreconditioner(pressure::VCycle v) : v_(std::move(v)) {}
  void setup(const pressure::LinearOperator&) override {}
  void apply(std::span<const double> r, std::span<double> z) override { v_.apply(r, z); }
  std::string name() const override { return "vcycle"; }
  void save_state(io::CheckpointWriter&) const override {}
  void load_state(io::CheckpointReader&) override {}

 private:
  pressure::VCycle v_;
};

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(g);
  return v;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

/// CG needs M^-1 symmetric and positive: w . M^-1 u = u . M^-1 w and u . M^-1 u > 0, for the
/// random vectors of seeds `seed` (u) and seed + 1 (w). Returns M^-1 u.
std::vector<double> expect_symmetric_positive(pressure::VCycle& v, std::size_t n, unsigned seed,
                                              int threads) {
  const auto u = random_vector(n, seed), w = random_vector(n, seed + 1);
  std::vector<double> mu(n), mw(n);
  v.apply(u, mu);
  v.apply(w, mw);
  const double a = dot(w, mu), b = dot(u, mw);
  EXPECT_NEAR(a, b, 1e-11 * std::abs(a)) << threads << " thread(s)";
  EXPECT_GT(dot(u, mu), 0.0);
  return mu;
}

class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

}  // namespace

// pressure::row_dot (the sweeps' and products' row sum in four partial sums) is the row's inner
// product for every length and offset, the tails after the last full group of four included,
// and reads nothing outside [k0, k1).
TEST(MultigridCycle, RowDotIsTheInnerProductOfAnyRange) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = 40;
  std::vector<double> x(n), val(n);
  std::vector<float> valf(n);
  std::vector<std::uint32_t> col(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = u(gen);
    val[k] = u(gen);
    valf[k] = float(val[k]);
    col[k] = std::uint32_t((7 * k + 3) % n);
  }
  for (std::uint32_t k0 = 0; k0 < 6; ++k0)
    for (std::uint32_t len = 0; len <= 13; ++len) {
      double ref = 0.0, reff = 0.0;
      for (std::uint32_t k = k0; k < k0 + len; ++k) {
        ref += val[k] * x[col[k]];
        reff += double(valf[k]) * x[col[k]];
      }
      EXPECT_NEAR(pressure::row_dot(val.data(), col.data(), x.data(), k0, k0 + len), ref, 1e-14)
          << k0 << " " << len;
      EXPECT_NEAR(pressure::row_dot(valf.data(), col.data(), x.data(), k0, k0 + len), reff, 1e-14)
          << k0 << " " << len;
    }
}

TEST(MultigridCycle, TransposeSwapsRowsAndColumns) {
  const CsrMatrix m = from_dense({{1, 0, 2}, {0, 3, 0}});
  const CsrMatrix t = pressure::transpose(m, 3);
  const CsrMatrix expected = from_dense({{1, 0}, {0, 3}, {2, 0}});
  EXPECT_EQ(t.rows, 3u);
  EXPECT_EQ(t.row_start, expected.row_start);
  EXPECT_EQ(t.col, expected.col);
  EXPECT_EQ(t.val, expected.val);
}

TEST(MultigridCycle, OneLevelIsAnExactSolve) {
  const CsrMatrix a = from_dense({{4, -1, 0}, {-1, 4, -1}, {0, -1, 3}});
  pressure::VCycle v;
  v.build({a}, {});
  const std::vector<double> b{1.0, 2.0, 3.0};
  std::vector<double> x(3), ax(3);
  v.apply(b, x);
  a.multiply(x, ax);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ax[i], b[i], 1e-13);
}

TEST(MultigridCycle, TheCycleIsSymmetricWithOneAndTwoThreads) {
  // CG needs M^-1 symmetric: u . M^-1 v = v . M^-1 u. The hybrid sweeps of two threads keep it
  // so only if the backward sweep is the exact adjoint of the forward one (same blocks).
  const std::size_t n = (1u << 13) - 1;  // 8191 rows: two threads sweep the finest level
  for (int threads : {1, 2}) {
    ThreadCount tc(threads);
    pressure::VCycle v = geometric_cycle(n, 7);
    ASSERT_GE(v.num_levels(), 9);
    expect_symmetric_positive(v, n, 1, threads);
  }
}

TEST(MultigridCycle, OneCyclePerIterationKeepsCgShortAndGivesTheSolution) {
  // On the 1D Laplacian Jacobi-CG needs about n iterations; a V-cycle with linear interpolation
  // and Galerkin coarse operators a handful, independent of n, with one thread or two.
  for (std::size_t n : {std::size_t(1023), std::size_t(8191)}) {
    for (int threads : {1, 2}) {
      ThreadCount tc(threads);
      const CsrMatrix a = laplacian(n);
      const pressure::CsrOperator op(a);
      auto cg = pressure::make_cg(1e-10, 5000,
                                  std::make_unique<CyclePreconditioner>(geometric_cycle(n, 7)));
      std::vector<double> x(n, 0.0), b(n);
      const double h = 1.0 / double(n + 1);
      for (std::size_t i = 0; i < n; ++i) b[i] = h * h * std::sin(3.0 * M_PI * h * double(i + 1));
      const auto info = cg->solve(op, b, x);
      ASSERT_TRUE(info.converged);
      EXPECT_LE(info.iterations, 12) << "n = " << n << ", " << threads << " thread(s)";
      // -u'' = sin(3 pi x) with u(0) = u(1) = 0: u = sin(3 pi x) / (3 pi)^2, to O(h^2).
      double err = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        err = std::max(
            err, std::abs(x[i] - std::sin(3.0 * M_PI * h * double(i + 1)) / (9.0 * M_PI * M_PI)));
      EXPECT_LT(err, 1e-5);
    }
  }
}

TEST(MultigridCycle, ACoarsestLevelTooLargeToFactorizeIsSmoothedSymmetrically) {
  // A hierarchy whose coarsening stalled: one level of 1501 rows (over kMaxDirectRows). It is
  // not factorized; its cycle is one forward and one backward Gauss-Seidel sweep, symmetric and
  // positive, so CG still converges with it, and faster than with no preconditioning's n steps.
  const std::size_t n = 1501;
  ASSERT_GT(n, pressure::VCycle::kMaxDirectRows);
  for (int threads : {1, 2}) {
    ThreadCount tc(threads);
    pressure::VCycle v;
    v.build({laplacian(n)}, {});
    EXPECT_FALSE(v.coarsest_direct());
    const auto mu = expect_symmetric_positive(v, n, 3, threads);
    const auto u = random_vector(n, 3);
    // One symmetric Gauss-Seidel pair on the 1D Laplacian (2, -1): row 0 of the forward sweep
    // from zero is x0 = u0 / 2, so the result differs from the exact solve A^-1 u.
    const CsrMatrix lap = laplacian(n);
    std::vector<double> am(n);
    lap.multiply(mu, am);
    double diff = 0.0;
    for (std::size_t i = 0; i < n; ++i) diff = std::max(diff, std::abs(am[i] - u[i]));
    EXPECT_GT(diff, 1e-3);
    const pressure::CsrOperator op(lap);
    auto cg = pressure::make_cg(1e-8, 5000, std::make_unique<CyclePreconditioner>(std::move(v)));
    std::vector<double> x(n, 0.0);
    const auto info = cg->solve(op, u, x);
    EXPECT_TRUE(info.converged);
    EXPECT_LT(info.iterations, int(n) / 2);
  }
  // At or under the limit the coarsest level is still an exact solve.
  pressure::VCycle small;
  small.build({laplacian(pressure::VCycle::kMaxDirectRows)}, {});
  EXPECT_TRUE(small.coarsest_direct());
}

TEST(MultigridCycle, RefusesInconsistentLevels) {
  pressure::VCycle v;
  EXPECT_THROW(v.build({laplacian(7), laplacian(3)}, {}), std::invalid_argument);
  EXPECT_THROW(v.build({laplacian(7), laplacian(3)}, {interpolation(5)}), std::invalid_argument);
  EXPECT_THROW(v.build({from_dense({{1, 1}, {1, 1}})}, {}), std::invalid_argument);  // singular
}

TEST(MultigridCycle, ReplacingTheFinestByTheSameMatrixChangesNothing) {
  const std::size_t n = (1u << 13) - 1;
  for (int threads : {1, 2}) {
    ThreadCount tc(threads);
    pressure::VCycle v = geometric_cycle(n, 7);
    const auto u = random_vector(n, 3);
    std::vector<double> before(n), after(n);
    v.apply(u, before);
    std::vector<std::int32_t> same(n);
    for (std::size_t i = 0; i < n; ++i) same[i] = std::int32_t(i);
    ASSERT_TRUE(v.replace_finest(laplacian(n), same));
    v.apply(u, after);
    EXPECT_EQ(before, after) << threads << " thread(s)";  // the same cycle, bit for bit
  }
  pressure::VCycle one;
  one.build({laplacian(3)}, {});
  EXPECT_FALSE(one.replace_finest(laplacian(3), std::vector<std::int32_t>{0, 1, 2}));
}

TEST(MultigridCycle, ReplacedFinestPreconditionsTheNewSystem) {
  // The set-up's matrix: the 1D Laplacian on n points. The current one: point k has become a
  // Dirichlet value (its row left; the rows after it move up one), and the row that is now
  // number j is one the set-up did not know (-1: smoothed only). The replaced cycle must still
  // be symmetric and keep CG short on the new system.
  const std::size_t n = (1u << 13) - 1, k = 3001, j = 5000;
  const CsrMatrix a = build_csr(n - 1, [&](std::size_t i, auto add) {
    const std::size_t o = i < k ? i : i + 1;  // the old point of row i
    if (o > 0 && o - 1 != k) add(o - 1 < k ? o - 1 : o - 2, -1.0);
    add(i, 2.0);
    if (o + 1 < n && o + 1 != k) add(o + 1 < k ? o + 1 : o, -1.0);
  });
  std::vector<std::int32_t> old_of_new(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) old_of_new[i] = std::int32_t(i < k ? i : i + 1);
  old_of_new[j] = -1;
  for (int threads : {1, 2}) {
    ThreadCount tc(threads);
    pressure::VCycle v = geometric_cycle(n, 7);
    ASSERT_TRUE(v.replace_finest(a, old_of_new));
    ASSERT_EQ(v.rows(), n - 1);
    const auto u = random_vector(n - 1, 4), w = random_vector(n - 1, 5);
    std::vector<double> mu(n - 1), mw(n - 1);
    v.apply(u, mu);
    v.apply(w, mw);
    EXPECT_NEAR(dot(w, mu), dot(u, mw), 1e-11 * std::abs(dot(w, mu))) << threads;
    EXPECT_GT(dot(u, mu), 0.0);

    const pressure::CsrOperator op(a);
    auto cg = pressure::make_cg(1e-10, 5000, std::make_unique<CyclePreconditioner>(std::move(v)));
    std::vector<double> x(n - 1, 0.0), b = random_vector(n - 1, 6), r(n - 1);
    const auto info = cg->solve(op, b, x);
    ASSERT_TRUE(info.converged);
    EXPECT_LE(info.iterations, 25) << threads << " thread(s)";
    a.multiply(x, r);
    for (std::size_t i = 0; i + 1 < n; ++i) r[i] -= b[i];
    EXPECT_LT(std::sqrt(dot(r, r) / dot(b, b)), 1e-9);
  }
  // Without the coarse-grid correction (no row mapped) it is a Gauss-Seidel preconditioner.
  pressure::VCycle smoother_only = geometric_cycle(n, 7);
  ASSERT_TRUE(smoother_only.replace_finest(a, std::vector<std::int32_t>(n - 1, -1)));
  auto cg = pressure::make_cg(1e-10, 5000,
                              std::make_unique<CyclePreconditioner>(std::move(smoother_only)));
  std::vector<double> x(n - 1, 0.0), b = random_vector(n - 1, 6);
  EXPECT_GT(cg->solve(pressure::CsrOperator(a), b, x).iterations, 200);

  pressure::VCycle v = geometric_cycle(n, 7);
  EXPECT_THROW(v.replace_finest(a, std::vector<std::int32_t>(n, 0)), std::invalid_argument);
}
