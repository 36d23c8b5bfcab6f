// Restarted flexible GMRES (Saad & Schultz 1986; the flexible, right-preconditioned form of
// Saad 1993) with any preconditioner (Jacobi or AMG, preconditioner.hpp), for the unsymmetric PPE
// of an implicitly coupled hybrid run. One operator product and one preconditioner application
// per iteration, against BiCGSTAB's two of each: where the operator product is expensive (the
// coupled PPE's carries a dense BEM product, coupling/interface.hpp) and the preconditioner
// makes the iteration count small, that saves products (solver.cpp says how many).
//
// Arnoldi with classical Gram-Schmidt: one sweep over the basis for all the projections and one
// for the update, so a pass synchronises the threads twice whatever the basis size; a second
// pass only when the first cancelled most of the vector (orthogonalise). The preconditioned
// directions z_j are kept (flexible GMRES), so the solution update needs no further
// preconditioner application. The residual norm is the one the Givens-rotated least-squares
// problem gives; each restart recomputes the true residual. Work vectors are kept between calls;
// every reduction is formed per fixed thread block and combined in block order, so a run is
// reproducible for a given thread count.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "hywave/io/checkpoint.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {

constexpr int kMaxThreads = 64;
/// Most basis vectors of a cycle (the restart length is clamped to it).
constexpr int kMaxBasis = 64;

/// sum_{lo<=i<hi} a_i b_i with four interleaved partial sums (a fixed order: reproducible), so
/// that the additions need not wait for each other.
double block_dot(const double* a, const double* b, std::size_t lo, std::size_t hi) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = lo;
  for (; i + 4 <= hi; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < hi; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

class Gmres final : public PressureSolver {
 public:
  Gmres(double tol, int max_it, int restart, std::unique_ptr<Preconditioner> m)
      : tol_(tol),
        max_it_(max_it),
        m_restart_(std::clamp(restart, 1, kMaxBasis)),
        m_(std::move(m)) {}
  void save_state(io::CheckpointWriter& w) const override { m_->save_state(w); }
  void load_state(io::CheckpointReader& r) override { m_->load_state(r); }
  std::string name() const override { return "gmres_" + m_->name(); }

  SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                  std::span<double> x) override {
    const std::size_t n = a.rows();
    const int m = m_restart_;
    v_.resize(static_cast<std::size_t>(m + 1));
    z_.resize(static_cast<std::size_t>(m));
    for (auto& v : v_) v.resize(n);
    for (auto& z : z_) z.resize(n);
    h_.assign(static_cast<std::size_t>((m + 1) * m), 0.0);
    SolveInfo info;
    const double bnorm = rhs_norm_or_zero_solution(b, x, info);
    if (bnorm == 0.0) return info;
    m_->setup(a);
    int it = 0;
    double rnorm = 0.0;
    bool breakdown = false;
    while (true) {
      // True residual at every (re)start, and after a breakdown.
      a.multiply(x, v_[0]);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) v_[0][i] = b[i] - v_[0][i];
      rnorm = std::sqrt(par::sum(n, [&](std::size_t i) { return v_[0][i] * v_[0][i]; }));
      if (!(rnorm > tol_ * bnorm) || it >= max_it_ || breakdown) break;
      const double inv = 1.0 / rnorm;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) v_[0][i] *= inv;
      std::fill(g_.begin(), g_.end(), 0.0);
      g_[0] = rnorm;
      int k = 0;  // basis vectors used in this cycle
      while (k < m && it < max_it_) {
        m_->apply(v_[k], z_[k]);
        double* w = v_[static_cast<std::size_t>(k) + 1].data();  // becomes the next basis vector
        a.multiply(z_[k], v_[static_cast<std::size_t>(k) + 1]);
        double* hk = &h_[static_cast<std::size_t>(k) * (m + 1)];  // column k, k + 2 entries
        const double wnorm = orthogonalise(k + 1, hk, w, n);
        hk[k + 1] = wnorm;
        ++it;
        // The previous rotations on the new column, then the one that zeroes its last entry.
        for (int j = 0; j < k; ++j) {
          const double t = cs_[j] * hk[j] + sn_[j] * hk[j + 1];
          hk[j + 1] = -sn_[j] * hk[j] + cs_[j] * hk[j + 1];
          hk[j] = t;
        }
        const double r = std::hypot(hk[k], hk[k + 1]);
        if (!(r > 0.0) || !std::isfinite(r)) {
          breakdown = true;  // singular (or NaN): stop with what the cycle has
          break;
        }
        cs_[k] = hk[k] / r;
        sn_[k] = hk[k + 1] / r;
        hk[k] = r;
        hk[k + 1] = 0.0;
        g_[k + 1] = -sn_[k] * g_[k];
        g_[k] = cs_[k] * g_[k];
        ++k;
        rnorm = std::abs(g_[k]);
        if (rnorm <= tol_ * bnorm || !(wnorm > 0.0)) break;  // converged, or an exact solution
        const double s = 1.0 / wnorm;
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) w[i] *= s;
      }
      // y = R^-1 g (back-substitution on the rotated Hessenberg matrix), x += Z y.
      for (int j = k - 1; j >= 0; --j) {
        double s = g_[j];
        for (int l = j + 1; l < k; ++l) s -= h_[static_cast<std::size_t>(l) * (m + 1) + j] * y_[l];
        y_[j] = s / h_[static_cast<std::size_t>(j) * (m + 1) + j];
      }
      if (k > 0) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          double s = 0.0;
          for (int j = 0; j < k; ++j) s += y_[j] * z_[j][i];
          x[i] += s;
        }
      }
      if (!breakdown && rnorm <= tol_ * bnorm) break;  // the least-squares residual; no restart
    }
    info.iterations = it;
    info.relative_residual = rnorm / bnorm;
    info.converged = std::isfinite(rnorm) && rnorm <= tol_ * bnorm;
    return info;
  }

 private:
  /// w -= V h over the first `k` basis vectors by classical Gram-Schmidt, repeated once when
  /// the first pass cancelled most of w (||w|| fell below 1/sqrt(2) of its length: the test of
  /// Daniel, Gragg, Kaufman & Stewart 1976), h the sum of the passes' projections; returns ||w||.
  double orthogonalise(int k, double* h, double* w, std::size_t n) {
    for (int j = 0; j < k; ++j) h[j] = 0.0;
    constexpr std::size_t kStride = kMaxBasis + 1;
    const double* vp[kMaxBasis];
    for (int j = 0; j < k; ++j) vp[j] = v_[static_cast<std::size_t>(j)].data();
    std::array<double, kMaxThreads * kStride> partial;  // per block: k projections and ||w||^2
    std::array<double, kMaxThreads> partial_norm{};
    double proj[kStride];
    const int nt = std::min(omp_get_max_threads(), kMaxThreads);
    double before = 0.0, after = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel num_threads(nt)
      {
        const int t = omp_get_thread_num(), T = omp_get_num_threads();
        const std::size_t lo = par::block_begin(n, t, T), hi = par::block_begin(n, t + 1, T);
        double* pt = &partial[static_cast<std::size_t>(t) * kStride];
        for (int j = 0; j < k; ++j) pt[j] = block_dot(vp[j], w, lo, hi);
        pt[k] = pass == 0 ? block_dot(w, w, lo, hi) : 0.0;
#pragma omp barrier
#pragma omp single
        for (int j = 0; j <= k; ++j) {
          double s = 0.0;
          for (int u = 0; u < T; ++u) s += partial[static_cast<std::size_t>(u) * kStride + j];
          proj[j] = s;
        }
        // (the implicit barrier of single)
        for (int j = 0; j < k; ++j) {
          const double* vj = vp[j];
          const double pj = proj[j];
          for (std::size_t i = lo; i < hi; ++i) w[i] -= pj * vj[i];
        }
        partial_norm[t] = block_dot(w, w, lo, hi);
      }
      for (int j = 0; j < k; ++j) h[j] += proj[j];
      if (pass == 0) before = std::sqrt(proj[k]);
      double norm2 = 0.0;
      for (int t = 0; t < nt; ++t) norm2 += partial_norm[t];
      after = std::sqrt(norm2);
      if (!(after < std::numbers::sqrt2 / 2.0 * before))
        break;  // kept most of w: orthogonal enough
    }
    return after;
  }

  double tol_;
  int max_it_;
  int m_restart_;
  std::unique_ptr<Preconditioner> m_;
  std::vector<std::vector<double>> v_, z_;  // Arnoldi basis (m + 1) and preconditioned directions
  std::vector<double> h_;                   // column-major (m + 1) x m
  std::array<double, kMaxBasis + 1> g_{}, cs_{}, sn_{}, y_{};
};

}  // namespace

std::unique_ptr<PressureSolver> make_gmres(double tolerance, int max_iterations, int restart,
                                           std::unique_ptr<Preconditioner> m) {
  return std::make_unique<Gmres>(tolerance, max_iterations, restart, std::move(m));
}

}  // namespace hywave::pressure
