#include "hywave/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "hywave/errors.hpp"
#include "hywave/io/atomic_file.hpp"

namespace hywave::io {

// The stream is the host's memory image of each value; on the little-endian hosts hywave runs
// on (x86-64, arm64) that is the documented format.
static_assert(std::endian::native == std::endian::little,
              "checkpoints are stored little endian; this host is not");

namespace {
constexpr char kMagic[8] = {'H', 'Y', 'W', 'C', 'K', 'P', 'T', '\0'};
constexpr std::size_t kHeaderSize = kCheckpointHeaderSize;

template <class T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}
template <class T>
void append_array(CheckpointWriter& w, std::string& out, std::span<const T> v) {
  w.u64(v.size());
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
}  // namespace

void CheckpointWriter::u8(std::uint8_t v) { data_.push_back(static_cast<char>(v)); }
void CheckpointWriter::i32(std::int32_t v) { append(data_, v); }
void CheckpointWriter::i64(std::int64_t v) { append(data_, v); }
void CheckpointWriter::u64(std::uint64_t v) { append(data_, v); }
void CheckpointWriter::f64(double v) { append(data_, v); }
void CheckpointWriter::string(std::string_view s) {
  u64(s.size());
  data_.append(s);
}
void CheckpointWriter::f64s(std::span<const double> v) { append_array(*this, data_, v); }
void CheckpointWriter::vec2s(std::span<const Vec2> v) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double));
  append_array(*this, data_, v);
}
void CheckpointWriter::i32s(std::span<const std::int32_t> v) { append_array(*this, data_, v); }
void CheckpointWriter::i64s(std::span<const std::int64_t> v) { append_array(*this, data_, v); }
void CheckpointWriter::u8s(std::span<const std::uint8_t> v) { append_array(*this, data_, v); }
void CheckpointWriter::bytes(const void* data, std::size_t size) {
  u64(size);
  data_.append(static_cast<const char*>(data), size);
}

CheckpointReader::CheckpointReader(std::string data, std::size_t start, std::string label)
    : data_(std::move(data)), label_(std::move(label)), pos_(start) {}

void CheckpointReader::fail(const std::string& what) const {
  throw InputError(label_, 0, "", what);
}

const char* CheckpointReader::take(std::size_t n) {
  if (n > data_.size() - pos_)
    fail(fmt::format("checkpoint ends early (reading {} bytes at offset {} of {})", n, pos_,
                     data_.size()));
  const char* p = data_.data() + pos_;
  pos_ += n;
  return p;
}

std::uint64_t CheckpointReader::length(std::size_t element_size) {
  const std::uint64_t n = u64();
  if (n > (data_.size() - pos_) / element_size)
    fail(fmt::format("checkpoint ends early (an array of {} elements at offset {} of {})", n, pos_,
                     data_.size()));
  return n;
}

namespace {
template <class T>
T read_value(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
std::vector<T> read_array(const char* p, std::uint64_t n) {
  std::vector<T> v(n);
  if (n) std::memcpy(v.data(), p, n * sizeof(T));
  return v;
}
}  // namespace

std::uint8_t CheckpointReader::u8() { return read_value<std::uint8_t>(take(1)); }
std::int32_t CheckpointReader::i32() { return read_value<std::int32_t>(take(4)); }
std::int64_t CheckpointReader::i64() { return read_value<std::int64_t>(take(8)); }
std::uint64_t CheckpointReader::u64() { return read_value<std::uint64_t>(take(8)); }
double CheckpointReader::f64() { return read_value<double>(take(8)); }
std::string CheckpointReader::string() {
  const std::uint64_t n = length(1);
  return std::string(take(n), n);
}
std::vector<double> CheckpointReader::f64s() {
  const std::uint64_t n = length(sizeof(double));
  return read_array<double>(take(n * sizeof(double)), n);
}
std::vector<Vec2> CheckpointReader::vec2s() {
  const std::uint64_t n = length(sizeof(Vec2));
  return read_array<Vec2>(take(n * sizeof(Vec2)), n);
}
std::vector<std::int32_t> CheckpointReader::i32s() {
  const std::uint64_t n = length(4);
  return read_array<std::int32_t>(take(n * 4), n);
}
std::vector<std::int64_t> CheckpointReader::i64s() {
  const std::uint64_t n = length(8);
  return read_array<std::int64_t>(take(n * 8), n);
}
std::vector<std::uint8_t> CheckpointReader::u8s() {
  const std::uint64_t n = length(1);
  return read_array<std::uint8_t>(take(n), n);
}
void CheckpointReader::bytes(void* data, std::size_t size) {
  const std::uint64_t n = length(1);
  if (n != size)
    fail(fmt::format("checkpoint holds a record of {} bytes where {} were expected", n, size));
  if (size) std::memcpy(data, take(size), size);
}

void CheckpointReader::expect_section(std::string_view name) {
  const std::size_t at = pos_;
  const std::string got = string();
  if (got != name)
    fail(fmt::format("checkpoint is not in step: expected section '{}' at offset {}, found '{}'",
                     name, at, got.substr(0, 40)));
}

void CheckpointReader::expect_end() const {
  if (pos_ != data_.size())
    fail(fmt::format("checkpoint has {} bytes left over after its last section",
                     data_.size() - pos_));
}

void write_checkpoint_file(const std::filesystem::path& p, CheckpointWriter& w) {
  const std::string_view payload = w.data();
  std::string header;
  header.append(kMagic, sizeof kMagic);
  append(header, kCheckpointVersion);
  append(header, static_cast<std::uint64_t>(payload.size()));
  append(header, fnv1a64(payload));
  w.data_.replace(0, kHeaderSize, header);
  write_file_atomic(p, w.data_);
}

CheckpointReader read_checkpoint_file(const std::filesystem::path& p) {
  const std::string label = p.string();
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(label, 0, "", "no checkpoint to restart from (cannot open the file)");
  std::string data(static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0)), '\0');
  in.seekg(0);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in) throw InputError(label, 0, "", "the checkpoint cannot be read");
  auto bad = [&](const std::string& what) {
    throw InputError(label, 0, "", what + "; it cannot be restarted from");
  };
  if (data.size() < kHeaderSize || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    bad("not a hywave checkpoint (its header is missing or wrong)");
  const auto version = read_value<std::uint32_t>(data.data() + 8);
  if (version != kCheckpointVersion)
    bad(fmt::format("checkpoint of format version {}, this hywave reads version {}", version,
                    kCheckpointVersion));
  const auto size = read_value<std::uint64_t>(data.data() + 12);
  const auto hash = read_value<std::uint64_t>(data.data() + 20);
  if (size != data.size() - kHeaderSize)
    bad(
        fmt::format("checkpoint is truncated or damaged ({} bytes of payload where the header "
                    "says {})",
                    data.size() - kHeaderSize, size));
  if (fnv1a64(std::string_view(data).substr(kHeaderSize)) != hash)
    bad("checkpoint is damaged (its checksum does not match)");
  return CheckpointReader(std::move(data), kHeaderSize, label);
}

}  // namespace hywave::io
