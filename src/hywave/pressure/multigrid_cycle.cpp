#include "hywave/pressure/multigrid_cycle.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hywave/pressure/row_dot.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {

/// Levels smaller than this many rows per thread are swept by one thread: below it the
/// parallel region costs more than it saves (and hybrid blocks would weaken the smoother).
constexpr std::size_t kMinRowsPerThread = 2000;

int threads_for(std::size_t n) {
  const int t = omp_get_max_threads();
  return n >= kMinRowsPerThread * std::size_t(std::max(t, 1)) ? t : 1;
}

/// Row blocks of the hybrid sweeps for nt threads: block t is [blocks[t], blocks[t + 1]), cut so
/// that each holds about the same number of stored entries (the sweeps stream them; rows at
/// walls and near the free surface have fewer than interior ones, so equal row counts leave one
/// thread waiting for the other). Depends only on the matrix and nt.
void balanced_blocks(const std::vector<std::uint32_t>& row_start, std::size_t rows, int nt,
                     std::vector<std::size_t>& blocks) {
  blocks.assign(std::size_t(nt) + 1, rows);
  blocks[0] = 0;
  const double total = rows ? double(row_start[rows]) : 0.0;
  for (int t = 1; t < nt; ++t) {  // the first row whose entries start at or past t/nt of them
    const double target = total * t / nt;
    const auto it = std::lower_bound(row_start.begin(), row_start.begin() + std::ptrdiff_t(rows),
                                     target, [](std::uint32_t v, double x) { return v < x; });
    blocks[std::size_t(t)] = std::size_t(it - row_start.begin());
  }
}

/// x = (D + L_B)^-1 b, forward Gauss-Seidel from a zero guess (L_B: the strictly lower part
/// within each thread's block; columns outside it read the zero guess), then the residual
/// r = b - A x. By the sweep's own equations that residual is -(U x) - (the block-external lower
/// part) x, so only the upper half of each row is read again (and, with more than one thread,
/// the lower entries left of the block).
void forward_sweep_and_residual(const SweepMatrix& m, const std::vector<double>& b,
                                std::vector<double>& x, std::vector<double>& r) {
  const CsrMatrixF& a = m.a;
  const auto &mid = m.mid, &min_lower = m.min_lower;
  const auto& inv_d = m.inv_d;
  const auto& blocks = m.blocks;
  const int nt = int(blocks.size()) - 1;
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = blocks[t], hi = blocks[t + 1];
    for (std::size_t i = lo; i < hi; ++i) {
      if (inv_d[i] == 0.0) {
        x[i] = 0.0;
        continue;
      }
      double s;
      if (min_lower[i] >= lo) {
        s = b[i] - row_dot(a.val.data(), a.col.data(), x.data(), a.row_start[i], mid[i]);
      } else {  // reaches into an earlier block, which is still at the zero guess
        s = b[i];
        for (std::uint32_t k = a.row_start[i]; k < mid[i]; ++k)
          if (a.col[k] >= lo) s -= a.val[k] * x[a.col[k]];
      }
      x[i] = s * inv_d[i];
    }
#pragma omp barrier
    for (std::size_t i = lo; i < hi; ++i) {
      double s = row_dot(a.val.data(), a.col.data(), x.data(), mid[i], a.row_start[i + 1]);
      if (inv_d[i] == 0.0) {  // the sweep left this row alone: its whole residual
        s += row_dot(a.val.data(), a.col.data(), x.data(), a.row_start[i], mid[i]);
        r[i] = b[i] - s;
        continue;
      }
      if (min_lower[i] < lo)  // only rows near the block's start reach into the block before
        for (std::uint32_t k = a.row_start[i]; k < mid[i]; ++k)
          if (a.col[k] < lo) s += a.val[k] * x[a.col[k]];
      r[i] = -s;
    }
  }
}

/// x = x0 + (D + U_B)^-1 (b - A x0), backward Gauss-Seidel, the adjoint of the forward sweep,
/// from x0 (in `old`; x's own values are not read). Lower entries and columns of other blocks
/// read x0, the block's upper entries the values just swept.
void backward_sweep(const SweepMatrix& m, const std::vector<double>& b,
                    const std::vector<double>& old, std::vector<double>& x) {
  const CsrMatrixF& a = m.a;
  const auto &mid = m.mid, &max_upper = m.max_upper;
  const auto& inv_d = m.inv_d;
  const auto& blocks = m.blocks;
  const int nt = int(blocks.size()) - 1;
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = blocks[t], hi = blocks[t + 1];
    for (std::size_t i = hi; i-- > lo;) {
      if (inv_d[i] == 0.0) {
        x[i] = old[i];
        continue;
      }
      double s = b[i] - row_dot(a.val.data(), a.col.data(), old.data(), a.row_start[i], mid[i]);
      if (max_upper[i] < hi) {
        s -= row_dot(a.val.data(), a.col.data(), x.data(), mid[i], a.row_start[i + 1]);
      } else {  // reaches into a later block, which keeps x0
        for (std::uint32_t k = mid[i]; k < a.row_start[i + 1]; ++k) {
          const std::size_t j = a.col[k];
          s -= a.val[k] * (j < hi ? x[j] : old[j]);
        }
      }
      x[i] = s * inv_d[i];
    }
  }
}

/// y = A x over the rows of A, threaded when the matrix is large enough to pay.
template <class M>
void multiply(const M& a, const std::vector<double>& x, double* y) {
  const std::size_t n = a.rows;
#pragma omp parallel for num_threads(threads_for(n)) schedule(static)
  for (std::size_t r = 0; r < n; ++r) {
    y[r] = row_dot(a.val.data(), a.col.data(), x.data(), a.row_start[r], a.row_start[r + 1]);
  }
}

/// Fills f with `rows` rows in two threaded passes: count(i) is the number of entries of row i,
/// then fill(i, d) writes them to f.col and f.val from index d on.
template <class Count, class Fill>
void fill_rows(CsrMatrixF& f, std::size_t rows, Count count, Fill fill) {
  f.rows = rows;
  f.row_start.resize(rows + 1);
  f.row_start[0] = 0;
#pragma omp parallel for num_threads(threads_for(rows)) schedule(static)
  for (std::size_t i = 0; i < rows; ++i) f.row_start[i + 1] = count(i);
  for (std::size_t i = 0; i < rows; ++i) f.row_start[i + 1] += f.row_start[i];
  f.col.resize(f.row_start[rows]);
  f.val.resize(f.row_start[rows]);
#pragma omp parallel for num_threads(threads_for(rows)) schedule(static)
  for (std::size_t i = 0; i < rows; ++i) fill(i, f.row_start[i]);
}

/// The sweeps' copy of a square matrix: each row's strictly lower entries, then its strictly
/// upper ones (each in their stored order), rounded to single precision (see to_single), without
/// the diagonal: mid[i] is where row i's upper part starts, inv_d[i] = 1 / a_ii as the sweeps see
/// it (0 where there is no non-zero diagonal), with min_lower and the threads' row blocks.
/// Threaded: a reused hierarchy's finest level is made by it every time step.
void split_to_single(const CsrMatrix& a, SweepMatrix& m) {
  CsrMatrixF& f = m.a;
  auto &mid = m.mid, &min_lower = m.min_lower, &max_upper = m.max_upper;
  auto& inv_d = m.inv_d;
  mid.resize(a.rows);
  min_lower.resize(a.rows);
  max_upper.resize(a.rows);
  inv_d.resize(a.rows);
  fill_rows(
      f, a.rows,
      [&](std::size_t i) {
        std::uint32_t off = 0;
        for (std::uint32_t k = a.row_start[i]; k < a.row_start[i + 1]; ++k) off += a.col[k] != i;
        return off;
      },
      [&](std::size_t i, std::uint32_t d) {
        double inv = 0.0;
        std::uint32_t lowest = std::uint32_t(i), highest = std::uint32_t(i);
        for (std::uint32_t k = a.row_start[i]; k < a.row_start[i + 1]; ++k)
          if (a.col[k] < i) {
            f.col[d] = a.col[k], f.val[d++] = float(a.val[k]);
            lowest = std::min(lowest, a.col[k]);
          }
        mid[i] = d;
        min_lower[i] = lowest;
        for (std::uint32_t k = a.row_start[i]; k < a.row_start[i + 1]; ++k) {
          if (a.col[k] > i) {
            f.col[d] = a.col[k], f.val[d++] = float(a.val[k]);
            highest = std::max(highest, a.col[k]);
          }
          if (a.col[k] == i && float(a.val[k]) != 0.0f) inv = 1.0 / double(float(a.val[k]));
        }
        inv_d[i] = inv;
        max_upper[i] = highest;
      });
  balanced_blocks(f.row_start, f.rows, threads_for(f.rows), m.blocks);
}

/// The matrix with its entries rounded to single precision, for the cycle's sweeps and
/// transfers: they stream these entries, and 4 bytes an entry instead of 8 cut that traffic by a
/// third. The cycle stays an exact linear map (the one of the rounded hierarchy), symmetric
/// where the hierarchy is (equal entries round equally), and it sums in double precision.
CsrMatrixF to_single(CsrMatrix&& a) {
  CsrMatrixF f;
  f.rows = a.rows;
  f.row_start = std::move(a.row_start);
  f.col = std::move(a.col);
  f.val.assign(a.val.begin(), a.val.end());
  return f;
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
  // The coarsest matrix, dense, for its direct solve (the rcond test of bem/solver.cpp), unless
  // it is too large for that (kMaxDirectRows): then it is smoothed like the other levels.
  const CsrMatrix& c = a.back();
  coarse_direct_ = c.rows <= kMaxDirectRows;
  coarse_ = Eigen::PartialPivLU<Eigen::MatrixXd>();
  if (coarse_direct_) {
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(Eigen::Index(c.rows), Eigen::Index(c.rows));
    for (std::size_t i = 0; i < c.rows; ++i)
      for (std::uint32_t k = c.row_start[i]; k < c.row_start[i + 1]; ++k)
        dense(Eigen::Index(i), Eigen::Index(c.col[k])) += c.val[k];
    coarse_.compute(dense);
    if (c.rows > 0 && !(coarse_.rcond() > 1e-14))
      throw std::invalid_argument("multigrid: the coarsest matrix is singular");
  }
  levels_.resize(a.size());
  for (std::size_t l = 0; l < a.size(); ++l) {
    Level& v = levels_[l];
    const std::size_t n = a[l].rows;
    v.b.assign(n, 0.0), v.x.assign(n, 0.0), v.t.assign(n, 0.0);
    const bool coarsest = l + 1 == levels_.size();
    if (!coarsest || !coarse_direct_) split_to_single(a[l], v.a);
    if (!coarsest) {
      CsrMatrix r = transpose(p[l], a[l + 1].rows);
      v.p = to_single(std::move(p[l]));
      v.r = to_single(std::move(r));
    }
  }
  p0_built_ = levels_.size() > 1 ? levels_[0].p : CsrMatrixF{};
  r0_built_ = levels_.size() > 1 ? levels_[0].r : CsrMatrixF{};
}

bool VCycle::replace_finest(const CsrMatrix& a, std::span<const std::int32_t> old_of_new) {
  if (levels_.size() < 2) return false;
  if (old_of_new.size() != a.rows)
    throw std::invalid_argument("multigrid: the row map does not have the new matrix's rows");
  const std::size_t n = a.rows, coarse = levels_[1].b.size();
  const CsrMatrixF& p0 = p0_built_;
  for (std::int32_t o : old_of_new)
    if (o >= std::int32_t(p0.rows))
      throw std::invalid_argument("multigrid: the row map points past the set-up's rows");
  Level& v = levels_[0];
  split_to_single(a, v.a);
  // P_0's rows follow their fine rows; a row the set-up did not have gets none.
  fill_rows(
      v.p, n,
      [&](std::size_t i) {
        const std::int32_t o = old_of_new[i];
        return o >= 0 ? p0.row_start[o + 1] - p0.row_start[o] : 0u;
      },
      [&](std::size_t i, std::uint32_t d) {
        const std::int32_t o = old_of_new[i];
        if (o < 0) return;
        std::copy(p0.col.begin() + p0.row_start[o], p0.col.begin() + p0.row_start[o + 1],
                  v.p.col.begin() + d);
        std::copy(p0.val.begin() + p0.row_start[o], p0.val.begin() + p0.row_start[o + 1],
                  v.p.val.begin() + d);
      });
  // R_0 = P_0^T: the set-up's restriction with its columns renumbered to the new rows (the
  // same entries as transposing the P_0 above, each row's in the set-up's order).
  std::vector<std::int32_t>& new_of_old = new_of_old_;
  new_of_old.assign(p0.rows, -1);
#pragma omp parallel for num_threads(threads_for(n)) schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (old_of_new[i] >= 0) new_of_old[std::size_t(old_of_new[i])] = std::int32_t(i);
  const CsrMatrixF& r0 = r0_built_;
  fill_rows(
      v.r, coarse,
      [&](std::size_t c) {
        std::uint32_t kept = 0;
        for (std::uint32_t k = r0.row_start[c]; k < r0.row_start[c + 1]; ++k)
          kept += new_of_old[r0.col[k]] >= 0;
        return kept;
      },
      [&](std::size_t c, std::uint32_t d) {
        for (std::uint32_t k = r0.row_start[c]; k < r0.row_start[c + 1]; ++k) {
          const std::int32_t j = new_of_old[r0.col[k]];
          if (j >= 0) v.r.col[d] = std::uint32_t(j), v.r.val[d++] = r0.val[k];
        }
      });
  v.b.assign(n, 0.0), v.x.assign(n, 0.0), v.t.assign(n, 0.0);
  return true;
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
  const std::size_t n = v.b.size();
  if (l + 1 == levels_.size() && !coarse_direct_) {  // coarsest, too large to factorize
    forward_sweep_and_residual(v.a, v.b, v.x, v.t);
    std::copy(v.x.begin(), v.x.end(), v.t.begin());
    backward_sweep(v.a, v.b, v.t, v.x);
    return;
  }
  if (l + 1 == levels_.size()) {  // coarsest: exact solve, in place (no allocation)
    const auto rows = Eigen::Index(n);
    Eigen::Map<Eigen::VectorXd>(v.x.data(), rows) =
        coarse_.solve(Eigen::Map<const Eigen::VectorXd>(v.b.data(), rows));
    return;
  }
  Level& c = levels_[l + 1];
  forward_sweep_and_residual(v.a, v.b, v.x, v.t);
  multiply(v.r, v.t, c.b.data());  // restriction
  cycle(l + 1);
  // Coarse-grid correction into t (the backward sweep's starting point).
#pragma omp parallel for num_threads(threads_for(n)) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    v.t[i] = v.x[i] + row_dot(v.p.val.data(), v.p.col.data(), c.x.data(), v.p.row_start[i],
                              v.p.row_start[i + 1]);
  }
  backward_sweep(v.a, v.b, v.t, v.x);
}

}  // namespace hywave::pressure
