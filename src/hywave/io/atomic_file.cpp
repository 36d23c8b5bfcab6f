// Atomic whole-file replacement with POSIX calls, and the CSV time-series writer built on it.
#include "hywave/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include "hywave/errors.hpp"
#include "hywave/io/checksum.hpp"

namespace hywave::io {
namespace {

[[noreturn]] void throw_io(const std::filesystem::path& p, std::string_view what, int err) {
  throw IoError(fmt::format("{}: {}: {}", p.string(), what, std::generic_category().message(err)));
}

// An open descriptor, closed on destruction; a temporary file at `path` is unlinked then too
// unless released (an empty path: nothing to unlink).
class OpenFile {
 public:
  OpenFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  // Close now, reporting the error (NFS and others report deferred write errors here).
  int close() {
    int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void release() { path_.clear(); }

 private:
  int fd_;
  std::string path_;
};

std::atomic<unsigned> temp_counter{0};

OpenFile create_temp(const std::filesystem::path& p) {
  const std::string base = p.string() + fmt::format(".tmp.{}.", static_cast<long>(::getpid()));
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = base + std::to_string(temp_counter.fetch_add(1));
    int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return OpenFile(fd, std::move(name));
    if (errno != EEXIST) throw_io(p, "cannot create temporary file", errno);
  }
  throw_io(p, "cannot create temporary file", EEXIST);
}

void write_all(int fd, std::string_view data, const std::filesystem::path& p) {
  const char* ptr = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    ssize_t n = ::write(fd, ptr, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_io(p, "write failed", errno);
    }
    ptr += n;
    left -= static_cast<std::size_t>(n);
  }
}

void fsync_directory(const std::filesystem::path& p) {
  std::filesystem::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_io(p, "cannot open directory for fsync", errno);
  int rc = ::fsync(fd);
  int err = errno;
  ::close(fd);
  // Some file systems cannot fsync a directory; the rename is then as durable as they allow.
  if (rc != 0 && err != EINVAL && err != ENOTSUP) throw_io(p, "fsync of directory failed", err);
}

void append_csv_field(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

void write_file_atomic(const std::filesystem::path& p, std::string_view data) {
  OpenFile tmp = create_temp(p);
  write_all(tmp.fd(), data, p);
  if (::fsync(tmp.fd()) != 0) throw_io(p, "fsync failed", errno);
  if (tmp.close() != 0) throw_io(p, "close failed", errno);
  if (::rename(tmp.path().c_str(), p.c_str()) != 0) throw_io(p, "rename failed", errno);
  tmp.release();
  fsync_directory(p);
}

std::size_t remove_stale_temp_files(const std::filesystem::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    // "<name>.tmp.<pid>.<n>": the last two dot-separated fields are numbers.
    const auto dot_n = name.rfind('.');
    if (dot_n == std::string::npos || dot_n == 0) continue;
    const auto dot_pid = name.rfind('.', dot_n - 1);
    if (dot_pid == std::string::npos || dot_pid < 4 || name.compare(dot_pid - 4, 4, ".tmp") != 0)
      continue;
    const std::string pid_text = name.substr(dot_pid + 1, dot_n - dot_pid - 1);
    const std::string n_text = name.substr(dot_n + 1);
    auto digits = [](const std::string& s) {
      return !s.empty() && s.size() < 12 &&
             std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!digits(pid_text) || !digits(n_text)) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    // A live process (this one, or another run writing here) may still rename it.
    if (pid == static_cast<long>(::getpid()) || ::kill(static_cast<pid_t>(pid), 0) == 0 ||
        errno != ESRCH)
      continue;
    std::error_code rm;
    if (std::filesystem::remove(e.path(), rm)) ++removed;
  }
  return removed;
}

std::string CsvWriter::header_text(const std::vector<std::string>& columns) {
  std::string out = "t";
  for (const std::string& c : columns) {
    out += ',';
    append_csv_field(out, c);
  }
  out += '\n';
  return out;
}

std::string CsvWriter::row_text(double t, std::span<const double> values) {
  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{}", t);
  for (double v : values) fmt::format_to(it, ",{}", v);
  out += '\n';
  return out;
}

CsvWriter::CsvWriter(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)), pending_(header_text(columns_)) {
  size_ = pending_.size();
  hash_ = fnv1a64(pending_);
}

void CsvWriter::add_row(double t, std::span<const double> values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("{}: row has {} values, the file has {} columns",
                                            path_.string(), values.size(), columns_.size()));
  }
  const std::string row = row_text(t, values);
  pending_ += row;
  size_ += row.size();
  hash_ = fnv1a64(row, hash_);
  ++rows_;
}

void CsvWriter::resume(std::string text) {
  const std::string header = header_text(columns_);
  if (text.size() < header.size() || text.compare(0, header.size(), header) != 0 ||
      text.back() != '\n')
    throw std::invalid_argument(fmt::format(
        "{}: the text to resume from does not start with the header '{}' or ends mid-line",
        path_.string(), header.substr(0, header.size() - 1)));
  rows_ = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
  size_ = text.size();
  hash_ = fnv1a64(text);
  pending_ = std::move(text);
  on_disk_ = false;
}

void CsvWriter::flush() {
  if (!on_disk_) {
    write_file_atomic(path_, pending_);
    on_disk_ = true;
  } else if (!pending_.empty()) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw_io(path_, "cannot open for appending", errno);
    OpenFile file(fd, "");
    write_all(file.fd(), pending_, path_);
    if (::fdatasync(file.fd()) != 0) throw_io(path_, "fdatasync failed", errno);
    if (file.close() != 0) throw_io(path_, "close failed", errno);
  }
  pending_.clear();
  if (pending_.capacity() > (std::size_t{1} << 20)) pending_.shrink_to_fit();  // a resumed text
}

}  // namespace hywave::io
