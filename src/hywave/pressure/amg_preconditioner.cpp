// Algebraic multigrid preconditioner: one V-cycle on the hierarchy that hypre's BoomerAMG
// (Henson & Yang 2002, "BoomerAMG: a parallel algebraic multigrid solver and preconditioner",
// Appl. Numer. Math. 41) sets up from the sparse PPE matrix. hypre works on MPI communicators; a
// run of hywave is one process, so MPI is started as a singleton (no mpirun needed) the first
// time an AMG preconditioner is made, and every hypre object lives on MPI_COMM_SELF.
//
// Debian's hypre is built without OpenMP, so its own V-cycle would run on one thread whatever
// --threads says. hywave therefore copies the hierarchy (the level matrices and interpolations)
// out of hypre after each set-up, frees hypre's objects, and runs the cycle itself with OpenMP
// (multigrid_cycle.hpp): the same smoother (one forward Gauss-Seidel sweep down, one backward up,
// hypre's relaxation types 3 and 4) and coarsest-level direct solve, so with one thread it is the
// cycle hypre would apply, on the hierarchy's entries rounded to single precision (the same
// iteration counts on the dam break). The set-up stays on one thread.
//
// The set-up (coarsening, interpolation, Galerkin products) costs about as much as the solve. The
// PPE matrix changes little from one step to the next, so the coarse levels of one set-up serve
// the next few steps: rows are matched to the set-up's by their particle id (row_keys), and the
// finest level is replaced by the current matrix (VCycle::replace_finest), so the sweeps smooth
// the system being solved, rows that joined included, while the old interpolation carries the
// coarse-grid correction of the matched rows. The cycle is still symmetric positive definite, so
// CG stays valid. On the dam break (bench_dambreak, 0.2 s, 1 thread) it took 10.7 CG iterations
// a step against 12.1 when the old finest matrix was applied to the matched rows with Jacobi on
// the others; that older scheme also needed a fresh set-up whenever more than 16 rows had
// changed, which at 160k rows was every two or three steps once the column moved. A fresh
// set-up is made after `reuse` solves, when a solve needs clearly more iterations than the first
// one after the set-up, or when more than kMaxChangedShare of the rows have joined or left.
//
// A checkpoint cannot hold hypre's hierarchy itself; it holds the matrix and row keys the
// hierarchy was set up from, and the counters that decide the next set-up. hypre's set-up is a
// deterministic function of the matrix (one process, no threads), so the restarted run sets the
// same hierarchy up again and its solves are the very same as the uninterrupted run's.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "hywave/io/checkpoint.hpp"
#include "hywave/pressure/csr_matrix.hpp"
#include "hywave/pressure/multigrid_cycle.hpp"
#include "hywave/pressure/preconditioner.hpp"

#ifdef HYWAVE_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>  // the set-up's hierarchy (hypre_ParAMGData), read once per set-up
#include <mpi.h>
#endif

namespace hywave::pressure {

#ifdef HYWAVE_HAVE_HYPRE

bool amg_available() { return true; }

namespace {

/// MPI and hypre, started once per process and shut down at exit.
class HypreRuntime {
 public:
  static void ensure() { static HypreRuntime r; }
  /// False once the process-wide shutdown has run (objects left then are not freed).
  static bool alive() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    return !finalized;
  }

 private:
  HypreRuntime() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      // A process started without mpirun is an MPI singleton; Open MPI would start a support
      // daemon (orted) for it, which only a program that spawns processes needs, and that costs
      // about 0.1 s at every start. Ask it not to, unless the user has said otherwise (setenv
      // keeps an existing value; other MPI libraries ignore the variable).
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns_mpi_ = true;
    }
    HYPRE_Init();
  }
  ~HypreRuntime() {
    HYPRE_Finalize();
    if (owns_mpi_ && alive()) MPI_Finalize();
  }
  bool owns_mpi_ = false;
};

/// Rows added or removed since the set-up beyond which the hierarchy is not reused: this share
/// of the system's rows, and at least kMinChangedRows. In a wave channel the free surface's
/// particles join and leave the system every step, and a 2 % limit set the hierarchy up again
/// every 5-6 steps (hybrid T = 1 s channel at l0 = 0.005 m: 366 set-ups in 2000 steps, 37 ms each
/// on one thread); with 5 % its 1.5 s took 84 s instead of 90 s on 2 threads, at 8.6 BiCGSTAB
/// iterations a step instead of 8.1 (10 % made no further difference: the other limits then
/// decide). The dam break's set-ups are decided by `reuse` and are unchanged.
constexpr double kMaxChangedShare = 0.05;
constexpr std::size_t kMinChangedRows = 16;

class HypreAmg final : public Preconditioner {
 public:
  explicit HypreAmg(int reuse) : reuse_(std::max(reuse, 1)) { HypreRuntime::ensure(); }
  std::string name() const override { return "amg"; }

  void setup(const LinearOperator& op) override {
    const CsrMatrix* a = op.sparse_part();
    if (!a)
      throw std::invalid_argument("the AMG preconditioner needs an operator with a sparse matrix");
    // V-cycles of the solve that just ended, against those of the first solve after the set-up.
    if (solves_since_setup_ == 1) baseline_applies_ = applies_;
    const bool slow = solves_since_setup_ > 1 && applies_ > 3 * baseline_applies_ / 2 + 2;
    applies_ = 0;
    if (!cycle_.empty() && solves_since_setup_ < reuse_ && !slow && match_rows(op) &&
        cycle_.replace_finest(*a, old_of_new_)) {
      ++solves_since_setup_;
      return;
    }
    full_setup(*a, op.row_keys());
    solves_since_setup_ = 1;
  }

  void save_state(io::CheckpointWriter& w) const override {
    w.begin_section("amg");
    w.i64(solves_since_setup_);
    w.i64(applies_);
    w.i64(baseline_applies_);
    if (solves_since_setup_ == 0) return;  // never set up
    w.u64(setup_a_.rows);
    w.bytes(setup_a_.row_start.data(), setup_a_.row_start.size() * sizeof(std::uint32_t));
    w.bytes(setup_a_.col.data(), setup_a_.col.size() * sizeof(std::uint32_t));
    w.f64s(setup_a_.val);
    w.i64s(setup_keys_);
  }

  void load_state(io::CheckpointReader& r) override {
    r.expect_section("amg");
    const auto solves = r.i64(), applies = r.i64(), baseline = r.i64();
    if (solves > 0) {
      CsrMatrix a;
      a.rows = r.u64();
      if (a.rows > (std::size_t(1) << 40)) r.fail("checkpoint holds an AMG matrix of absurd size");
      a.row_start.resize(a.rows + 1);
      r.bytes(a.row_start.data(), a.row_start.size() * sizeof(std::uint32_t));
      const std::size_t nnz = a.row_start.back();
      a.col.resize(nnz);
      r.bytes(a.col.data(), nnz * sizeof(std::uint32_t));
      a.val = r.f64s();
      std::vector<std::int64_t> keys = r.i64s();
      if (a.val.size() != nnz || (!keys.empty() && keys.size() != a.rows))
        r.fail("checkpoint holds an inconsistent AMG matrix");
      for (std::size_t i = 0; i < a.rows; ++i)
        if (a.row_start[i] > a.row_start[i + 1])
          r.fail("checkpoint holds an inconsistent AMG matrix");
      for (std::uint32_t c : a.col)
        if (c >= a.rows) r.fail("checkpoint holds an inconsistent AMG matrix");
      full_setup(a, keys);
    } else {
      cycle_.clear();
    }
    solves_since_setup_ = static_cast<int>(solves);
    applies_ = applies;
    baseline_applies_ = baseline;
  }

  void apply(std::span<const double> r, std::span<double> z) override {
    ++applies_;
    if (!cycle_.empty()) cycle_.apply(r, z);
  }

 private:
  /// Maps the rows of `op` to those of the hierarchy's set-up by key (old_of_new_); false when
  /// too many rows have joined or left since the set-up.
  bool match_rows(const LinearOperator& op) {
    const auto keys = op.row_keys();
    if (keys.empty() || old_row_of_key_.empty()) return false;
    const std::size_t n = keys.size();
    old_of_new_.resize(n);
    std::size_t matched = 0;
#pragma omp parallel for schedule(static) reduction(+ : matched)
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t k = keys[i];
      const std::int32_t o =
          k >= 0 && k < std::int64_t(old_row_of_key_.size()) ? old_row_of_key_[k] : -1;
      old_of_new_[i] = o;
      matched += o >= 0;
    }
    // A row that joined since the set-up (a particle that left the free surface) is smoothed but
    // has no coarse-grid correction; a row that left is one the old coarse spaces still span.
    const std::size_t changed = (n - matched) + (setup_a_.rows - matched);
    return changed <= kMinChangedRows || double(changed) <= kMaxChangedShare * double(n);
  }

  void full_setup(const CsrMatrix& a, std::span<const std::int64_t> keys) {
    cycle_.clear();
    setup_a_ = a;  // kept for a checkpoint (see the file's comment)
    setup_keys_.assign(keys.begin(), keys.end());
    old_row_of_key_.clear();
    if (!keys.empty()) {
      std::int64_t kmax = -1;
      for (std::int64_t k : keys) kmax = std::max(kmax, k);
      old_row_of_key_.assign(std::size_t(kmax + 1), -1);
      for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i] >= 0) old_row_of_key_[keys[i]] = std::int32_t(i);
    }
    if (a.rows == 0) return;
    std::vector<CsrMatrix> levels, interpolations;
    boomeramg_hierarchy(a, levels, interpolations);
    cycle_.build(std::move(levels), std::move(interpolations));
  }

  /// hypre objects of one set-up, destroyed when it ends (its hierarchy is copied out first).
  struct HypreSetup {
    HYPRE_IJMatrix ij_a = nullptr;
    HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
    HYPRE_Solver amg = nullptr;
    ~HypreSetup() {
      if (amg) HYPRE_BoomerAMGDestroy(amg);
      if (ij_a) HYPRE_IJMatrixDestroy(ij_a);
      if (ij_b) HYPRE_IJVectorDestroy(ij_b);
      if (ij_x) HYPRE_IJVectorDestroy(ij_x);
    }
  };

  /// BoomerAMG's set-up on `a` (rows > 0); its level matrices A_0.. and interpolations P_0..,
  /// copied out of hypre (multigrid_cycle.hpp applies them).
  static void boomeramg_hierarchy(const CsrMatrix& a, std::vector<CsrMatrix>& levels,
                                  std::vector<CsrMatrix>& interpolations) {
    const auto n = static_cast<HYPRE_Int>(a.rows);
    // Row sizes first, so that hypre allocates once; then all rows in one call.
    std::vector<HYPRE_Int> ncols(n), offd(n, 0);
    std::vector<HYPRE_BigInt> rows(n), cols(a.col.begin(), a.col.end());
    for (HYPRE_Int i = 0; i < n; ++i) {
      rows[i] = i;
      ncols[i] = static_cast<HYPRE_Int>(a.row_start[i + 1] - a.row_start[i]);
    }
    HypreSetup h;
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &h.ij_a);
    HYPRE_IJMatrixSetObjectType(h.ij_a, HYPRE_PARCSR);
    HYPRE_IJMatrixSetDiagOffdSizes(h.ij_a, ncols.data(), offd.data());
    HYPRE_IJMatrixInitialize(h.ij_a);
    HYPRE_IJMatrixSetValues(h.ij_a, n, ncols.data(), rows.data(), cols.data(), a.val.data());
    HYPRE_IJMatrixAssemble(h.ij_a);
    HYPRE_ParCSRMatrix par_a = nullptr;
    HYPRE_IJMatrixGetObject(h.ij_a, reinterpret_cast<void**>(&par_a));
    HYPRE_ParVector par_b = make_vector(n, h.ij_b), par_x = make_vector(n, h.ij_x);

    HYPRE_BoomerAMGCreate(&h.amg);
    HYPRE_BoomerAMGSetPrintLevel(h.amg, 0);
    HYPRE_BoomerAMGSetMaxIter(h.amg, 1);  // one V-cycle per application
    HYPRE_BoomerAMGSetTol(h.amg, 0.0);
    // Tuned on the dam-break PPE (bench/micro_benchmarks.cpp, BM_PpeSolve, 10k-160k rows, ~28
    // entries a row): aggressive coarsening on the finest level and a strength threshold of 0.5
    // halve the set-up for 8-11 CG iterations; one Gauss-Seidel sweep down and one up cost less
    // than symmetric sweeps at both.
    HYPRE_BoomerAMGSetCoarsenType(h.amg, 10);  // HMIS
    HYPRE_BoomerAMGSetAggNumLevels(h.amg, 1);  // aggressive coarsening on the finest level
    HYPRE_BoomerAMGSetInterpType(h.amg, 6);    // extended+i interpolation
    HYPRE_BoomerAMGSetPMaxElmts(h.amg, 4);
    HYPRE_BoomerAMGSetStrongThreshold(h.amg, 0.5);
    HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 3, 1);  // down: forward Gauss-Seidel sweep
    HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 4, 2);  // up: backward sweep (the cycle is symmetric)
    HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 9, 3);  // coarsest level: direct solve
    HYPRE_BoomerAMGSetRelaxOrder(h.amg, 0);
    HYPRE_BoomerAMGSetNumSweeps(h.amg, 1);
    if (HYPRE_BoomerAMGSetup(h.amg, par_a, par_b, par_x) != 0) {
      HYPRE_ClearAllErrors();
      throw std::runtime_error("hypre BoomerAMG set-up failed on the pressure matrix");
    }
    // One process: every matrix of the hierarchy lives in its diagonal block.
    auto* data = reinterpret_cast<hypre_ParAMGData*>(h.amg);
    const int num_levels = hypre_ParAMGDataNumLevels(data);
    for (int l = 0; l < num_levels; ++l) {
      levels.push_back(diagonal_block(hypre_ParAMGDataAArray(data)[l]));
      if (l + 1 < num_levels)
        interpolations.push_back(diagonal_block(hypre_ParAMGDataPArray(data)[l]));
    }
  }

  /// The diagonal block of a ParCSR matrix of this process (the whole matrix: one process).
  static CsrMatrix diagonal_block(hypre_ParCSRMatrix* m) {
    if (hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(m)) != 0)
      throw std::runtime_error(
          "hypre's AMG hierarchy has off-process columns in a one-process run");
    const hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(m);
    const HYPRE_Int rows = hypre_CSRMatrixNumRows(d);
    const HYPRE_Int* ri = hypre_CSRMatrixI(d);
    const HYPRE_Int* cj = hypre_CSRMatrixJ(d);
    const HYPRE_Real* v = hypre_CSRMatrixData(d);
    CsrMatrix c;
    c.rows = static_cast<std::size_t>(rows);
    c.row_start.assign(ri, ri + rows + 1);
    const HYPRE_Int nnz = ri[rows];
    c.col.assign(cj, cj + nnz);
    c.val.assign(v, v + nnz);
    return c;
  }

  static HYPRE_ParVector make_vector(HYPRE_Int n, HYPRE_IJVector& ij) {
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &ij);
    HYPRE_IJVectorSetObjectType(ij, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(ij);
    HYPRE_IJVectorAssemble(ij);
    HYPRE_ParVector par = nullptr;
    HYPRE_IJVectorGetObject(ij, reinterpret_cast<void**>(&par));
    return par;
  }

  int reuse_;  ///< solves one hierarchy serves at most
  int solves_since_setup_ = 0;
  long applies_ = 0, baseline_applies_ = 0;  ///< V-cycles of the current / first solve
  std::vector<std::int32_t> old_row_of_key_, old_of_new_;
  VCycle cycle_;                          ///< the hierarchy of the last set-up
  CsrMatrix setup_a_;                     ///< the matrix of the last set-up
  std::vector<std::int64_t> setup_keys_;  ///< and its row keys
};

}  // namespace

std::unique_ptr<Preconditioner> make_amg_preconditioner(int reuse) {
  return std::make_unique<HypreAmg>(reuse);
}

#else  // built without hypre

bool amg_available() { return false; }

std::unique_ptr<Preconditioner> make_amg_preconditioner(int) {
  throw std::runtime_error(
      "this hywave was built without hypre, so the AMG pressure solvers are unavailable: install "
      "libhypre-dev (make deps does) and rebuild");
}

#endif

}  // namespace hywave::pressure
