// hywave command-line interface: argument handling, progress display and error reporting only.
// Everything else is the library (hywave::core).
#include <csignal>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <vector>
#include <omp.h>

#include "hywave/geometry/polygon.hpp"
#include "hywave/errors.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/stepper/runner.hpp"

namespace {

constexpr int kExitInput = 2;       // bad case file, override or arguments
constexpr int kExitSimulation = 3;  // the run went unstable or failed
constexpr int kExitIo = 4;          // output could not be written
constexpr int kExitInterrupted = 130;  // stopped by SIGINT or SIGTERM (after a clean stop)

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

std::string human_seconds(double s) {
  if (!(s >= 0)) return "?";
  if (s < 60) return fmt::format("{:.0f}s", s);
  if (s < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60));
  return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::fmod(s, 3600) / 60);
}

std::string human_bytes(double b) {
  if (b < 1e3) return fmt::format("{:.0f} B", b);
  if (b < 1e6) return fmt::format("{:.1f} kB", b / 1e3);
  if (b < 1e9) return fmt::format("{:.1f} MB", b / 1e6);
  return fmt::format("{:.2f} GB", b / 1e9);
}

class ProgressDisplay {
 public:
  ProgressDisplay() : tty_(isatty(fileno(stderr))) {}
  void operator()(const hywave::Progress& p) {
    const std::string line = fmt::format(
        "t = {:.4f} / {:.4g} s  step {}  {} particles  PPE {} it  {:.2f} ms/step  ETA {}", p.time,
        p.end_time, p.steps, p.particles, p.ppe_iterations, 1e3 * p.seconds_per_step,
        human_seconds(p.eta_seconds));
    if (tty_) {
      if (p.steps % 10 == 0 || p.output_frame) std::fprintf(stderr, "\r%s\033[K", line.c_str());
    } else if (p.output_frame) {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }
  void finish() {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_;
};

/// `s` quoted for a POSIX shell where it needs to be.
std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:,+@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// The command line of this run with --restart added: the same case, overrides and folder.
std::string resume_command(int argc, char** argv) {
  std::string cmd;
  bool has_restart = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    has_restart = has_restart || a == "--restart";
    cmd += (i ? " " : "") + shell_word(a);
  }
  return has_restart ? cmd : cmd + " --restart";
}

}  // namespace

/// Mass properties of a body and, in a channel, how far it sits from floating equilibrium in
/// calm water (z = 0) at rest.
void print_body_statics(const hywave::Case& c, const hywave::BodySpec& b) {
  using hywave::geometry::area_properties;
  using hywave::geometry::clip_below;
  fmt::print("# body '{}': mass {:.6g} kg/m, inertia {:.6g} kg m^2/m about G = ({:.6g}, {:.6g}) m\n",
             b.name, b.mass, b.inertia, b.center_of_gravity.x, b.center_of_gravity.z);
  if (!c.channel.enabled) return;
  auto displaced = [&](double dz) {  // water mass displaced with the rest hull moved up by dz
    std::vector<hywave::Vec2> h = b.hull;
    for (auto& p : h) p.z += dz;
    const auto wet = clip_below(h, 0.0);
    return wet.size() < 3 ? 0.0 : c.fluid.density * area_properties(wet).area;
  };
  double lo = -10.0, hi = 10.0;  // displaced(dz) falls as dz grows
  if (displaced(lo) < b.mass) {
    fmt::print("#   it is heavier than the water its hull can displace: it sinks\n");
    return;
  }
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (displaced(mid) > b.mass ? lo : hi) = mid;
  }
  fmt::print("#   at rest it displaces {:.6g} kg/m of water; it floats in calm water when moved up "
             "by {:.4g} m from its rest position\n",
             displaced(0.0), std::abs(lo + hi) < 2e-9 ? 0.0 : 0.5 * (lo + hi));
}

int main(int argc, char** argv) {
  CLI::App app{"hywave: a 2D hybrid particle (MPS) and boundary element numerical wave tank"};
  app.set_version_flag("--version", std::string("hywave ") + HYWAVE_VERSION);
  app.require_subcommand(1);

  std::string case_file, outdir;
  double end_time = -1.0;
  int threads = 0;
  std::vector<std::string> overrides;

  auto* run = app.add_subcommand("run", "Run a case and write its results to OUTDIR");
  run->add_option("case", case_file, "Case file (YAML)")->required();
  run->add_option("-o,--output", outdir, "Output folder (default: out/<case name>)");
  run->add_option("--end-time", end_time, "Simulated end time [s], overrides time.end");
  run->add_option("--threads", threads, "OpenMP threads (default: the case's, else all cores)");
  run->add_option("--set", overrides, "Override a case key: key.path=value (repeatable)");
  bool force = false;
  auto* force_flag =
      run->add_flag("--force", force,
                    "Write into an output folder that holds another case's results or other files");
  bool restart = false;
  run->add_flag("--restart", restart,
                "Continue the run in OUTDIR from its checkpoint (same case and --set overrides; "
                "--end-time may be later)")
      ->excludes(force_flag);

  auto* check = app.add_subcommand("check", "Validate a case and print what the run would be");
  // Pictures without ParaView: thin forwards to the repository's plotting scripts.
  auto* render = app.add_subcommand(
      "render",
      "Particle snapshot to PNG: OUTDIR [--time T | --frame N] [--field pressure|velocity|kind] "
      "[--window x0,x1,z0,z1] -o FILE.png (scripts/render.py)");
  render->prefix_command();
  auto* plot = app.add_subcommand(
      "plot", "PNG plots of every time series of a run: OUTDIR -o DIR (scripts/plot.py)");
  plot->prefix_command();
  check->add_option("case", case_file, "Case file (YAML)")->required();
  check->add_option("--set", overrides, "Override a case key: key.path=value (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitInput;
  }

  if (*render || *plot) {
    // Replace this process by the script, so that its output, errors and exit code are the
    // command's own.
    const std::string script =
        std::string(HYWAVE_SCRIPTS_DIR) + (*render ? "/render.py" : "/plot.py");
    std::vector<std::string> args{"/usr/bin/python3", script};
    for (const std::string& a : (*render ? render : plot)->remaining()) args.push_back(a);
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(cargs[0], cargs.data());
    std::cerr << "hywave: cannot start /usr/bin/python3 " << script << " (install python3-matplotlib: make deps)\n";
    return kExitIo;
  }

  try {
    if (end_time >= 0.0) overrides.push_back(fmt::format("time.end={}", end_time));
    if (threads > 0) overrides.push_back(fmt::format("threads={}", threads));
    const hywave::Case c = hywave::load_case(case_file, overrides);
    if (c.threads > 0) omp_set_num_threads(c.threads);

    if (*check) {
      const auto e = hywave::estimate_case(c);
      std::cout << hywave::resolved_case_yaml(c) << "\n";
      fmt::print("# particles: {} fluid, {} wall, {} dummy, {} total\n", e.fluid, e.wall,
                 e.dummy, e.fluid + e.wall + e.dummy);
      fmt::print("# n0 = {:.6g} (re = {} m), n0_laplacian = {:.6g}, lambda = {:.6g} m^2 (re = {} m)\n",
                 e.ref.n0, e.ref.re_n, e.ref.n0_lap, e.ref.lambda, e.ref.re_lap);
      fmt::print("# time step: {}; first step {:.3g} s, about {:.0f} steps\n",
                 c.time.dt > 0 ? "fixed" : "adaptive (CFL)", e.first_dt, e.estimated_steps);
      fmt::print("# estimated wall time: {} on {} thread(s)\n", human_seconds(e.estimated_seconds),
                 omp_get_max_threads());
      const hywave::OutputSizeEstimate& o = e.output;
      fmt::print("# output: {:.0f} frames of about {} ({}{}) = {}, CSV {}, checkpoint {}, total about {}\n",
                 o.frames, human_bytes(o.frame_bytes), c.output.compression == "zlib" ? "zlib, " : "",
                 c.output.fields.empty() ? "positions only"
                                         : fmt::format("{} fields", c.output.fields.size()),
                 human_bytes(o.vtu_bytes), human_bytes(o.csv_bytes),
                 human_bytes(o.checkpoint_bytes), human_bytes(o.total_bytes()));
      for (const hywave::BodySpec& b : c.bodies) print_body_statics(c, b);
      for (const std::string& w : hywave::case_warnings(c)) fmt::print("# warning: {}\n", w);
      return 0;
    }

    hywave::RunOptions opt;
    opt.outdir = outdir.empty() ? std::filesystem::path("out") / c.name
                                : std::filesystem::path(outdir);
    ProgressDisplay progress;
    opt.on_progress = [&](const hywave::Progress& p) { progress(p); };
    opt.force = force;
    opt.restart = restart;
    // Ctrl-C / SIGTERM: the step in progress finishes, the outputs and summary are written whole.
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    opt.stop_requested = [] { return g_stop_signal != 0; };
    for (const std::string& w : hywave::case_warnings(c)) std::cerr << "hywave: warning: " << w << "\n";
    const auto result = hywave::run_case(c, opt);
    progress.finish();
    for (const std::string& w : result.warnings) std::cerr << "hywave: warning: " << w << "\n";
    if (result.interrupted) {
      std::cerr << "hywave: " << result.message << "; resume with: " << resume_command(argc, argv)
                << "\n";
      return kExitInterrupted;
    }
    if (!result.completed) {
      std::cerr << "hywave: run failed: " << result.message << "\n"
                << "hywave: partial results and summary in " << opt.outdir.string() << "\n";
      return kExitSimulation;
    }
    std::cout << "hywave: " << result.message << "; output in " << opt.outdir.string() << "\n";
    return 0;
  } catch (const hywave::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitInput;
  } catch (const hywave::IoError& e) {
    std::cerr << "hywave: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "hywave: internal error: " << e.what() << "\n";
    return 1;
  }
}
