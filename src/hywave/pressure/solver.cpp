// Name registry of the pressure solvers.
#include "hywave/pressure/solver.hpp"

#include <functional>
#include <map>
#include <cmath>
#include <stdexcept>

#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {
using Factory = std::function<std::unique_ptr<PressureSolver>(double, int)>;
const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r = {
      {"auto", make_auto_solver},
      {"cg_jacobi", make_jacobi_cg},
      {"bicgstab_jacobi", make_jacobi_bicgstab},
  };
  return r;
}
class AutoSolver final : public PressureSolver {
 public:
  AutoSolver(double tol, int max_it)
      : cg_(make_jacobi_cg(tol, max_it)), bicgstab_(make_jacobi_bicgstab(tol, max_it)) {}
  std::string name() const override { return "auto"; }
  SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                  std::span<double> x) override {
    return a.symmetric() ? cg_->solve(a, b, x) : bicgstab_->solve(a, b, x);
  }

 private:
  std::unique_ptr<PressureSolver> cg_, bicgstab_;
};
}  // namespace

void jacobi_inverse(const LinearOperator& a, std::vector<double>& inv_diag) {
  const std::size_t n = a.rows();
  inv_diag.resize(n);
  a.diagonal(inv_diag);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) inv_diag[i] = inv_diag[i] > 0 ? 1.0 / inv_diag[i] : 1.0;
}

double rhs_norm_or_zero_solution(std::span<const double> b, std::span<double> x, SolveInfo& info) {
  const std::size_t n = b.size();
  const double bnorm = std::sqrt(par::sum(n, [&](std::size_t i) { return b[i] * b[i]; }));
  if (n == 0 || bnorm == 0.0) {
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.0;
    info.converged = true;
    return 0.0;
  }
  return bnorm;
}

std::unique_ptr<PressureSolver> make_auto_solver(double tolerance, int max_iterations) {
  return std::make_unique<AutoSolver>(tolerance, max_iterations);
}

std::vector<std::string> pressure_solver_names() {
  std::vector<std::string> names;
  for (const auto& [name, f] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations) {
  const auto it = registry().find(name);
  if (it == registry().end()) throw std::invalid_argument("unknown pressure solver '" + name + "'");
  return it->second(tolerance, max_iterations);
}

}  // namespace hywave::pressure
