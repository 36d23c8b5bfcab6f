// Preconditioners of the pressure solvers: z = M^-1 r with M an easily inverted approximation of
// the PPE matrix. Jacobi (M = diag A) is cheap per iteration but its iteration count grows with the
// number of particles; algebraic multigrid (one BoomerAMG V-cycle of hypre, Henson & Yang 2002)
// keeps the iteration count nearly independent of it, at a set-up cost per solve.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hywave/pressure/linear_operator.hpp"

namespace hywave::io {
class CheckpointWriter;
class CheckpointReader;
}  // namespace hywave::io

namespace hywave::pressure {

class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  /// Prepares M for the operator of the coming solve (called once per solve).
  virtual void setup(const LinearOperator& a) = 0;
  /// z = M^-1 r. The same linear map between two set-ups (symmetric positive definite for a
  /// symmetric positive definite A, as conjugate gradients need).
  virtual void apply(std::span<const double> r, std::span<double> z) = 0;
  virtual std::string name() const = 0;
  /// What the preconditioner keeps from one solve for the next (the AMG hierarchy's set-up),
  /// for a checkpoint (io/checkpoint.hpp): after load_state the next solves go exactly as they
  /// would have gone after the solve before save_state. Jacobi keeps nothing.
  virtual void save_state(io::CheckpointWriter& w) const = 0;
  virtual void load_state(io::CheckpointReader& r) = 0;
};

/// inv_diag = 1 / diag(A), 1 where the diagonal is not positive: the Jacobi preconditioner's M^-1,
/// which the AMG one also uses on rows its hierarchy does not know.
void jacobi_inverse(const LinearOperator& a, std::vector<double>& inv_diag);

/// M = diag(A) (jacobi_inverse).
std::unique_ptr<Preconditioner> make_jacobi_preconditioner();

/// True when hywave was built with hypre (CMake found libhypre-dev and MPI).
bool amg_available();

/// One V-cycle on the hierarchy hypre's BoomerAMG builds from A's sparse part
/// (LinearOperator::sparse_part): HMIS coarsening (aggressive on the finest level), extended+i
/// interpolation, a forward Gauss-Seidel sweep down and a backward one up, so the cycle is a
/// symmetric positive definite map; the cycle runs threaded in hywave (multigrid_cycle.hpp).
/// Throws std::runtime_error when hywave was built without hypre, std::invalid_argument at set-up
/// when the operator has no sparse part. When the operator gives row_keys, one hierarchy
/// serves up to `reuse` consecutive solves (amg_preconditioner.cpp).
std::unique_ptr<Preconditioner> make_amg_preconditioner(int reuse);

}  // namespace hywave::pressure
