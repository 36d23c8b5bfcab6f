// Binary checkpoints: a small writer and reader of plain values, and the file around them.
//
// A module that keeps state from one time step to the next gives itself a save_state(writer) /
// load_state(reader) pair written with these two classes; the stepper calls them in a fixed
// order, so the stream needs no field names. Sections (begin/expect) put a tag into the stream
// at each module's start, so a reader that drifts out of step fails with the module's name
// instead of loading garbage.
//
// The file (write_checkpoint_file, written atomically with write_file_atomic):
//   8 bytes  magic "HYWCKPT\0"
//   u32      format version (kCheckpointVersion)
//   u64      payload length [bytes]
//   u64      FNV-1a 64 hash of the payload
//   payload  the writer's bytes
// Numbers are stored little endian, doubles as their IEEE 754 bits, so a value reads back to the
// very same double.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hywave/geometry/vec2.hpp"
#include "hywave/io/checksum.hpp"

namespace hywave::io {

/// Bumped whenever what a checkpoint holds changes; a file of another version is refused.
/// 2: the run section records the hywave version that wrote it.
inline constexpr std::uint32_t kCheckpointVersion = 3;


/// Bytes of the file header in front of the payload.
inline constexpr std::size_t kCheckpointHeaderSize = 8 + 4 + 8 + 8;

class CheckpointWriter;
/// Header + payload to `p`, atomically (the header is filled in in front of the writer's
/// payload, so a checkpoint of many particles is not copied). Throws IoError.
void write_checkpoint_file(const std::filesystem::path& p, CheckpointWriter& w);

class CheckpointWriter {
 public:
  CheckpointWriter() : data_(kCheckpointHeaderSize, '\0') {}
  void u8(std::uint8_t v);
  void i32(std::int32_t v);
  void i64(std::int64_t v);
  void u64(std::uint64_t v);
  void f64(double v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void vec2(Vec2 v) {
    f64(v.x);
    f64(v.z);
  }
  void string(std::string_view s);
  /// Arrays: their length, then the elements.
  void f64s(std::span<const double> v);
  void vec2s(std::span<const Vec2> v);
  void i32s(std::span<const std::int32_t> v);
  void i64s(std::span<const std::int64_t> v);
  void u8s(std::span<const std::uint8_t> v);
  /// Raw bytes of a trivially copyable array (length first): enums and small structs.
  void bytes(const void* data, std::size_t size);
  /// A tag that the reader checks with expect_section.
  void begin_section(std::string_view name) { string(name); }

  /// The payload written so far.
  std::string_view data() const { return std::string_view(data_).substr(kCheckpointHeaderSize); }

 private:
  friend void write_checkpoint_file(const std::filesystem::path& p, CheckpointWriter& w);
  std::string data_;  ///< room for the header, then the payload
};

/// Reads what a CheckpointWriter wrote, in the same order. Every read past the end, or of an
/// array longer than what is left, throws InputError naming the file (`label`).
class CheckpointReader {
 public:
  /// Reads a copy of `payload`.
  CheckpointReader(std::string_view payload, std::string label)
      : CheckpointReader(std::string(payload), 0, std::move(label)) {}

  std::uint8_t u8();
  std::int32_t i32();
  std::int64_t i64();
  std::uint64_t u64();
  double f64();
  bool boolean() { return u8() != 0; }
  Vec2 vec2() {
    const double x = f64();
    return {x, f64()};
  }
  std::string string();
  std::vector<double> f64s();
  std::vector<Vec2> vec2s();
  std::vector<std::int32_t> i32s();
  std::vector<std::int64_t> i64s();
  std::vector<std::uint8_t> u8s();
  void bytes(void* data, std::size_t size);  ///< the length stored must equal size
  /// Reads a section tag; throws InputError unless it is `name`.
  void expect_section(std::string_view name);
  /// Throws InputError unless every byte has been read.
  void expect_end() const;

  /// Throws InputError "<label>: <what>" (a checkpoint that cannot be used).
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& label() const { return label_; }

 private:
  friend CheckpointReader read_checkpoint_file(const std::filesystem::path& p);
  /// The payload is data[start:].
  CheckpointReader(std::string data, std::size_t start, std::string label);
  const char* take(std::size_t n);
  std::uint64_t length(std::size_t element_size);
  std::string data_;
  std::string label_;
  std::size_t pos_ = 0;
};

/// Reads and checks `p`: missing file, wrong magic, another format version, a length or hash
/// that does not match the payload all throw InputError naming the file and what is wrong.
CheckpointReader read_checkpoint_file(const std::filesystem::path& p);

}  // namespace hywave::io
