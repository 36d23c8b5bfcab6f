// Crash-safe file output: whole-file atomic replacement (write temp, fsync, rename, fsync dir)
// and a CSV time-series writer that rewrites its file atomically at each flush, so that a run
// killed at any moment leaves either the previous or the new complete file, never a torn one.
#pragma once
#include <cstddef>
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

/// A CSV time series ("t,<name>,...") kept in memory and written whole with write_file_atomic on
/// each flush(). Numbers are printed in the shortest form that reads back to the same double.
/// Column names containing ',', '"', CR or LF are quoted as in RFC 4180.
class CsvWriter {
 public:
  /// Nothing is written until the first flush().
  CsvWriter(std::filesystem::path path, std::vector<std::string> columns);

  /// Append one row. Throws std::invalid_argument when values.size() != columns().size().
  void add_row(double t, std::span<const double> values);

  /// Continue a file of which `text` is what text() held at an earlier point (a restart from a
  /// checkpoint): its rows are kept and new rows follow them. Throws std::invalid_argument when
  /// `text` does not begin with this writer's header line or does not end a line.
  void resume(std::string text);

  /// Rewrite the file with every row so far (atomically). Throws IoError.
  void flush() const;

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  /// The file's full text as the next flush() will write it.
  const std::string& text() const { return buffer_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::string buffer_;
  std::size_t rows_ = 0;
};

}  // namespace hywave::io
