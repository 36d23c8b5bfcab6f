#include "hywave/stepper/runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/atomic_file.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/io/json.hpp"
#include "hywave/io/vtu_writer.hpp"
#include "hywave/probes/probes.hpp"
#include "hywave/wavemakers/wave_checks.hpp"

namespace hywave {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct RunStats {
  double wall_s = 0.0;
  double dt_sum = 0.0, dt_min = 0.0, dt_max = 0.0;
  long ppe_iterations = 0;
  long ppe_unconverged = 0;
  double ppe_worst_residual = 0.0;
};

/// What went wrong in a run short of a failure: lost particles, pressure solves that missed
/// their tolerance (summary.json's "warnings" hold these after the case's own).
std::vector<std::string> run_warnings(const Case& c, const MpsSimulation& sim, const RunStats& st) {
  std::vector<std::string> w;
  if (sim.lost_particles() > 0)
    w.push_back(fmt::format("{} fluid particle(s) left the domain (limit "
                            "limits.max_lost_fraction = {}); the first: {}",
                            sim.lost_particles(), c.limits.max_lost_fraction, sim.first_loss()));
  if (st.ppe_unconverged > 0)
    w.push_back(fmt::format("the pressure solve missed its tolerance (pressure.tolerance = {}) in "
                            "{} step(s); worst relative residual {:.2e}",
                            c.pressure.tolerance, st.ppe_unconverged, st.ppe_worst_residual));
  return w;
}

io::JsonObject summary_json(const Case& c, const MpsSimulation& sim, const RunStats& st,
                            const std::string& status, const std::string& message) {
  const ParticleSet& p = sim.particles();
  const long steps = sim.steps();
  const PhaseTimes& ph = sim.phase_times();
  io::JsonObject counts;
  counts.add("fluid", p.count(Kind::Fluid))
      .add("wall", p.count(Kind::Wall))
      .add("dummy", p.count(Kind::Dummy))
      .add("total", p.size());
  io::JsonObject phases;
  phases.add("neighbors", ph.neighbors)
      .add("solids", ph.solids)
      .add("explicit", ph.explicit_step)
      .add("ppe_assembly", ph.ppe_assembly)
      .add("ppe_solve", ph.ppe_solve)
      .add("correction", ph.correction)
      .add("bodies", ph.bodies)
      .add("output", ph.output);
  if (const auto* in = sim.hybrid_interface()) {
    phases.add("bem_assembly", in->assembly_seconds())
        .add("bem_factorization", in->factorization_seconds())
        .add("bem_solve", in->solve_seconds())
        .add("coupling_exchange", in->exchange_seconds());
  }
  io::JsonObject bodies;  // the last state of each body and its measured added mass
  for (const auto& b : sim.bodies()) {
    const auto& m = b.added_mass();
    io::JsonObject o;
    o.add("x", b.position().x)
        .add("z", b.position().z)
        .add("theta", b.angle())
        .add("added_mass_sway", m[0][0])
        .add("added_mass_heave", m[1][1])
        .add("added_inertia_roll", m[2][2])
        .add("added_mass_sway_roll", m[0][2]);
    bodies.add(b.spec().name, std::move(o));
  }
  io::JsonObject ref;
  ref.add("n0", sim.reference().n0)
      .add("n0_laplacian", sim.reference().n0_lap)
      .add("lambda", sim.reference().lambda);
  io::JsonObject o;
  o.add("status", status)
      .add("message", message)
      .add("case", c.name)
      .add("hywave_version", HYWAVE_VERSION)
      .add("threads", static_cast<std::int64_t>(omp_get_max_threads()))
      .add("n_particles", std::move(counts))
      .add("n_steps", static_cast<std::int64_t>(steps))
      .add("t_end", sim.time())
      .add("dt", steps ? st.dt_sum / steps : 0.0)
      .add("dt_min", st.dt_min)
      .add("dt_max", st.dt_max)
      .add("wall_time_s", st.wall_s)
      .add("us_per_particle_step",
           steps && p.size() ? 1e6 * st.wall_s / (double(steps) * double(p.size())) : 0.0)
      .add("phases_s", std::move(phases))
      .add("ppe_iterations_mean", steps ? double(st.ppe_iterations) / steps : 0.0)
      .add("ppe_unconverged_steps", static_cast<std::int64_t>(st.ppe_unconverged))
      .add("ppe_worst_residual", st.ppe_worst_residual)
      .add("lost_particles", sim.lost_particles())
      .add("warnings", [&] {
        std::vector<std::string> w = case_warnings(c);
        for (std::string& s : run_warnings(c, sim, st)) w.push_back(std::move(s));
        return w;
      }())
      .add("reference", std::move(ref));
  if (!bodies.empty()) o.add("bodies", std::move(bodies));
  return o;
}

}  // namespace

std::vector<std::string> case_warnings(const Case& c) {
  std::vector<std::string> w;
  for (const BodySpec& b : c.bodies)
    for (const std::string& edge : geometry::hull_edges_on_lattice(b, c.spacing))
      w.push_back(fmt::format("body '{}': its edge at {} runs along a row of lattice points (an "
                              "odd multiple of l0/2 = {} m); the fluid sees it l0/2 further out; "
                              "move it by l0/2",
                              b.name, edge, 0.5 * c.spacing));
  for (std::string& s : wavemakers::wave_warnings(c)) w.push_back(std::move(s));
  return w;
}

void check_output_folder(const Case& c, const std::filesystem::path& outdir, bool force) {
  std::error_code ec;
  if (force || !std::filesystem::is_directory(outdir, ec) || std::filesystem::is_empty(outdir, ec))
    return;
  std::string previous;  // name of the case whose results the folder holds
  {
    std::ifstream in(outdir / "case.yaml");
    for (std::string line; in && std::getline(in, line);) {
      if (line.rfind("name: ", 0) != 0) continue;
      previous = line.substr(6);
      if (previous.size() >= 2 && previous.front() == '"' && previous.back() == '"')
        previous = previous.substr(1, previous.size() - 2);
      break;
    }
  }
  if (!previous.empty() && previous == c.name) return;  // a rerun of the same case
  throw InputError(outdir.string(), 0, "",
                   previous.empty()
                       ? "output folder is not empty and holds no hywave run; use --force to "
                         "write into it anyway, or choose another folder with -o"
                       : fmt::format("output folder holds the results of case '{}', not '{}'; use "
                                     "--force to overwrite them, or choose another folder with -o",
                                     previous, c.name));
}

std::vector<std::string> bodies_csv_columns() {
  return {"body", "x", "z", "theta", "u", "w", "omega", "fx", "fz", "my", "mooring_fx",
          "deck_water"};
}

std::vector<std::string> interface_csv_columns() { return {"x", "phi", "u", "w"}; }

std::array<double, 12> bodies_csv_row(const MpsSimulation& sim, std::size_t b, double spacing) {
  const auto& body = sim.bodies()[b];
  const auto& l = body.loads();
  return {double(b),
          body.position().x,
          body.position().z,
          body.angle(),
          body.velocity().x,
          body.velocity().z,
          body.angular_velocity(),
          l.fluid_force.x,
          l.fluid_force.z,
          l.fluid_moment,
          l.mooring_x,
          body.deck_water(sim.particles(), spacing)};
}

std::array<double, 4> interface_csv_row(const coupling::HybridInterface& in, std::size_t n) {
  const Vec2 v = in.velocity_at(in.node_x()[n]);
  return {in.node_x()[n], in.node_phi(n), v.x, v.z};
}

std::string checkpoint_case_text(const Case& c) {
  Case k = c;
  k.time.end = 0.0;
  k.threads = 0;
  k.time.checkpoint_interval = 0.0;
  return resolved_case_yaml(k);
}

namespace {

/// The resolved case texts of a checkpoint and of the case given, and where they first differ.
std::string case_difference(const std::string& saved, const std::string& now) {
  std::istringstream a(saved), b(now);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(a, la)),
               hb = static_cast<bool>(std::getline(b, lb));
    if (!ha && !hb) return "";
    if (!ha) la = "(end)";
    if (!hb) lb = "(end)";
    if (la != lb)
      return fmt::format("line {} of the resolved case is '{}' in the checkpoint and '{}' now",
                         line, la, lb);
  }
}

/// Where the run stands between steps, apart from the simulation itself: the output schedule,
/// the frame count and the statistics behind summary.json.
struct RunCounters {
  std::int64_t frame = 0;                                            ///< frames written
  double next_frame = 0.0, next_probe = 0.0, next_checkpoint = 0.0;  ///< [s]
  RunStats stats;
};

/// The first part of a checkpoint: enough to refuse a restart before anything is built.
struct CheckpointHead {
  std::string case_text;
  std::string version;  ///< HYWAVE_VERSION of the hywave that wrote it
  double time = 0.0;  ///< [s]
  long steps = 0;
};

CheckpointHead read_head(io::CheckpointReader& r) {
  r.expect_section("run");
  CheckpointHead h;
  h.case_text = r.string();
  h.version = r.string();
  h.time = r.f64();
  h.steps = r.i64();
  return h;
}

/// A CSV file of the run as the checkpoint left it: its first `size` bytes, of hash `hash`. The
/// files only ever grow by rows between flushes (CsvWriter appends them),
/// and the checkpoint is written after they are flushed, so whatever happened to the run after
/// the checkpoint (killed, stopped, went on), the file on disk still begins with those bytes.
/// Keeping the length and hash instead of the text keeps the checkpoint's size independent of
/// the run's length.
std::string csv_at_checkpoint(io::CheckpointReader& r, const std::filesystem::path& dir,
                              const io::CsvWriter& w) {
  const std::string name = r.string();
  const std::uint64_t size = r.u64(), hash = r.u64();
  if (name != w.path().filename().string())
    r.fail(fmt::format("checkpoint names the output file '{}' where '{}' was expected", name,
                       w.path().filename().string()));
  std::ifstream in(dir / name, std::ios::binary);
  std::stringstream ss;
  if (in) ss << in.rdbuf();
  std::string text = std::move(ss).str();
  if (text.size() < size)
    throw InputError((dir / name).string(), 0, "",
                     fmt::format("holds {} bytes, fewer than the {} it had at the checkpoint; the "
                                 "output folder was changed after the run, so it cannot be "
                                 "restarted (run it afresh without --restart)",
                                 text.size(), size));
  text.resize(size);
  if (io::fnv1a64(text) != hash)
    throw InputError((dir / name).string(), 0, "",
                     "differs from what it held at the checkpoint; the output folder was changed "
                     "after the run, so it cannot be restarted (run it afresh without --restart)");
  return text;
}

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  if (c.threads > 0) omp_set_num_threads(c.threads);
  const auto& out = options.outdir;
  const std::filesystem::path checkpoint_file = out / kCheckpointFile;
  const double t_end = c.time.end;
  const double eps = 1e-9 * std::max(1.0, t_end);

  // A restart is refused, before anything is built or written, unless the folder holds a whole
  // checkpoint of this very case short of the end time; the folder is then this case's own.
  std::optional<io::CheckpointReader> checkpoint;
  if (options.restart) {
    std::error_code ec;
    if (!std::filesystem::exists(checkpoint_file, ec))
      throw InputError(checkpoint_file.string(), 0, "",
                       "no checkpoint to restart from; run without --restart to start afresh");
    checkpoint = io::read_checkpoint_file(checkpoint_file);
    const CheckpointHead head = read_head(*checkpoint);
    // Another version may step differently: the continued run would then match neither an
    // uninterrupted run of the old version nor of this one.
    if (head.version != HYWAVE_VERSION)
      throw InputError(checkpoint_file.string(), 0, "",
                       fmt::format("the checkpoint was written by hywave {}, this is hywave {}: "
                                   "a continued run would not be the same as an uninterrupted "
                                   "one; restart with hywave {} or run afresh without --restart",
                                   head.version, HYWAVE_VERSION, head.version));
    const std::string diff = case_difference(head.case_text, checkpoint_case_text(c));
    if (!diff.empty())
      throw InputError(checkpoint_file.string(), 0, "",
                       "the checkpoint is of another case than the one given (" + diff +
                           "); restart with the case, --set overrides and options of the "
                           "interrupted run (only --end-time and --threads may change)");
    if (head.time >= t_end - eps)
      throw InputError(checkpoint_file.string(), 0, "",
                       fmt::format("the checkpoint is at t = {:.9g} s (step {}), not before "
                                   "time.end = {:.9g} s: nothing to continue; give a later "
                                   "--end-time to extend the run",
                                   head.time, head.steps, t_end));
  } else {
    check_output_folder(c, out, options.force);
  }
  MpsSimulation sim(c);  // may throw InputError before anything is written
  const probes::ProbeSet probe_set(probes::case_probes(c), sim.reference());

  io::CsvWriter probe_csv(out / "probes.csv", probe_set.names());
  io::PvdWriter pvd(out / "particles.pvd");
  // The interface state (seed paper, Fig. 7): one row per BEM node and output frame.
  std::unique_ptr<io::CsvWriter> interface_csv;
  if (sim.hybrid_interface())
    interface_csv = std::make_unique<io::CsvWriter>(out / "interface.csv", interface_csv_columns());
  // Rigid bodies: one row per body and probe sample (bodies/rigid_body.hpp for the signs).
  std::unique_ptr<io::CsvWriter> bodies_csv;
  if (!sim.bodies().empty())
    bodies_csv = std::make_unique<io::CsvWriter>(out / "bodies.csv", bodies_csv_columns());
  // Every CSV of the run, in the checkpoint's order.
  std::vector<io::CsvWriter*> csvs{&probe_csv};
  if (interface_csv) csvs.push_back(interface_csv.get());
  if (bodies_csv) csvs.push_back(bodies_csv.get());

  RunCounters k;
  k.next_frame = c.time.output_interval;
  k.next_probe = c.time.probe_interval;
  k.next_checkpoint = c.time.checkpoint_interval;
  std::vector<io::PvdWriter::Frame> pvd_frames;
  std::vector<std::string> csv_texts;
  if (checkpoint) {
    // The rest of the checkpoint, checked whole before the folder is touched.
    io::CheckpointReader& r = *checkpoint;
    r.expect_section("counters");
    k.frame = r.i64();
    k.next_frame = r.f64();
    k.next_probe = r.f64();
    k.next_checkpoint = r.f64();
    r.bytes(&k.stats, sizeof k.stats);
    r.expect_section("outputs");
    const std::uint64_t n_frames = r.u64();
    for (std::uint64_t f = 0; f < n_frames; ++f) {
      io::PvdWriter::Frame fr;
      fr.time = r.f64();
      fr.file = r.string();
      pvd_frames.push_back(std::move(fr));
    }
    if (r.u64() != csvs.size()) r.fail("checkpoint holds another set of CSV outputs than the case");
    for (io::CsvWriter* w : csvs) csv_texts.push_back(csv_at_checkpoint(r, out, *w));
    sim.load_state(r);
    r.expect_end();
  }
  // Only the checkpoint of this run may stand in the folder: an older one would not match the
  // outputs a fresh run writes over it.
  std::error_code ec;
  if (!checkpoint) std::filesystem::remove(checkpoint_file, ec);
  std::filesystem::create_directories(out / "frames", ec);
  if (ec)
    throw IoError(fmt::format("{}: cannot create output folder: {}", out.string(), ec.message()));
  // Temporary files of a run killed while writing (io/atomic_file.hpp).
  io::remove_stale_temp_files(out);
  io::remove_stale_temp_files(out / "frames");
  io::write_file_atomic(out / "case.yaml", resolved_case_yaml(c));
  io::write_file_atomic(out / "probes.json", probe_set.definitions_json());
  if (!sim.bodies().empty()) {
    io::JsonObject names;  // keyed by the body column of bodies.csv
    for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
      const auto& body = sim.bodies()[b];
      io::JsonObject o;
      o.add("name", body.spec().name)
          .add("mass", body.spec().mass)
          .add("inertia", body.spec().inertia)
          .add("x_g", body.spec().center_of_gravity.x)
          .add("z_g", body.spec().center_of_gravity.z);
      names.add(std::to_string(b), std::move(o));
    }
    io::JsonObject o;
    o.add("bodies", std::move(names));
    io::write_json_file(out / "bodies.json", o);
  }
  if (checkpoint) {
    // Back to the outputs of the checkpoint: rows and frames written after it are dropped (the
    // continued run writes them again, the same).
    for (std::size_t i = 0; i < csvs.size(); ++i) {
      csvs[i]->resume(std::move(csv_texts[i]));
      csvs[i]->flush();
    }
    pvd.resume(std::move(pvd_frames));
    checkpoint.reset();
  }

  std::vector<double> values;
  RunStats& st = k.stats;
  const double wall_before = st.wall_s;  // of the runs this one continues
  const auto t_start = Clock::now();

  auto write_frame = [&] {
    const auto t0 = Clock::now();
    const std::string name = fmt::format("frames/particles_{:06d}.vtu", k.frame++);
    io::write_vtu(out / name, sim.particles(), sim.time(), io::vtu_options(c.output));
    pvd.add_frame(sim.time(), out / name);
    probe_csv.flush();
    if (bodies_csv) bodies_csv->flush();
    if (const auto* in = sim.hybrid_interface()) {
      for (std::size_t n = 0; n < in->node_x().size(); ++n)
        interface_csv->add_row(sim.time(), interface_csv_row(*in, n));
      interface_csv->flush();
    }
    sim.phase_times().output += seconds_since(t0);
  };
  auto sample_probes = [&] {
    const auto t0 = Clock::now();
    probe_set.sample(sim.particles(), values);
    probe_csv.add_row(sim.time(), values);
    for (std::size_t b = 0; b < sim.bodies().size(); ++b)
      bodies_csv->add_row(sim.time(), bodies_csv_row(sim, b, c.spacing));
    sim.phase_times().output += seconds_since(t0);
  };
  // The CSVs are flushed first, so that the files on disk begin with what the checkpoint
  // records of them (csv_at_checkpoint).
  auto write_checkpoint = [&] {
    const auto t0 = Clock::now();
    for (io::CsvWriter* w : csvs) w->flush();
    st.wall_s = wall_before + seconds_since(t_start);
    io::CheckpointWriter w;
    w.begin_section("run");
    w.string(checkpoint_case_text(c));
    w.string(HYWAVE_VERSION);
    w.f64(sim.time());
    w.i64(sim.steps());
    w.begin_section("counters");
    w.i64(k.frame);
    w.f64(k.next_frame);
    w.f64(k.next_probe);
    w.f64(k.next_checkpoint);
    w.bytes(&st, sizeof st);
    w.begin_section("outputs");
    w.u64(pvd.frames().size());
    for (const auto& f : pvd.frames()) {
      w.f64(f.time);
      w.string(f.file);
    }
    w.u64(csvs.size());
    for (const io::CsvWriter* csv : csvs) {
      w.string(csv->path().filename().string());
      w.u64(csv->size());
      w.u64(csv->hash());
    }
    sim.save_state(w);
    io::write_checkpoint_file(checkpoint_file, w);
    sim.phase_times().output += seconds_since(t0);
  };
  auto write_summary = [&](const std::string& status, const std::string& message) {
    st.wall_s = wall_before + seconds_since(t_start);
    io::write_json_file(out / "summary.json", summary_json(c, sim, st, status, message));
  };

  const long steps_before = sim.steps();
  const double time_before = sim.time();
  try {
    if (!options.restart) {
      if (c.time.settle > 0.0) sim.settle(c.time.settle, c.time.settle_damping);  // before t = 0
      sample_probes();
      write_frame();
      write_checkpoint();  // a run killed from here on can be restarted
    }
    while (sim.time() < t_end - eps) {
      const double dt = closing_step(sim.next_dt(), t_end - sim.time());
      const StepReport rep = sim.advance(dt);
      st.dt_sum += rep.dt;
      st.dt_min = st.dt_min > 0 ? std::min(st.dt_min, rep.dt) : rep.dt;
      st.dt_max = std::max(st.dt_max, rep.dt);
      st.ppe_iterations += rep.ppe_iterations;
      if (!rep.ppe_converged) {
        ++st.ppe_unconverged;
        st.ppe_worst_residual = std::max(st.ppe_worst_residual, rep.ppe_residual);
      }
      const bool last = sim.time() >= t_end - eps;
      if (sim.time() >= k.next_probe - eps || last) {
        sample_probes();
        while (k.next_probe <= sim.time() + eps) k.next_probe += c.time.probe_interval;
      }
      bool framed = false;
      if (sim.time() >= k.next_frame - eps || last) {
        write_frame();
        framed = true;
        while (k.next_frame <= sim.time() + eps) k.next_frame += c.time.output_interval;
      }
      const double ci = c.time.checkpoint_interval;
      if (ci > 0.0 && !last && sim.time() >= k.next_checkpoint - eps) {
        while (k.next_checkpoint <= sim.time() + eps) k.next_checkpoint += ci;
        write_checkpoint();
      }
      if (options.on_progress) {
        Progress pr;
        pr.time = sim.time();
        pr.end_time = t_end;
        pr.steps = sim.steps();
        pr.particles = sim.particles().size();
        pr.ppe_iterations = rep.ppe_iterations;
        const double wall = seconds_since(t_start);  // of this process, over its own steps
        pr.seconds_per_step = wall / double(std::max(1L, sim.steps() - steps_before));
        const double done = sim.time() - time_before;
        pr.eta_seconds = done > 0 ? wall * (t_end - sim.time()) / done : 0.0;
        pr.output_frame = framed;
        options.on_progress(pr);
      }
      if (options.stop_requested && options.stop_requested() && !last) {
        // The checkpoint first, then a frame of the state reached for the user to look at; a
        // restart returns to the checkpoint's outputs, so that frame does not count there.
        write_checkpoint();
        if (!framed) write_frame();
        const std::string msg = fmt::format(
            "interrupted at t = {:.6g} s (step {}); the outputs up to then are complete in {} "
            "and a checkpoint is written to continue from",
            sim.time(), sim.steps(), out.string());
        write_summary("interrupted", msg);
        RunResult res{false, msg, out / "summary.json", true, run_warnings(c, sim, st)};
        return res;
      }
    }
  } catch (const SimulationError& e) {
    // Keep what the run produced so far, then report.
    try {
      probe_csv.flush();
      if (bodies_csv) bodies_csv->flush();
    } catch (const IoError&) {
    }
    write_summary("failed", e.what());
    return {false, e.what(), out / "summary.json", false, run_warnings(c, sim, st)};
  }
  const std::string msg =
      st.ppe_unconverged
          ? fmt::format(
                "completed; the pressure solve missed its tolerance in {} steps (worst "
                "relative residual {:.2e})",
                st.ppe_unconverged, st.ppe_worst_residual)
          : "completed";
  write_summary("completed", msg);
  // Last, so that a run killed before it restarts from the previous checkpoint and writes the
  // summary; this one lets --restart with a later --end-time extend the run.
  write_checkpoint();
  return {true, msg, out / "summary.json", false, run_warnings(c, sim, st)};
}

double closing_step(double dt, double left) {
  constexpr double kClosingSteps = 20.0;  // steps over which the remainder is spread
  left = std::max(left, 1e-12);
  // a remainder within rounding of one step is that step (t_end a multiple of dt)
  if (left <= dt * (1.0 + 1e-6)) return left;
  const double steps = left / dt;
  const double whole = std::round(steps);  // a multiple of dt, up to rounding: steps of dt
  if (steps > kClosingSteps || std::abs(steps - whole) <= 1e-6 * whole) return dt;
  return left / std::ceil(steps);  // the rest in equal steps, each at least (1 - 1/20) dt
}

CaseEstimate estimate_case(const Case& c) {
  MpsSimulation sim(c);
  CaseEstimate e;
  e.fluid = sim.particles().count(Kind::Fluid);
  e.wall = sim.particles().count(Kind::Wall);
  e.dummy = sim.particles().count(Kind::Dummy);
  e.ref = sim.reference();
  e.first_dt = sim.next_dt();
  // Free-surface flows reach speeds of order sqrt(2 g H); the CFL limit then sets the step.
  double z_lo = sim.particles().position[0].z, z_hi = z_lo;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().kind[i] == Kind::Fluid) {
      z_lo = std::min(z_lo, sim.particles().position[i].z);
      z_hi = std::max(z_hi, sim.particles().position[i].z);
    }
  double dt = c.time.dt;
  if (dt <= 0.0) {
    const double u = std::sqrt(2.0 * c.gravity * std::max(z_hi - z_lo, c.spacing));
    dt = std::min(c.time.dt_max, c.time.cfl * c.spacing / std::max(u, 1e-12));
  }
  e.estimated_steps = c.time.end / dt;
  // The frame at t = 0 (a still lattice compresses far better than the frames that follow).
  const double first_frame =
      double(io::vtu_contents(sim.particles(), sim.time(), io::vtu_options(c.output)).size());
  // Time a few steps of this case on this machine and scale; the very first steps, from rest
  // and a cold pressure guess, are left out of the timing.
  for (int k = 0; k < 4; ++k) sim.advance(sim.next_dt());
  const auto t0 = Clock::now();
  const int timed_steps = 4;
  for (int k = 0; k < timed_steps; ++k) sim.advance(sim.next_dt());
  e.estimated_seconds = seconds_since(t0) / timed_steps * e.estimated_steps;
  e.output = predict_output_size(c, sim, first_frame);  // the later frames from this state
  return e;
}

}  // namespace hywave
