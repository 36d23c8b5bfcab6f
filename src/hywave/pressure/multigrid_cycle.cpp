#include "hywave/pressure/multigrid_cycle.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hywave::pressure {

namespace {

/// Levels smaller than this many rows per thread are swept by one thread: below it the
/// parallel region costs more than it saves (and hybrid blocks would weaken the smoother).
constexpr std::size_t kMinRowsPerThread = 2000;

int threads_for(std::size_t n) {
  const int t = omp_get_max_threads();
  return n >= kMinRowsPerThread * std::size_t(std::max(t, 1)) ? t : 1;
}

/// Block [begin, end) of thread `t` of `nt` over n rows (the same split for every sweep).
inline std::size_t block_begin(std::size_t n, int t, int nt) { return n * t / nt; }

/// x = (D + L_B)^-1 b: forward Gauss-Seidel from a zero guess; L_B is the strictly lower part
/// within each thread's block (columns outside it read the zero guess).
void forward_sweep_from_zero(const CsrMatrix& a, const std::vector<double>& inv_d,
                             const std::vector<double>& b, std::vector<double>& x) {
  const std::size_t n = a.rows;
  const int nt = threads_for(n);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = block_begin(n, t, nt), hi = block_begin(n, t + 1, nt);
    for (std::size_t i = lo; i < hi; ++i) x[i] = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (inv_d[i] == 0.0) continue;
      double s = b[i];
      for (std::uint32_t k = a.row_start[i]; k < a.row_start[i + 1]; ++k) {
        const std::size_t j = a.col[k];
        if (j >= lo && j < i) s -= a.val[k] * x[j];  // later rows and other blocks are still 0
      }
      x[i] = s * inv_d[i];
    }
  }
}

/// x += (D + U_B)^-1 (b - A x): backward Gauss-Seidel, the adjoint of the forward sweep; columns
/// in other blocks read the values from before the sweep (kept in old).
void backward_sweep(const CsrMatrix& a, const std::vector<double>& inv_d,
                    const std::vector<double>& b, std::vector<double>& x,
                    std::vector<double>& old) {
  const std::size_t n = a.rows;
  const int nt = threads_for(n);
  if (nt > 1) {
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::size_t i = 0; i < n; ++i) old[i] = x[i];
  }
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = block_begin(n, t, nt), hi = block_begin(n, t + 1, nt);
    const double* other = nt > 1 ? old.data() : x.data();
    for (std::size_t i = hi; i-- > lo;) {
      if (inv_d[i] == 0.0) continue;
      double s = b[i];
      for (std::uint32_t k = a.row_start[i]; k < a.row_start[i + 1]; ++k) {
        const std::size_t j = a.col[k];
        if (j == i) continue;
        s -= a.val[k] * (j >= lo && j < hi ? x[j] : other[j]);
      }
      x[i] = s * inv_d[i];
    }
  }
}

/// y = A x over the rows of A, threaded when the matrix is large enough to pay.
void multiply(const CsrMatrix& a, const std::vector<double>& x, double* y) {
  const std::size_t n = a.rows;
#pragma omp parallel for num_threads(threads_for(n)) schedule(static)
  for (std::size_t r = 0; r < n; ++r) {
    double s = 0.0;
    for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k) s += a.val[k] * x[a.col[k]];
    y[r] = s;
  }
}

void check_csr(const CsrMatrix& m, std::size_t cols, const std::string& what) {
  if (m.row_start.size() != m.rows + 1 || m.col.size() != m.val.size() ||
      m.row_start.back() != m.col.size())
    throw std::invalid_argument("multigrid: " + what + " is not a consistent CSR matrix");
  for (std::uint32_t c : m.col)
    if (c >= cols) throw std::invalid_argument("multigrid: " + what + " has a column out of range");
}

}  // namespace

CsrMatrix transpose(const CsrMatrix& a, std::size_t cols) {
  CsrMatrix t;
  t.rows = cols;
  t.row_start.assign(cols + 1, 0);
  for (std::uint32_t c : a.col) ++t.row_start[c + 1];
  for (std::size_t r = 0; r < cols; ++r) t.row_start[r + 1] += t.row_start[r];
  t.col.resize(a.col.size());
  t.val.resize(a.val.size());
  std::vector<std::uint32_t> next(t.row_start.begin(), t.row_start.end() - 1);
  for (std::size_t r = 0; r < a.rows; ++r)
    for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k) {
      const std::uint32_t dst = next[a.col[k]]++;
      t.col[dst] = static_cast<std::uint32_t>(r);
      t.val[dst] = a.val[k];
    }
  return t;
}

void VCycle::build(std::vector<CsrMatrix> a, std::vector<CsrMatrix> p) {
  levels_.clear();
  if (a.empty()) return;
  if (p.size() + 1 != a.size())
    throw std::invalid_argument("multigrid: need one interpolation fewer than levels");
  for (std::size_t l = 0; l < a.size(); ++l) {
    check_csr(a[l], a[l].rows, "level " + std::to_string(l) + " matrix");
    if (l + 1 < a.size()) {
      if (p[l].rows != a[l].rows)
        throw std::invalid_argument("multigrid: interpolation " + std::to_string(l) +
                                    " does not have its level's rows");
      check_csr(p[l], a[l + 1].rows, "interpolation " + std::to_string(l));
    }
  }
  levels_.resize(a.size());
  for (std::size_t l = 0; l < a.size(); ++l) {
    Level& v = levels_[l];
    v.a = std::move(a[l]);
    const std::size_t n = v.a.rows;
    v.inv_d.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = v.a.row_start[i]; k < v.a.row_start[i + 1]; ++k)
        if (v.a.col[k] == i && v.a.val[k] != 0.0) v.inv_d[i] = 1.0 / v.a.val[k];
    v.b.assign(n, 0.0), v.x.assign(n, 0.0), v.t.assign(n, 0.0);
  }
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    levels_[l].p = std::move(p[l]);
    levels_[l].r = transpose(levels_[l].p, levels_[l + 1].a.rows);
  }
  const CsrMatrix& c = levels_.back().a;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(Eigen::Index(c.rows), Eigen::Index(c.rows));
  for (std::size_t i = 0; i < c.rows; ++i)
    for (std::uint32_t k = c.row_start[i]; k < c.row_start[i + 1]; ++k)
      dense(Eigen::Index(i), Eigen::Index(c.col[k])) += c.val[k];
  Eigen::FullPivLU<Eigen::MatrixXd> check(dense);
  if (c.rows > 0 && !check.isInvertible()) {
    levels_.clear();
    throw std::invalid_argument("multigrid: the coarsest matrix is singular");
  }
  coarse_.compute(dense);
  coarse_rhs_.resize(Eigen::Index(c.rows));
}

void VCycle::apply(std::span<const double> b, std::span<double> x) {
  if (levels_.empty()) return;
  Level& top = levels_[0];
  std::copy(b.begin(), b.end(), top.b.begin());
  cycle(0);
  std::copy(top.x.begin(), top.x.end(), x.begin());
}

void VCycle::cycle(std::size_t l) {
  Level& v = levels_[l];
  const std::size_t n = v.a.rows;
  if (l + 1 == levels_.size()) {  // coarsest: exact solve
    for (std::size_t i = 0; i < n; ++i) coarse_rhs_[Eigen::Index(i)] = v.b[i];
    const Eigen::VectorXd s = coarse_.solve(coarse_rhs_);
    for (std::size_t i = 0; i < n; ++i) v.x[i] = s[Eigen::Index(i)];
    return;
  }
  Level& c = levels_[l + 1];
  forward_sweep_from_zero(v.a, v.inv_d, v.b, v.x);
  multiply(v.a, v.x, v.t.data());
  const int nt = threads_for(n);
#pragma omp parallel for num_threads(nt) schedule(static)
  for (std::size_t i = 0; i < n; ++i) v.t[i] = v.b[i] - v.t[i];
  multiply(v.r, v.t, c.b.data());
  cycle(l + 1);
#pragma omp parallel for num_threads(nt) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0;
    for (std::uint32_t k = v.p.row_start[i]; k < v.p.row_start[i + 1]; ++k)
      s += v.p.val[k] * c.x[v.p.col[k]];
    v.x[i] += s;
  }
  backward_sweep(v.a, v.inv_d, v.b, v.x, v.t);
}

}  // namespace hywave::pressure
