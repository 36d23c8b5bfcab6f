// Linear solvers for the pressure Poisson equation behind one small interface, chosen by name.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hywave/pressure/linear_operator.hpp"

namespace hywave::pressure {

struct SolveInfo {
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||b - A x|| / ||b||
  bool converged = false;
};

/// Solves A x = b; x holds the initial guess (warm start). Conjugate gradients need a symmetric
/// positive definite A; BiCGSTAB takes any non-singular A; "auto" picks by A.symmetric().
class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                          std::span<double> x) = 0;
  SolveInfo solve(const CsrMatrix& a, std::span<const double> b, std::span<double> x) {
    return solve(CsrOperator(a), b, x);
  }
  virtual std::string name() const = 0;
};

/// Shared by the Krylov solvers: inv_diag = 1 / diag(A) (1 where the diagonal is not positive).
void jacobi_inverse(const LinearOperator& a, std::vector<double>& inv_diag);
/// ||b||; when it is 0 (or A is empty) sets x = 0 and info to converged and returns 0.
double rhs_norm_or_zero_solution(std::span<const double> b, std::span<double> x, SolveInfo& info);

/// Names accepted by make_pressure_solver (the case key pressure.solver).
std::vector<std::string> pressure_solver_names();

/// Throws std::invalid_argument for an unknown name.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations);

/// The concrete solvers (one file each).
std::unique_ptr<PressureSolver> make_jacobi_cg(double tolerance, int max_iterations);
std::unique_ptr<PressureSolver> make_jacobi_bicgstab(double tolerance, int max_iterations);
std::unique_ptr<PressureSolver> make_auto_solver(double tolerance, int max_iterations);

}  // namespace hywave::pressure
