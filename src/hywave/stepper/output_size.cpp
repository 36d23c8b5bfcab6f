// The output-size prediction of stepper/output_size.hpp. Its formats are the writers' own (the
// VTU of io/vtu_writer, the CSV rows of io::CsvWriter), so only the count of frames and rows
// and the change of the data over the run (compressibility, digits) are estimated.
#include "hywave/stepper/output_size.hpp"

#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hywave/io/atomic_file.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/io/vtu_writer.hpp"
#include "hywave/probes/probes.hpp"
#include "hywave/stepper/mps_simulation.hpp"
#include "hywave/stepper/runner.hpp"

namespace hywave {

namespace {

/// Bytes of one row of a CSV with these values at time t, as io::CsvWriter formats it.
double row_bytes(double t, std::span<const double> values) {
  return static_cast<double>(io::CsvWriter::row_text(t, values).size());
}

/// Bytes of the CSV header for these column names.
double header_bytes(const std::vector<std::string>& columns) {
  return static_cast<double>(io::CsvWriter::header_text(columns).size());
}

}  // namespace

double scheduled_outputs(double end, double interval) {
  // Frame k at the first step reaching k * interval (within 1e-9 end, the runner's tolerance),
  // plus the last step when it does not land on one.
  const double eps = 1e-9 * std::max(1.0, end);
  return 1.0 + std::ceil((end - eps) / interval);
}

OutputSizeEstimate predict_output_size(const Case& c, const MpsSimulation& sim,
                                       double first_frame_bytes) {
  OutputSizeEstimate e;
  e.frames = scheduled_outputs(c.time.end, c.time.output_interval);
  e.probe_samples = scheduled_outputs(c.time.end, c.time.probe_interval);
  const double t = sim.time();

  e.frame_bytes =
      static_cast<double>(io::vtu_contents(sim.particles(), t, io::vtu_options(c.output)).size());
  // particles.pvd: one DataSet line per frame.
  const double pvd_line = 70.0 + std::to_string(t).size();
  e.vtu_bytes = first_frame_bytes + (e.frames - 1.0) * e.frame_bytes + e.frames * pvd_line + 100.0;

  const probes::ProbeSet probe_set(probes::case_probes(c), sim.reference());
  std::vector<double> values;
  probe_set.sample(sim.particles(), values);
  e.csv_bytes = header_bytes(probe_set.names()) +
                e.probe_samples * row_bytes(t, values);

  if (!sim.bodies().empty()) {
    // A bodies.csv row: the body's index, pose, velocities, loads and deck water; from the
    // state of each body (digits as in the run's rows).
    for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
      const auto row = bodies_csv_row(sim, b, c.spacing);
      e.csv_bytes += e.probe_samples * row_bytes(t, row);
    }
    e.csv_bytes += header_bytes(bodies_csv_columns());
    e.other_bytes += 200.0 * static_cast<double>(sim.bodies().size());  // bodies.json
  }
  if (const auto* in = sim.hybrid_interface()) {
    double per_frame = 0.0;
    for (std::size_t k = 0; k < in->node_x().size(); ++k)
      per_frame += row_bytes(t, interface_csv_row(*in, k));
    e.csv_bytes += header_bytes(interface_csv_columns()) + e.frames * per_frame;
  }
  // case.yaml and probes.json exactly; summary.json is about a kilobyte.
  e.other_bytes += static_cast<double>(resolved_case_yaml(c).size()) +
                   static_cast<double>(probe_set.definitions_json().size()) + 1200.0;
  // checkpoint.bin (the runner's write_checkpoint): the simulation's state exactly as it is
  // serialized now, the case text, the version, the run counters, and per frame and CSV file
  // one entry.
  io::CheckpointWriter w;
  sim.save_state(w);
  e.checkpoint_bytes = static_cast<double>(io::kCheckpointHeaderSize + w.data().size()) +
                       static_cast<double>(checkpoint_case_text(c).size()) +
                       static_cast<double>(std::string_view(HYWAVE_VERSION).size()) + 128.0 +
                       e.frames * (16.0 + 8.0 + 36.0) + 4.0 * 64.0;
  return e;
}

}  // namespace hywave
