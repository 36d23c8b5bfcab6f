// How much a run will write, predicted by `hywave check` from the simulation a few steps in:
// the particle frames are encoded exactly as the run encodes them (fields and compression of
// the case's `output` section), the CSV rows are formatted from the probes, bodies and
// interface of that state, and each is multiplied by the number of frames or samples the
// runner's output schedule gives (one at t = 0, one per interval, one at the end).
#pragma once
#include <cstddef>

#include "hywave/io/case.hpp"

namespace hywave {

class MpsSimulation;

struct OutputSizeEstimate {
  double frames = 0;         ///< particle frames (VTU files)
  double frame_bytes = 0;    ///< bytes of each frame after the first [B]
  double probe_samples = 0;  ///< rows of probes.csv (and per body of bodies.csv)
  double vtu_bytes = 0;      ///< frames/ and particles.pvd [B]
  double csv_bytes = 0;      ///< probes.csv, bodies.csv, interface.csv [B]
  double other_bytes = 0;    ///< case.yaml, probes.json, bodies.json, summary.json [B]
  double checkpoint_bytes = 0;  ///< checkpoint.bin (only the latest is kept) [B]
  double total_bytes() const { return vtu_bytes + csv_bytes + other_bytes + checkpoint_bytes; }
};

/// Frames (or samples) the runner writes for output times every `interval` up to `end`: one at
/// t = 0, one per interval, the last at the end whether or not it falls on an interval.
double scheduled_outputs(double end, double interval);

/// The prediction for case `c` from `sim`, its simulation some steps into the run, and the
/// size of the frame at t = 0 [B].
OutputSizeEstimate predict_output_size(const Case& c, const MpsSimulation& sim,
                                       double first_frame_bytes);

}  // namespace hywave
