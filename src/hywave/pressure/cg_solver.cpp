// Preconditioned conjugate gradients (Hestenes & Stiefel 1952) with any symmetric positive
// definite preconditioner (Jacobi or AMG, preconditioner.hpp). Work vectors are kept between
// calls; all reductions are reproducible for a given thread count.
#include <cmath>
#include <stdexcept>

#include "hywave/io/checkpoint.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {

class Cg final : public PressureSolver {
 public:
  Cg(double tol, int max_it, std::unique_ptr<Preconditioner> m)
      : tol_(tol), max_it_(max_it), m_(std::move(m)) {}
  void save_state(io::CheckpointWriter& w) const override { m_->save_state(w); }
  void load_state(io::CheckpointReader& r) override { m_->load_state(r); }
  std::string name() const override { return "cg_" + m_->name(); }

  SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                  std::span<double> x) override {
    if (!a.symmetric())
      throw std::invalid_argument(
          "pressure solver " + name() +
          " needs a symmetric matrix; the implicit MPS/BEM "
          "coupling makes it unsymmetric: use pressure.solver auto, gmres_" +
          m_->name() + " or bicgstab_" + m_->name());
    const std::size_t n = a.rows();
    r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n);
    SolveInfo info;
    const double bnorm = rhs_norm_or_zero_solution(b, x, info);
    if (bnorm == 0.0) return info;
    m_->setup(a);
    a.multiply(x, q_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) r_[i] = b[i] - q_[i];
    m_->apply(r_, z_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p_[i] = z_[i];
    double rz = par::sum(n, [&](std::size_t i) { return r_[i] * z_[i]; });
    double rnorm = std::sqrt(par::sum(n, [&](std::size_t i) { return r_[i] * r_[i]; }));
    int it = 0;
    while (rnorm > tol_ * bnorm && it < max_it_) {
      a.multiply(p_, q_);
      const double pq = par::sum(n, [&](std::size_t i) { return p_[i] * q_[i]; });
      if (!(pq > 0.0)) break;  // breakdown: not positive definite, or NaN
      const double alpha = rz / pq;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
      }
      m_->apply(r_, z_);
      const double rz_new = par::sum(n, [&](std::size_t i) { return r_[i] * z_[i]; });
      rnorm = std::sqrt(par::sum(n, [&](std::size_t i) { return r_[i] * r_[i]; }));
      const double beta = rz_new / rz;
      rz = rz_new;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) p_[i] = z_[i] + beta * p_[i];
      ++it;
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
  std::vector<double> r_, z_, p_, q_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_cg(double tolerance, int max_iterations,
                                        std::unique_ptr<Preconditioner> m) {
  return std::make_unique<Cg>(tolerance, max_iterations, std::move(m));
}

}  // namespace hywave::pressure
