// Right-preconditioned BiCGSTAB (van der Vorst 1992, Algorithm "Bi-CGSTAB") with any
// preconditioner (Jacobi or AMG, preconditioner.hpp), for the unsymmetric PPE of an implicitly
// coupled hybrid run. Work vectors are kept between calls; all reductions are reproducible for a
// given thread count.
#include <cmath>

#include "hywave/io/checkpoint.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {

class Bicgstab final : public PressureSolver {
 public:
  Bicgstab(double tol, int max_it, std::unique_ptr<Preconditioner> m)
      : tol_(tol), max_it_(max_it), m_(std::move(m)) {}
  void save_state(io::CheckpointWriter& w) const override { m_->save_state(w); }
  void load_state(io::CheckpointReader& r) override { m_->load_state(r); }
  std::string name() const override { return "bicgstab_" + m_->name(); }

  SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                  std::span<double> x) override {
    const std::size_t n = a.rows();
    for (auto* v : {&r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_}) v->resize(n);
    // Only p and v are read before they are written (the first direction update); the others
    // are overwritten, so they are not cleared.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p_[i] = v_[i] = 0.0;
    SolveInfo info;
    const auto dot = [n](const std::vector<double>& u, const std::vector<double>& w) {
      return par::sum(n, [&](std::size_t i) { return u[i] * w[i]; });
    };
    const double bnorm = rhs_norm_or_zero_solution(b, x, info);
    if (bnorm == 0.0) return info;
    m_->setup(a);
    a.multiply(x, t_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) r_[i] = r0_[i] = b[i] - t_[i];
    double rnorm = std::sqrt(dot(r_, r_));
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    int it = 0;
    while (rnorm > tol_ * bnorm && it < max_it_) {
      const double rho_new = dot(r0_, r_);
      if (!(std::abs(rho_new) > 0.0)) break;  // breakdown (or NaN)
      const double beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) p_[i] = r_[i] + beta * (p_[i] - omega * v_[i]);
      m_->apply(p_, y_);
      a.multiply(y_, v_);
      const double r0v = dot(r0_, v_);
      if (!(std::abs(r0v) > 0.0)) break;
      alpha = rho / r0v;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) s_[i] = r_[i] - alpha * v_[i];
      const double snorm = std::sqrt(dot(s_, s_));
      ++it;
      if (snorm <= tol_ * bnorm) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) x[i] += alpha * y_[i];
        rnorm = snorm;
        break;
      }
      m_->apply(s_, z_);
      a.multiply(z_, t_);
      const double tt = dot(t_, t_);
      omega = tt > 0.0 ? dot(t_, s_) / tt : 0.0;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * y_[i] + omega * z_[i];
        r_[i] = s_[i] - omega * t_[i];
      }
      rnorm = std::sqrt(dot(r_, r_));
      if (!(std::abs(omega) > 0.0)) break;
    }
    info.iterations = it;
    info.relative_residual = rnorm / bnorm;
    info.converged = std::isfinite(rnorm) && rnorm <= tol_ * bnorm;
    return info;
  }

 private:
  double tol_;
  int max_it_;
  std::unique_ptr<Preconditioner> m_;
  std::vector<double> r_, r0_, p_, v_, s_, t_, y_, z_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_bicgstab(double tolerance, int max_iterations,
                                              std::unique_ptr<Preconditioner> m) {
  return std::make_unique<Bicgstab>(tolerance, max_iterations, std::move(m));
}

}  // namespace hywave::pressure
