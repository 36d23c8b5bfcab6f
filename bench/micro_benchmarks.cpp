// Micro-benchmarks of the code paths one time step is made of (issue 5), on the particle sets of
// a real case: examples/bench_dambreak.yaml (a 1 m x 2 m column in a 4 m x 3 m tank) loaded by
// the library's case loader with its spacing scaled so that the column holds about 10k, 40k,
// 160k or 640k fluid particles (the benchmark argument `fluid`). Each set-up is the stepper's
// own: MpsSimulation generates the particles and is advanced a few steps from rest, so that the
// pressure used as the warm start of the PPE solve is the previous step's solution, as in a run.
//
// Items per second (SetItemsProcessed) count particles (fluid + wall + dummy) for the MPS paths
// and interface nodes for the BEM, so 1 / items_per_second is the time per particle. All times
// are wall-clock (UseRealTime): the MPS paths are OpenMP-parallel and take OMP_NUM_THREADS
// threads, which the context line `omp_threads` records.
//
// Usage: hywave_micro_benchmarks [--benchmark_filter=REGEX] [--benchmark_min_time=S]
//        [--benchmark_format=json] ...   (scripts/bench.py runs it)
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"
#include "hywave/coupling/interface.hpp"
#include "hywave/io/atomic_file.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/mps/stages.hpp"
#include "hywave/pressure/ppe.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/stepper/mps_simulation.hpp"

namespace {

using namespace hywave;

/// Area of the water column of examples/bench_dambreak.yaml [m^2].
constexpr double kColumnArea = 1.0 * 2.0;
/// Steps taken from rest before anything is measured: the first steps start the pressure solve
/// from zero and are not representative (hywave check leaves out as many).
constexpr int kWarmupSteps = 4;

/// Spacing at which the benchmark column holds about `fluid` particles [m].
double spacing_for(long fluid) { return std::sqrt(kColumnArea / double(fluid)); }

/// One benchmark size: the simulation after the warm-up, and a snapshot of the state at the
/// start of its next step (particles, neighbour list) that the stage benchmarks work on.
struct DamBreak {
  Case c;
  std::unique_ptr<MpsSimulation> sim;
  ParticleSet particles;  // at the start of the next step, in the neighbour list's cell order
  NeighborList neighbors;
  double dt = 0.0;  ///< the step the simulation asks for next [s]
};

DamBreak& dam_break(long fluid) {
  static std::map<long, std::unique_ptr<DamBreak>> cache;
  auto& slot = cache[fluid];
  if (slot) return *slot;
  auto d = std::make_unique<DamBreak>();
  // 6 significant digits, as scripts/bench.py writes the spacing of its size sweep.
  d->c = load_case(HYWAVE_BENCH_CASE, {fmt::format("spacing={:.6g}", spacing_for(fluid))});
  d->sim = std::make_unique<MpsSimulation>(d->c);
  for (int k = 0; k < kWarmupSteps; ++k) d->sim->advance(d->sim->next_dt());
  d->dt = d->sim->next_dt();
  // The stepper's neighbour refresh, on a copy: sort by cell, permute, build with its cutoff.
  d->particles = d->sim->particles();
  const double cutoff = d->sim->neighbors().cutoff();
  d->neighbors.compute_cell_order(d->particles.position, cutoff);
  d->particles.permute(d->neighbors.order());
  d->neighbors.build(d->particles.position, cutoff);
  slot = std::move(d);
  return *slot;
}

/// The state a step's PPE is assembled from: the explicit stages of MpsSimulation::advance
/// applied to the snapshot (the dam break's walls are fixed, so there are no solids to move),
/// then the system itself, whose x holds the previous step's pressure (the warm start).
struct PpeCase {
  ParticleSet particles;
  pressure::PpeSystem system;
  std::vector<double> warm_start;  ///< x as assemble_ppe seeded it [Pa]
};

PpeCase& ppe_case(long fluid) {
  static std::map<long, std::unique_ptr<PpeCase>> cache;
  auto& slot = cache[fluid];
  if (slot) return *slot;
  const DamBreak& d = dam_break(fluid);
  const Case& c = d.c;
  const mps::ReferenceValues& ref = d.sim->reference();
  auto p = std::make_unique<PpeCase>();
  p->particles = d.particles;
  ParticleSet& s = p->particles;
  std::vector<Vec2> scratch;
  mps::explicit_step(s, d.neighbors, ref, c.fluid.kinematic_viscosity, c.gravity, d.dt, scratch);
  mps::collisions(s, d.neighbors, c.mps.collision_distance * c.spacing, c.mps.collision_restitution,
                  d.dt, scratch);
  mps::update_number_density(s, d.neighbors, ref.re_n);
  pressure::detect_free_surface(s, ref.n0, c.mps.surface_threshold);
  pressure::assemble_ppe(s, d.neighbors, ref, c.pressure, c.fluid.density, c.gravity, d.dt,
                         p->system);
  p->warm_start = p->system.x;
  slot = std::move(p);
  return *slot;
}

/// The set-up `make` (a cached dam_break, ppe_case or lower_region), or null with the benchmark
/// marked as failed when it throws (a case the loader rejects, an unstable warm-up, ...).
template <class F>
auto prepared(benchmark::State& state, F make) -> decltype(&make()) {
  try {
    return &make();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void set_particle_counters(benchmark::State& state, const ParticleSet& s) {
  state.counters["fluid"] = double(s.count(Kind::Fluid));
  state.counters["particles"] = double(s.size());
}

/// Neighbour list rebuild as MpsSimulation does it: cell order, permutation of every particle
/// array, CSR lists with the stepper's cutoff (largest influence radius plus the skin). After the
/// first call the particles are already in cell order, so the permutation moves every array but
/// keeps their order, as it nearly does in a run (particles move less than a cell between
/// rebuilds).
void BM_NeighborRebuild(benchmark::State& state) {
  const DamBreak* dp = prepared(state, [&]() -> DamBreak& { return dam_break(state.range(0)); });
  if (!dp) return;
  const DamBreak& d = *dp;
  ParticleSet s = d.particles;
  NeighborList nl;
  const double cutoff = d.neighbors.cutoff();
  auto rebuild = [&] {
    nl.compute_cell_order(s.position, cutoff);
    s.permute(nl.order());
    nl.build(s.position, cutoff);
  };
  rebuild();  // the stepper reuses its buffers: the first call's allocations are not timed
  for (auto _ : state) {
    rebuild();
    benchmark::DoNotOptimize(nl.total_pairs());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(s.size()));
  set_particle_counters(state, s);
  state.counters["pairs_per_particle"] = double(nl.total_pairs()) / double(s.size());
}

/// Assembly of the pressure Poisson equation (pressure/ppe.hpp) into reused buffers.
void BM_PpeAssembly(benchmark::State& state) {
  const PpeCase* pp = prepared(state, [&]() -> PpeCase& { return ppe_case(state.range(0)); });
  if (!pp) return;
  const DamBreak& d = dam_break(state.range(0));  // made by ppe_case
  const PpeCase& p = *pp;
  const Case& c = d.c;
  pressure::PpeSystem sys;
  auto assemble = [&] {
    pressure::assemble_ppe(p.particles, d.neighbors, d.sim->reference(), c.pressure,
                           c.fluid.density, c.gravity, d.dt, sys);
  };
  assemble();  // buffers sized once, as in the stepper
  for (auto _ : state) {
    assemble();
    benchmark::DoNotOptimize(sys.b.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.particles.size()));
  set_particle_counters(state, p.particles);
  state.counters["rows"] = double(sys.a.rows);
  state.counters["nonzeros_per_row"] = double(sys.a.val.size()) / double(sys.a.rows);
}

/// The PPE solve with one of the registry's solvers (cg_jacobi, cg_amg) at the case's tolerance,
/// warm-started from the previous step's pressure as the stepper does. The AMG solver's time
/// includes its set-up (hierarchy built on this step's matrix), which a run pays every step.
void BM_PpeSolve(benchmark::State& state, const char* solver_name) {
  if (std::string(solver_name).ends_with("_amg") && !pressure::amg_available()) {
    state.SkipWithError("built without hypre");
    return;
  }
  PpeCase* pp = prepared(state, [&]() -> PpeCase& { return ppe_case(state.range(0)); });
  if (!pp) return;
  const DamBreak& d = dam_break(state.range(0));  // made by ppe_case
  PpeCase& p = *pp;
  const Case& c = d.c;
  auto solver =
      pressure::make_pressure_solver(solver_name, {.tolerance = c.pressure.tolerance,
                                                   .max_iterations = c.pressure.max_iterations,
                                                   .amg_min_rows = 0});
  // One untimed solve sizes the solver's work vectors, which a run keeps between steps.
  std::vector<double> x = p.warm_start;
  pressure::SolveInfo info = solver->solve(p.system.a, p.system.b, x);
  for (auto _ : state) {
    std::copy(p.warm_start.begin(), p.warm_start.end(), p.system.x.begin());
    info = solver->solve(p.system.a, p.system.b, p.system.x);
    benchmark::DoNotOptimize(p.system.x.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.particles.size()));
  set_particle_counters(state, p.particles);
  state.counters["rows"] = double(p.system.a.rows);
  state.counters["cg_iterations"] = double(info.iterations);
  state.counters["relative_residual"] = info.relative_residual;
  if (!info.converged) state.SkipWithError("the PPE solve did not reach its tolerance");
}

/// One whole MPS time step (MpsSimulation::advance at the step the case asks for), including
/// the neighbour refresh when the particles have moved by more than the skin allows.
void BM_MpsStep(benchmark::State& state) {
  DamBreak* dp = prepared(state, [&]() -> DamBreak& { return dam_break(state.range(0)); });
  if (!dp) return;
  MpsSimulation& sim = *dp->sim;
  long ppe_iterations = 0;
  for (auto _ : state) {
    try {
      const StepReport rep = sim.advance(sim.next_dt());
      ppe_iterations += rep.ppe_iterations;
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(sim.particles().size()));
  set_particle_counters(state, sim.particles());
  state.counters["ppe_iterations"] = double(ppe_iterations) / double(state.iterations());
  state.counters["sim_time"] = sim.time();
}

/// The hybrid channel's lower region (examples/channel_T1.0_h0.5.yaml: Lx = 5 m, h = 0.5 m,
/// interface at d = 0.15 m) with the interface's own mesh (coupling::channel_lower_region) for
/// l0 = Lx / elements. elements = 500 and 1000 are the channel at l0 = 0.01 m and 0.005 m (501
/// and 1001 nodes).
struct LowerRegion {
  std::unique_ptr<bem::LowerRegionSolver> solver;
  Eigen::VectorXd phi;  ///< a smooth interface potential (a standing wave) [m^2/s]
};

LowerRegion& lower_region(long interface_elements) {
  static std::map<long, std::unique_ptr<LowerRegion>> cache;
  auto& slot = cache[interface_elements];
  if (slot) return *slot;
  constexpr double lx = 5.0, h = 0.5, d = 0.15;
  const double l0 = lx / double(interface_elements);
  auto r = std::make_unique<LowerRegion>();
  r->solver =
      std::make_unique<bem::LowerRegionSolver>(coupling::channel_lower_region(lx, h, d, l0));
  const Eigen::VectorXd& x = r->solver->interface_x();
  const double k = 3.0 * bem::kPi / lx;
  r->phi = (k * x.array()).cos().matrix();
  slot = std::move(r);
  return *slot;
}

void set_bem_counters(benchmark::State& state, bem::LowerRegionSolver& s) {
  state.counters["interface_nodes"] = s.n_interface();
  state.counters["nodes"] = s.n_nodes();
}

/// One step's BEM work: back-substitution of the factorized lower-region system for a new
/// interface potential, walls still (what the hybrid interface calls once per step).
void BM_BemSolve(benchmark::State& state) {
  LowerRegion* rp = prepared(state, [&]() -> LowerRegion& { return lower_region(state.range(0)); });
  if (!rp) return;
  LowerRegion& r = *rp;
  bem::LowerRegionSolver& s = *r.solver;
  for (auto _ : state) {
    s.solve(r.phi);
    benchmark::DoNotOptimize(s.interface_w().data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(s.n_interface()));
  set_bem_counters(state, s);
}

/// The interface velocity's response to a change of potential (dense flux operator): the
/// implicit coupling applies it once per Krylov iteration of the coupled pressure solve.
void BM_BemVelocityResponse(benchmark::State& state) {
  LowerRegion* rp = prepared(state, [&]() -> LowerRegion& { return lower_region(state.range(0)); });
  if (!rp) return;
  LowerRegion& r = *rp;
  bem::LowerRegionSolver& s = *r.solver;
  s.interface_flux_operator();  // built once, as the interface does at start-up
  Eigen::VectorXd du, dw;
  s.interface_velocity_response(r.phi, du, dw);  // sizes du and dw, which the interface keeps
  for (auto _ : state) {
    s.interface_velocity_response(r.phi, du, dw);
    benchmark::DoNotOptimize(dw.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(s.n_interface()));
  set_bem_counters(state, s);
}

/// The PPE matrix-vector product y = A x (CsrMatrix::multiply): the kernel of every Krylov
/// iteration. Bytes counted per product, the least the kernel must move from memory: the matrix
/// (8-byte value + 4-byte column per entry, 4-byte row start per row), x once and y once (8 bytes
/// per row each). bytes_per_second over the STREAM triad's below says how near the memory
/// bandwidth it runs.
void BM_PpeMatvec(benchmark::State& state) {
  PpeCase* pp = prepared(state, [&]() -> PpeCase& { return ppe_case(state.range(0)); });
  if (!pp) return;
  const pressure::CsrMatrix& a = pp->system.a;
  std::vector<double> y(a.rows);
  for (auto _ : state) {
    a.multiply(pp->warm_start, y);
    benchmark::DoNotOptimize(y.data());
  }
  const std::int64_t bytes = std::int64_t(a.val.size()) * 12 + std::int64_t(a.rows) * (4 + 8 + 8);
  state.SetBytesProcessed(state.iterations() * bytes);
  state.SetItemsProcessed(state.iterations() * std::int64_t(pp->particles.size()));
  set_particle_counters(state, pp->particles);
  state.counters["rows"] = double(a.rows);
}

/// The STREAM triad a = b + s c (McCalpin 1995) on three arrays of 2^22 doubles (96 MiB moved per
/// pass, far beyond the caches), OpenMP-parallel like the particle loops: the memory bandwidth
/// this machine gives at OMP_NUM_THREADS threads. Counted as 24 bytes per element (write
/// allocation not counted, as STREAM does).
void BM_StreamTriad(benchmark::State& state) {
  const std::size_t n = std::size_t(1) << 22;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double scalar = 3.0;
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + scalar * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(n) * 24);
}

/// What a second thread can give at most on this machine, without memory traffic: every thread
/// runs 24 independent multiply-add chains in registers (no loads or stores; 12 two-wide vector
/// chains, enough to keep a core's floating-point multipliers and adders busy through their
/// latency), so the work is bound by the core's floating-point units alone. Two threads on two
/// cores do twice the work of one in the same time; two threads sharing one physical core (the
/// two hardware threads of an SMT core, which a virtual machine may present as two CPUs) do
/// about as much as one. Counted as 2 flops per multiply-add; compare items per second at 1 and
/// 2 threads.
void BM_ComputeCeiling(benchmark::State& state) {
  constexpr int kChains = 24;
  const long iters = 1L << 22;
  for (auto _ : state) {
    double total = 0.0;
#pragma omp parallel reduction(+ : total)
    {
      double x[kChains];
      for (int k = 0; k < kChains; ++k) x[k] = 1.0 + 1e-3 * k + 1e-2 * omp_get_thread_num();
      const double m = 0.999999, a = 1e-6;
      for (long it = 0; it < iters; ++it)
        for (int k = 0; k < kChains; ++k) x[k] = x[k] * m + a;
      for (int k = 0; k < kChains; ++k) total += x[k];
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * iters * kChains * 2 * omp_get_max_threads());
}

/// The STREAM triad on arrays of a given size per thread (the argument: the three arrays' KiB per
/// thread), repeated: the bandwidth a second thread adds where the working set lives in a cache.
/// 384 KiB per thread sits in each core's L2; 6 MiB per thread (a 25,000-particle PPE hierarchy
/// in the AMG cycle's float storage is about that) in the shared L3, if the machine's L3 is
/// really there for it; compare with BM_StreamTriad (memory).
void BM_CacheTriad(benchmark::State& state) {
  const std::size_t per_thread = std::size_t(state.range(0)) * 1024 / 24;
  const std::size_t n = per_thread * std::size_t(omp_get_max_threads());
  const int reps = int(std::max<std::size_t>(1, (std::size_t(1) << 24) / n));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double scalar = 3.0;
  for (auto _ : state) {
#pragma omp parallel
    for (int rep = 0; rep < reps; ++rep) {
#pragma omp for schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + scalar * c[i];
    }
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(n) * 24 * reps);
}

/// One output frame of a long hybrid run's interface.csv (500 nodes, rows t,x,phi,u,w) added and
/// flushed after `frames` frames are already in the file: io::CsvWriter appends, so the time per
/// frame must not grow with the file (it rewrote the whole file at each flush before, a cost
/// proportional to the frames so far). The file is in the system's temporary folder.
void BM_CsvFrameFlush(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() /
                   fmt::format("hywave_bench_csv_{}", static_cast<long>(::getpid()));
  std::filesystem::create_directories(dir);
  io::CsvWriter csv(dir / "interface.csv", {"x", "phi", "u", "w"});
  const int nodes = 500;
  double t = 0.0;
  auto frame = [&] {
    for (int k = 0; k < nodes; ++k) {
      const double x = 0.01 * k, v[4] = {x, 1e-3 * std::sin(6.0 * x - t), 0.1 * std::cos(x + t),
                                         -0.05 * std::sin(x - 2.0 * t)};
      csv.add_row(t, v);
    }
    csv.flush();
    t += 0.1;
  };
  for (long f = 0; f < state.range(0); ++f) frame();
  for (auto _ : state) frame();
  state.SetItemsProcessed(state.iterations() * nodes);
  state.counters["file_MB"] = double(csv.size()) / 1e6;
  std::filesystem::remove_all(dir);
}

void mps_sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("fluid");
  for (long n : {10000L, 40000L, 160000L, 640000L}) b->Arg(n);
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

void bem_sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("elements");
  for (long n : {500L, 1000L}) b->Arg(n);
  b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_NeighborRebuild)->Apply(mps_sizes);
BENCHMARK(BM_PpeAssembly)->Apply(mps_sizes);
BENCHMARK_CAPTURE(BM_PpeSolve, cg_jacobi, "cg_jacobi")->Apply(mps_sizes);
BENCHMARK_CAPTURE(BM_PpeSolve, cg_amg, "cg_amg")->Apply(mps_sizes);
BENCHMARK(BM_MpsStep)->Apply(mps_sizes);
BENCHMARK(BM_PpeMatvec)->Apply(mps_sizes);
BENCHMARK(BM_StreamTriad)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CacheTriad)->ArgName("KiB_per_thread")->Arg(384)->Arg(6144)->UseRealTime()->Unit(
    benchmark::kMillisecond);
BENCHMARK(BM_ComputeCeiling)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BemSolve)->Apply(bem_sizes);
BENCHMARK(BM_BemVelocityResponse)->Apply(bem_sizes);
BENCHMARK(BM_CsvFrameFlush)->ArgName("frames")->Arg(10)->Arg(2000)->UseRealTime()->Unit(
    benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("omp_threads", std::to_string(omp_get_max_threads()));
  benchmark::AddCustomContext("bench_case", HYWAVE_BENCH_CASE);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
