// Linear solvers for the pressure Poisson equation behind one small interface, chosen by name.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hywave/pressure/linear_operator.hpp"
#include "hywave/pressure/preconditioner.hpp"

namespace hywave::io {
class CheckpointWriter;
class CheckpointReader;
}  // namespace hywave::io

namespace hywave::pressure {

struct SolveInfo {
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||b - A x|| / ||b||
  bool converged = false;
};

/// Solves A x = b; x holds the initial guess (warm start). Conjugate gradients need a symmetric
/// positive definite A; BiCGSTAB and GMRES take any non-singular A. Each comes with a Jacobi or an
/// AMG preconditioner ("cg_jacobi", "gmres_amg", ...); "auto" picks the Krylov method by
/// A.symmetric() (CG, else GMRES under AMG and BiCGSTAB under Jacobi) and the preconditioner by
/// size: AMG from amg_min_rows unknowns on (when hywave has hypre), Jacobi below.
class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                          std::span<double> x) = 0;
  SolveInfo solve(const CsrMatrix& a, std::span<const double> b, std::span<double> x) {
    return solve(CsrOperator(a), b, x);
  }
  virtual std::string name() const = 0;
  /// The reuse state of the preconditioner(s) (preconditioner.hpp), for a checkpoint; the
  /// Krylov work vectors are rebuilt by every solve and not saved.
  virtual void save_state(io::CheckpointWriter& w) const = 0;
  virtual void load_state(io::CheckpointReader& r) = 0;
};

/// ||b||; when it is 0 (or A is empty) sets x = 0 and info to converged and returns 0.
double rhs_norm_or_zero_solution(std::span<const double> b, std::span<double> x, SolveInfo& info);

/// Names accepted by make_pressure_solver (the case key pressure.solver).
std::vector<std::string> pressure_solver_names();

struct SolverOptions {
  double tolerance = 1e-8;  ///< relative residual at which a solve stops
  int max_iterations = 2000;
  long amg_min_rows = 4000;  ///< "auto" preconditions with AMG from this many rows on
  int amg_reuse = 1;         ///< solves one AMG hierarchy serves at most
};

/// Throws std::invalid_argument for an unknown name, std::runtime_error for an AMG solver in a
/// build without hypre.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name,
                                                     const SolverOptions& options);

/// The Krylov methods (one file each), with the preconditioner they own.
std::unique_ptr<PressureSolver> make_cg(double tolerance, int max_iterations,
                                        std::unique_ptr<Preconditioner> m);
std::unique_ptr<PressureSolver> make_bicgstab(double tolerance, int max_iterations,
                                              std::unique_ptr<Preconditioner> m);
/// Restarted flexible GMRES; `restart` basis vectors per cycle (at most 64).
std::unique_ptr<PressureSolver> make_gmres(double tolerance, int max_iterations, int restart,
                                           std::unique_ptr<Preconditioner> m);

}  // namespace hywave::pressure
