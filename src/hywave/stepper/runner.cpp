#include "hywave/stepper/runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <fstream>
#include <cmath>

#include "hywave/errors.hpp"
#include "hywave/io/atomic_file.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/io/json.hpp"
#include "hywave/io/vtu_writer.hpp"
#include "hywave/probes/probes.hpp"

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
      .add("reference", std::move(ref));
  if (!bodies.empty()) o.add("bodies", std::move(bodies));
  return o;
}

}  // namespace

void check_output_folder(const Case& c, const std::filesystem::path& outdir, bool force) {
  std::error_code ec;
  if (force || !std::filesystem::is_directory(outdir, ec) ||
      std::filesystem::is_empty(outdir, ec))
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

RunResult run_case(const Case& c, const RunOptions& options) {
  if (c.threads > 0) omp_set_num_threads(c.threads);
  check_output_folder(c, options.outdir, options.force);
  MpsSimulation sim(c);  // may throw InputError before anything is written
  const probes::ProbeSet probe_set(probes::case_probes(c), sim.reference());

  const auto& out = options.outdir;
  std::error_code ec;
  std::filesystem::create_directories(out / "frames", ec);
  if (ec)
    throw IoError(fmt::format("{}: cannot create output folder: {}", out.string(), ec.message()));
  io::write_file_atomic(out / "case.yaml", resolved_case_yaml(c));
  io::write_file_atomic(out / "probes.json", probe_set.definitions_json());

  io::CsvWriter probe_csv(out / "probes.csv", probe_set.names());
  io::PvdWriter pvd(out / "particles.pvd");
  // The interface state (seed paper, Fig. 7): one row per BEM node and output frame.
  std::unique_ptr<io::CsvWriter> interface_csv;
  if (sim.hybrid_interface())
    interface_csv = std::make_unique<io::CsvWriter>(out / "interface.csv",
                                                    std::vector<std::string>{"x", "phi", "u", "w"});
  // Rigid bodies: one row per body and probe sample (bodies/rigid_body.hpp for the signs).
  std::unique_ptr<io::CsvWriter> bodies_csv;
  if (!sim.bodies().empty()) {
    bodies_csv = std::make_unique<io::CsvWriter>(
        out / "bodies.csv",
        std::vector<std::string>{"body", "x", "z", "theta", "u", "w", "omega", "fx", "fz", "my",
                                 "mooring_fx", "deck_water"});
    io::JsonObject names;  // keyed by the body column of bodies.csv
    for (std::size_t k = 0; k < sim.bodies().size(); ++k) {
      const auto& b = sim.bodies()[k];
      io::JsonObject o;
      o.add("name", b.spec().name)
          .add("mass", b.spec().mass)
          .add("inertia", b.spec().inertia)
          .add("x_g", b.spec().center_of_gravity.x)
          .add("z_g", b.spec().center_of_gravity.z);
      names.add(std::to_string(k), std::move(o));
    }
    io::JsonObject o;
    o.add("bodies", std::move(names));
    io::write_json_file(out / "bodies.json", o);
  }
  std::vector<double> values;
  RunStats st;
  const auto t_start = Clock::now();
  int frame = 0;

  auto write_frame = [&] {
    const auto t0 = Clock::now();
    const std::string name = fmt::format("frames/particles_{:06d}.vtu", frame++);
    io::write_vtu(out / name, sim.particles(), sim.time(), io::vtu_options(c.output));
    pvd.add_frame(sim.time(), out / name);
    probe_csv.flush();
    if (bodies_csv) bodies_csv->flush();
    if (const auto* in = sim.hybrid_interface()) {
      for (std::size_t k = 0; k < in->node_x().size(); ++k) {
        const Vec2 v = in->velocity_at(in->node_x()[k]);
        const double row[4] = {in->node_x()[k], in->node_phi(k), v.x, v.z};
        interface_csv->add_row(sim.time(), row);
      }
      interface_csv->flush();
    }
    sim.phase_times().output += seconds_since(t0);
  };
  auto sample_probes = [&] {
    const auto t0 = Clock::now();
    probe_set.sample(sim.particles(), values);
    probe_csv.add_row(sim.time(), values);
    for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
      const auto& body = sim.bodies()[b];
      const auto& l = body.loads();
      const double row[12] = {double(b),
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
                              body.deck_water(sim.particles(), c.spacing)};
      bodies_csv->add_row(sim.time(), row);
    }
    sim.phase_times().output += seconds_since(t0);
  };
  auto write_summary = [&](const std::string& status, const std::string& message) {
    st.wall_s = seconds_since(t_start);
    io::write_json_file(out / "summary.json", summary_json(c, sim, st, status, message));
  };

  const double t_end = c.time.end;
  const double eps = 1e-9 * std::max(1.0, t_end);
  double next_frame = c.time.output_interval, next_probe = c.time.probe_interval;
  try {
    if (c.time.settle > 0.0) sim.settle(c.time.settle, c.time.settle_damping);  // before t = 0
    sample_probes();
    write_frame();
    while (sim.time() < t_end - eps) {
      const double dt = std::min(sim.next_dt(), std::max(t_end - sim.time(), 1e-12));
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
      if (sim.time() >= next_probe - eps || last) {
        sample_probes();
        while (next_probe <= sim.time() + eps) next_probe += c.time.probe_interval;
      }
      bool framed = false;
      if (sim.time() >= next_frame - eps || last) {
        write_frame();
        framed = true;
        while (next_frame <= sim.time() + eps) next_frame += c.time.output_interval;
      }
      if (options.on_progress) {
        Progress pr;
        pr.time = sim.time();
        pr.end_time = t_end;
        pr.steps = sim.steps();
        pr.particles = sim.particles().size();
        pr.ppe_iterations = rep.ppe_iterations;
        const double wall = seconds_since(t_start);
        pr.seconds_per_step = wall / double(sim.steps());
        pr.eta_seconds = sim.time() > 0 ? wall * (t_end - sim.time()) / sim.time() : 0.0;
        pr.output_frame = framed;
        options.on_progress(pr);
      }
      if (options.stop_requested && options.stop_requested() && sim.time() < t_end - eps) {
        if (!framed) write_frame();  // the state reached, whole
        const std::string msg = fmt::format(
            "interrupted at t = {:.6g} s (step {}); the outputs up to then are complete in {}",
            sim.time(), sim.steps(), out.string());
        write_summary("interrupted", msg);
        RunResult res{false, msg, out / "summary.json"};
        res.interrupted = true;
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
    return {false, e.what(), out / "summary.json"};
  }
  const std::string msg =
      st.ppe_unconverged
          ? fmt::format(
                "completed; the pressure solve missed its tolerance in {} steps (worst "
                "relative residual {:.2e})",
                st.ppe_unconverged, st.ppe_worst_residual)
          : "completed";
  write_summary("completed", msg);
  return {true, msg, out / "summary.json"};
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
