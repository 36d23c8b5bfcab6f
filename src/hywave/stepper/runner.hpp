// A whole run: the time loop around MpsSimulation, with output frames, probes, a progress
// callback and a summary that is written whatever happens.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/stepper/mps_simulation.hpp"
#include "hywave/stepper/output_size.hpp"

namespace hywave {

struct Progress {
  double time = 0.0;      ///< simulated time reached [s]
  double end_time = 0.0;  ///< [s]
  long steps = 0;
  std::size_t particles = 0;
  int ppe_iterations = 0;       ///< of the last step
  double seconds_per_step = 0;  ///< wall time, running mean over the run [s]
  double eta_seconds = 0;       ///< estimated wall time left [s]
  bool output_frame = false;    ///< true when this step wrote a frame
};

struct RunOptions {
  std::filesystem::path outdir = "out";
  std::function<void(const Progress&)> on_progress;  ///< called after every step
  /// Polled after every step; true stops the run cleanly (summary status "interrupted").
  std::function<bool()> stop_requested;
  /// Write into an output folder that holds another case's results (or other files).
  bool force = false;
  /// Continue the run in `outdir` from its checkpoint (kCheckpointFile) instead of starting it:
  /// the case must be the one the checkpoint was written by (time.end, threads and
  /// time.checkpoint_interval may differ; end later than the checkpoint), else InputError.
  /// The folder is then this case's own, so `force` plays no part.
  bool restart = false;
};

/// The checkpoint in an output folder: the latest state of the run, replaced atomically at
/// t = 0, every time.checkpoint_interval, when the run is stopped and when it ends.
inline constexpr const char* kCheckpointFile = "checkpoint.bin";

/// The case as a checkpoint records it, to tell whether a restart continues the same run: the
/// resolved case with time.end, threads and time.checkpoint_interval blanked out.
std::string checkpoint_case_text(const Case& c);

/// Columns of bodies.csv (after t) and one row of it for body b of `sim`. The runner writes them;
/// `hywave check` sizes them.
std::vector<std::string> bodies_csv_columns();
std::array<double, 12> bodies_csv_row(const MpsSimulation& sim, std::size_t b, double spacing);

/// Columns of interface.csv (after t) and one row of it for node n of the lower region.
std::vector<std::string> interface_csv_columns();
std::array<double, 4> interface_csv_row(const coupling::HybridInterface& in, std::size_t n);

struct RunResult {
  bool completed = false;
  std::string message;
  std::filesystem::path summary_file;
  bool interrupted = false;  ///< stopped by stop_requested
  /// What went wrong short of a failure (lost particles, unconverged pressure solves), in words.
  std::vector<std::string> warnings;
};

/// Refuses (InputError) an output folder that is not empty and does not hold an earlier run of
/// the same case (its case.yaml names another case, or it has none), unless `force`.
void check_output_folder(const Case& c, const std::filesystem::path& outdir, bool force);

/// Validated case in, results on disk. The simulation is built before anything is written, so
/// geometry errors (InputError) leave the output folder untouched; a simulation that fails
/// (SimulationError) still writes summary.json with status "failed" and returns completed=false.
/// A run continued with options.restart writes the same bytes into every output (CSV, frames,
/// collection, JSON but for the wall-clock timings of summary.json) as the uninterrupted run,
/// at the same thread count: the checkpoint holds all state that outlives a step.
RunResult run_case(const Case& c, const RunOptions& options);

/// The step to take with `left` seconds to the end time and `dt` the step the stability limits
/// allow: dt until at most 20 steps remain, then the remainder in equal steps (the
/// fewest of at most dt), so that the run closes on its end time without a sliver of a step and
/// no step is more than 5 % shorter than the one before it; dt itself when the end time is a
/// multiple of it. A projection method's pressure depends on the step: its velocity term scales
/// as 1/dt and the mixed source's number-density term as 1/dt^2, so a short last step shows in
/// the final frame (a last step of 1e-5 s put 181 kPa into the final frame of a 10 s channel run
/// whose dt_max did not divide its end time; a last step of 0.58 ms after steps of 1.5 ms put
/// 2.3 kPa into the last frame of a pure-MPS channel at l0 = 0.005 m, against 40 Pa before).
double closing_step(double dt, double left);

/// Warnings about a case that do not stop it (hywave check prints them, run_case puts them into
/// summary.json's "warnings"): body edges on lattice rows, waves steeper than breaking or
/// resolved by too few particles (wavemakers/wave_checks.hpp).
std::vector<std::string> case_warnings(const Case& c);

/// Summary of what `hywave check` prints: particle counts, reference values, first time step and
/// a cost estimate.
struct CaseEstimate {
  std::size_t fluid = 0, wall = 0, dummy = 0;
  mps::ReferenceValues ref;
  double first_dt = 0.0;  ///< [s]
  double estimated_steps = 0.0;
  double estimated_seconds = 0.0;  ///< wall time from a few timed steps, times the steps [s]
  OutputSizeEstimate output;       ///< what the run will write (stepper/output_size.hpp)
};
CaseEstimate estimate_case(const Case& c);

}  // namespace hywave
