// Crash-safe file output: whole-file atomic replacement (write temp, fsync, rename, fsync dir)
// and a CSV time-series writer that rewrites its file atomically at each flush, so that a run
// killed at any moment leaves either the previous or the new complete file, never a torn one.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hywave::io {

/// Replace the contents of `p` with `data` atomically: the data go to a new temporary file in
/// the same directory ("<p>.tmp.<pid>.<n>"), which is fsync'ed and renamed over `p`; then the
/// directory is fsync'ed so that the rename itself is durable. Readers see either the old or
/// the new file. On any failure the temporary file is removed and IoError is thrown naming the
/// path and the system's reason. A symbolic link at `p` is replaced, not followed.
void write_file_atomic(const std::filesystem::path& p, std::string_view data);

/// Removes from `dir` (not its subfolders) the temporary files "<name>.tmp.<pid>.<n>" that
/// write_file_atomic leaves behind when its process is killed between creating and renaming
/// one, where process <pid> no longer runs. Returns how many were removed. Never throws for a
/// file it cannot remove (a later run tries again).
std::size_t remove_stale_temp_files(const std::filesystem::path& dir);

/// A CSV time series ("t,<name>,...") written in rows. Numbers are printed in the shortest form
/// that reads back to the same double. Column names containing ',', '"', CR or LF are quoted as
/// in RFC 4180.
///
/// The first flush() creates the file whole with write_file_atomic; later ones append the rows
/// added since, in one write followed by fdatasync, so a long run's cost of output grows with
/// its rows, not with their square (rewriting the whole file at every frame made it quadratic).
/// What was flushed is never rewritten. A process killed during an append can leave the last
/// row partly written (the kernel may stop a write between pages); everything before it stays
/// intact, and a restart from a checkpoint cuts the file back to the checkpoint's length.
class CsvWriter {
 public:
  /// Nothing is written until the first flush().
  CsvWriter(std::filesystem::path path, std::vector<std::string> columns);

  /// Append one row. Throws std::invalid_argument when values.size() != columns().size().
  void add_row(double t, std::span<const double> values);

  /// Continue a file of which `text` is its first bytes as an earlier run wrote them (a restart
  /// from a checkpoint): its rows are kept and new rows follow them; the next flush() replaces
  /// the file with `text` and those rows, so whatever followed `text` on disk goes. Throws
  /// std::invalid_argument when `text` does not begin with this writer's header line or does
  /// not end a line.
  void resume(std::string text);

  /// Put the rows added since the last flush on disk. Throws IoError.
  void flush();

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  /// Bytes of the file's text so far (written or not) and its fnv1a64 (io/checksum.hpp).
  std::size_t size() const { return size_; }
  std::uint64_t hash() const { return hash_; }

  /// The header line "t,<columns>\n" and one row as add_row formats them.
  static std::string header_text(const std::vector<std::string>& columns);
  static std::string row_text(double t, std::span<const double> values);

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::string pending_;      // text not on disk yet (all of it before the first flush)
  bool on_disk_ = false;     // the file holds everything but pending_
  std::size_t size_ = 0;
  std::uint64_t hash_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace hywave::io
