// Name registry of the pressure solvers.
#include "hywave/pressure/solver.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "hywave/io/checkpoint.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::pressure {

namespace {

/// Basis vectors of a GMRES cycle: the coupled hybrid PPE converges in 10-20 iterations with
/// AMG, so 30 rarely restarts, and 2 x 30 work vectors are small next to the matrix.
constexpr int kGmresRestart = 30;

enum class Krylov { Cg, Bicgstab, Gmres };

/// The Krylov method, preconditioned by AMG (amg) or Jacobi.
std::unique_ptr<PressureSolver> make_krylov(Krylov k, bool amg, const SolverOptions& o) {
  auto m = amg ? make_amg_preconditioner(o.amg_reuse) : make_jacobi_preconditioner();
  switch (k) {
    case Krylov::Cg:
      return make_cg(o.tolerance, o.max_iterations, std::move(m));
    case Krylov::Bicgstab:
      return make_bicgstab(o.tolerance, o.max_iterations, std::move(m));
    case Krylov::Gmres:
      break;
  }
  return make_gmres(o.tolerance, o.max_iterations, kGmresRestart, std::move(m));
}

/// auto's method: CG for a symmetric operator. For an unsymmetric one GMRES under AMG, which
/// makes the iteration count small: on the implicitly coupled 5 m channel at l0 = 0.005 m it
/// needed 14.9 operator products and V-cycles a solve where BiCGSTAB needed 17.6, and each product
/// carries the dense BEM response (1.5 s simulated: 59 s in the solve against 68 s). Under
/// Jacobi, BiCGSTAB: there the iteration count runs to the hundreds, GMRES(30) restarts and its
/// Gram-Schmidt grows with the basis (the 1 m sloshing tank's 5.6 s took 73 s against 59 s).
Krylov auto_method(bool symmetric, bool amg) {
  if (symmetric) return Krylov::Cg;
  return amg ? Krylov::Gmres : Krylov::Bicgstab;
}

class AutoSolver final : public PressureSolver {
 public:
  explicit AutoSolver(const SolverOptions& o) : o_(o) {}
  std::string name() const override { return "auto"; }
  SolveInfo solve(const LinearOperator& a, std::span<const double> b,
                  std::span<double> x) override {
    const bool amg = amg_available() && a.sparse_part() != nullptr &&
                     static_cast<long>(a.rows()) >= o_.amg_min_rows;
    const int k = (a.symmetric() ? 0 : 1) + (amg ? 2 : 0);
    if (!solvers_[k])
      solvers_[k] = make_krylov(auto_method(a.symmetric(), amg), amg, o_);  // AMG starts MPI
    return solvers_[k]->solve(a, b, x);
  }
  // Which of the four solvers exist, and the state of each that does; load_state makes them
  // (making an AMG solver starts MPI, as the solve would have).
  void save_state(io::CheckpointWriter& w) const override {
    w.begin_section("auto solver");
    for (const auto& s : solvers_) {
      w.boolean(s != nullptr);
      if (s) s->save_state(w);
    }
  }
  void load_state(io::CheckpointReader& r) override {
    r.expect_section("auto solver");
    for (int k = 0; k < 4; ++k) {
      if (!r.boolean()) {
        solvers_[k].reset();
        continue;
      }
      if (k >= 2 && !amg_available())
        r.fail("checkpoint holds an AMG pressure solver; this hywave was built without hypre");
      if (!solvers_[k]) solvers_[k] = make_krylov(auto_method(k % 2 == 0, k >= 2), k >= 2, o_);
      solvers_[k]->load_state(r);
    }
  }

 private:
  SolverOptions o_;
  std::unique_ptr<PressureSolver> solvers_[4];  // symmetric/unsymmetric x jacobi/amg
};

using Factory = std::function<std::unique_ptr<PressureSolver>(const SolverOptions&)>;
const std::map<std::string, Factory>& registry() {
  using O = const SolverOptions&;
  static const std::map<std::string, Factory> r = {
      {"auto", [](O o) { return std::make_unique<AutoSolver>(o); }},
      {"cg_jacobi", [](O o) { return make_krylov(Krylov::Cg, false, o); }},
      {"bicgstab_jacobi", [](O o) { return make_krylov(Krylov::Bicgstab, false, o); }},
      {"gmres_jacobi", [](O o) { return make_krylov(Krylov::Gmres, false, o); }},
      {"cg_amg", [](O o) { return make_krylov(Krylov::Cg, true, o); }},
      {"bicgstab_amg", [](O o) { return make_krylov(Krylov::Bicgstab, true, o); }},
      {"gmres_amg", [](O o) { return make_krylov(Krylov::Gmres, true, o); }},
  };
  return r;
}
}  // namespace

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

std::vector<std::string> pressure_solver_names() {
  std::vector<std::string> names;
  for (const auto& [name, f] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name,
                                                     const SolverOptions& options) {
  const auto it = registry().find(name);
  if (it == registry().end()) throw std::invalid_argument("unknown pressure solver '" + name + "'");
  return it->second(options);
}

}  // namespace hywave::pressure
