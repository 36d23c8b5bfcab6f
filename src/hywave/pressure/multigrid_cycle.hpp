// A symmetric multigrid V-cycle on a given hierarchy of sparse matrices, run by hywave's own
// OpenMP loops. The hierarchy (coarse matrices and interpolations) comes from an algebraic
// multigrid set-up, hypre's BoomerAMG in amg_preconditioner.cpp; applying it here instead of in
// hypre lets the cycle use every thread (Debian's hypre runs on one) and skips hypre's vector
// copies.
//
// The cycle (Briggs, Henson & McCormick 2000, "A Multigrid Tutorial", ch. 3; Ruge & Stueben 1987
// for the algebraic setting) on level l with right-hand side b and zero initial guess:
//   x = S_l b                           one forward Gauss-Seidel sweep
//   b_{l+1} = P_l^T (b - A_l x)         restriction of the residual
//   x += P_l cycle(l + 1, b_{l+1})      coarse-grid correction
//   x += S_l^T (b - A_l x)              one backward Gauss-Seidel sweep
// and an exact (dense LU) solve on the coarsest level. The backward sweep is the adjoint of the
// forward one, so the cycle is a symmetric positive definite map for an SPD A, as conjugate
// gradients need.
//
// With T threads the rows of a level are split into T contiguous blocks of about equal numbers of
// stored entries; each thread sweeps its own block Gauss-Seidel-wise and uses the values from
// before the sweep for columns in other blocks ("hybrid" Gauss-Seidel, as hypre's relaxation
// type 3 is with OpenMP). The blocks depend only on the matrix and the thread count, so the
// result is reproducible for a given thread count; with one thread it is plain Gauss-Seidel.
//
// The cycle keeps its matrices with single-precision entries (sums in double): the sweeps stream
// them, so that cuts their memory traffic by a third, and the cycle stays an exact, symmetric
// linear map (the one of the rounded hierarchy), which is all a preconditioner must be.
#pragma once
#include <Eigen/Dense>
#include <span>
#include <vector>

#include "hywave/pressure/csr_matrix.hpp"

namespace hywave::pressure {

/// CSR with single-precision entries: the cycle's own copy of its hierarchy (multigrid_cycle.cpp,
/// to_single).
struct CsrMatrixF {
  std::size_t rows = 0;
  std::vector<std::uint32_t> row_start, col;
  std::vector<float> val;
};

/// A level's matrix as the cycle's Gauss-Seidel sweeps read it (multigrid_cycle.cpp,
/// split_to_single).
struct SweepMatrix {
  /// A without its diagonal, each row's strictly lower entries first, then its strictly upper
  /// ones (from mid[i] on), in single precision.
  CsrMatrixF a;
  std::vector<std::uint32_t> mid;
  /// Smallest column of each row's strictly lower entries (the row itself where it has none):
  /// the forward sweep's residual reads a row's lower entries again only where they reach into
  /// an earlier thread's block.
  std::vector<std::uint32_t> min_lower;
  /// Largest column of each row's strictly upper entries (the row itself where it has none): the
  /// backward sweep reads a later block's starting values only where a row reaches into it.
  std::vector<std::uint32_t> max_upper;
  /// The hybrid sweeps' row blocks, one per thread (multigrid_cycle.cpp, balanced_blocks).
  std::vector<std::size_t> blocks;
  std::vector<double> inv_d;  ///< 1 / diag(A), 0 where the diagonal is zero
};

/// B = A^T for a matrix of `cols` columns.
CsrMatrix transpose(const CsrMatrix& a, std::size_t cols);

class VCycle {
 public:
  /// The coarsest level is factorized densely up to this many rows. A larger one (a
  /// hierarchy whose coarsening stalled: on a blown-up green-water state hypre returned a single
  /// level of 7312 rows, and its dense LU took minutes and 1.7 GB at every set-up) is smoothed
  /// instead, by one forward and one backward Gauss-Seidel sweep: the cycle stays symmetric and
  /// positive, a weaker preconditioner but a cheap one.
  static constexpr std::size_t kMaxDirectRows = 1000;
  /// a: A_0 (finest) ... A_{L-1} (coarsest), each square; p: P_0 ... P_{L-2}, where P_l has the
  /// rows of A_l and the columns of A_{l+1}. Throws std::invalid_argument when the sizes do not
  /// fit or a coarsest matrix that is to be factorized is singular.
  void build(std::vector<CsrMatrix> a, std::vector<CsrMatrix> p);
  /// Makes `a` the finest level's matrix, keeping the coarse levels of the last build(): the
  /// cycle then smooths the current system itself and corrects it with the old coarse spaces.
  /// Row i of `a` is row old_of_new[i] of the matrix build() was given (its interpolation row
  /// is taken over), or a row that matrix did not have (-1: it is smoothed, not corrected); the
  /// map must be one-to-one where it is set. Each call starts from build()'s interpolation, so
  /// the result does not depend on earlier calls. Returns false, changing nothing, when the
  /// hierarchy has a single level (it has no coarse levels to keep; its dense factorization or
  /// its sweeps' copy is of the old matrix).
  bool replace_finest(const CsrMatrix& a, std::span<const std::int32_t> old_of_new);
  /// x = M^-1 b, with b and x of size rows().
  void apply(std::span<const double> b, std::span<double> x);
  std::size_t rows() const { return levels_.empty() ? 0 : levels_[0].b.size(); }
  int num_levels() const { return static_cast<int>(levels_.size()); }
  bool empty() const { return levels_.empty(); }
  /// Whether the coarsest level is solved exactly (at most kMaxDirectRows rows) or smoothed.
  bool coarsest_direct() const { return coarse_direct_; }
  void clear() { levels_.clear(); }

 private:
  struct Level {
    SweepMatrix a;                ///< A_l for the sweeps; empty on a coarsest level solved densely
    CsrMatrixF p, r;              ///< P_l and R_l = P_l^T (empty on the coarsest level)
    std::vector<double> b, x, t;  ///< right-hand side, solution, work vector
  };
  void cycle(std::size_t l);
  std::vector<Level> levels_;
  CsrMatrixF p0_built_, r0_built_;  ///< P_0 and R_0 as build() made them, for replace_finest
  std::vector<std::int32_t> new_of_old_;  ///< replace_finest's inverse row map
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_;  ///< the coarsest level's factorization
  bool coarse_direct_ = true;                    ///< coarsest level factorized (else smoothed)
};

}  // namespace hywave::pressure
