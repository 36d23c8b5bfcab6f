// ParaView output of the particles: one VTK XML UnstructuredGrid (.vtu) per frame, with the
// arrays in a binary appended section (raw or zlib-compressed), and a .pvd collection that
// lists the frames in time. The tank's (x, z) plane is written as the VTU's (x, y) plane, so ParaView's default 2D view
// shows the tank upright.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::io {

/// Names of the point-data arrays a frame can hold, in the order they are written.
const std::vector<std::string>& vtu_field_names();

struct VtuOptions {
  /// Point-data arrays to write (names from vtu_field_names()); Points, cells and TIME always.
  std::vector<std::string> fields = vtu_field_names();
  /// zlib-compress each array (VTK's vtkZLibDataCompressor; ParaView reads it as is).
  bool compress = false;
  int compression_level = 1;  ///< zlib level, 1 (fastest) to 9 (smallest)
};

/// The options a case's `output` section selects.
VtuOptions vtu_options(const OutputSpec& output);

/// The .vtu file's contents for `s` at `time`. Points (x, z, 0) as Float64; one VTK_VERTEX cell
/// per particle; point data (those of options.fields) velocity (u, w, 0), pressure, kind
/// (UInt8), number_density, free_surface (UInt8), id (Int64), group (Int32: -1 fixed walls, 0 the
/// MPS/BEM interface, 1 the wave maker, 2 + b body b of the case; geometry/lattice.hpp); field
/// data TIME. Appended data, raw or zlib-compressed, UInt64 block headers, little endian. Throws
/// std::invalid_argument when the arrays of `s` differ in size or a field name is unknown.
std::string vtu_contents(const ParticleSet& s, double time, const VtuOptions& options = {});

/// Write vtu_contents(s, time, options) to `p` with write_file_atomic. Throws IoError.
void write_vtu(const std::filesystem::path& p, const ParticleSet& s, double time,
               const VtuOptions& options = {});

/// A ParaView collection (.pvd) of frames, rewritten atomically each time a frame is added.
class PvdWriter {
 public:
  struct Frame {
    double time;
    std::string file;  ///< relative to the collection's directory, '/' separated
  };

  /// Nothing is written until the first add_frame().
  explicit PvdWriter(std::filesystem::path path);

  /// Record that `vtu_file` (a path as given to write_vtu, absolute or relative to the current
  /// directory) holds the frame at `time`, and rewrite the collection. Throws IoError.
  void add_frame(double time, const std::filesystem::path& vtu_file);

  /// Start again from `frames` (those of an earlier point of the run: a restart from a
  /// checkpoint) and rewrite the collection. Throws IoError.
  void resume(std::vector<Frame> frames);

  /// The collection's text as it is written.
  std::string contents() const;

  const std::filesystem::path& path() const { return path_; }
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path dir_;  ///< absolute, normalised directory of path_
  std::vector<Frame> frames_;
};

}  // namespace hywave::io
