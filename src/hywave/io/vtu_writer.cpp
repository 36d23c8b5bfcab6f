// VTK XML UnstructuredGrid and collection writers. The .vtu is built in one buffer: an XML
// header whose array offsets are known in advance, then the raw blocks copied in with memcpy.
#include "hywave/io/vtu_writer.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include "hywave/io/atomic_file.hpp"

namespace hywave::io {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the VTU writer copies memory as is and declares it LittleEndian");
static_assert(sizeof(Kind) == 1);

constexpr std::uint8_t kVtkVertex = 1;

// One appended array: where it goes in the header and how many bytes of data it has.
struct Block {
  std::string_view name;
  std::string_view type;
  int components;
  std::uint64_t bytes;
  std::uint64_t offset = 0;  // from the byte after '_' to the block's UInt64 size header
};

void append_xml_attribute_text(std::string& out, std::string_view s) {
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
}

}  // namespace

std::string vtu_contents(const ParticleSet& s, double time) {
  const std::size_t n = s.size();
  if (s.id.size() != n || s.kind.size() != n || s.velocity.size() != n || s.pressure.size() != n ||
      s.number_density.size() != n || s.surface.size() != n || s.group.size() != n) {
    throw std::invalid_argument("write_vtu: the particle arrays differ in size");
  }
  const std::uint64_t n64 = n;

  // Order here is the order of the blocks in the appended section: field data, point data,
  // points, cells.
  enum {
    kTime,
    kVelocity,
    kPressure,
    kKind,
    kDensity,
    kSurface,
    kId,
    kGroup,
    kPoints,
    kConn,
    kOffsets,
    kTypes,
    kCount
  };
  std::array<Block, kCount> b = {{
      {"TIME", "Float64", 1, 8},
      {"velocity", "Float64", 3, 24 * n64},
      {"pressure", "Float64", 1, 8 * n64},
      {"kind", "UInt8", 1, n64},
      {"number_density", "Float64", 1, 8 * n64},
      {"free_surface", "UInt8", 1, n64},
      {"id", "Int64", 1, 8 * n64},
      {"group", "Int32", 1, 4 * n64},
      {"Points", "Float64", 3, 24 * n64},
      {"connectivity", "Int64", 1, 8 * n64},
      {"offsets", "Int64", 1, 8 * n64},
      {"types", "UInt8", 1, n64},
  }};
  std::uint64_t appended_bytes = 0;
  for (Block& blk : b) {
    blk.offset = appended_bytes;
    appended_bytes += sizeof(std::uint64_t) + blk.bytes;
  }

  std::string out;
  out.reserve(2048 + appended_bytes);
  auto it = std::back_inserter(out);
  auto array_tag = [&](const Block& blk, std::string_view indent) {
    fmt::format_to(it, "{}<DataArray type=\"{}\" Name=\"{}\"", indent, blk.type, blk.name);
    if (blk.components != 1) fmt::format_to(it, " NumberOfComponents=\"{}\"", blk.components);
    if (blk.name == "TIME") out += " NumberOfTuples=\"1\"";
    fmt::format_to(it, " format=\"appended\" offset=\"{}\"/>\n", blk.offset);
  };

  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\""
      " header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <FieldData>\n";
  array_tag(b[kTime], "      ");
  out += "    </FieldData>\n";
  fmt::format_to(it, "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  out += "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  for (int k = kVelocity; k <= kGroup; ++k) array_tag(b[k], "        ");
  out += "      </PointData>\n      <Points>\n";
  array_tag(b[kPoints], "        ");
  out += "      </Points>\n      <Cells>\n";
  for (int k = kConn; k <= kTypes; ++k) array_tag(b[k], "        ");
  out +=
      "      </Cells>\n"
      "    </Piece>\n"
      "  </UnstructuredGrid>\n"
      "  <AppendedData encoding=\"raw\">\n"
      "_";

  // Binary section: each block is its UInt64 byte count followed by the data.
  const std::size_t base = out.size();
  out.resize(base + appended_bytes);
  char* const data = out.data() + base;
  auto header = [&](int k) {
    std::memcpy(data + b[k].offset, &b[k].bytes, sizeof(std::uint64_t));
    return data + b[k].offset + sizeof(std::uint64_t);
  };
  auto copy = [&](int k, const void* src) {
    char* dst = header(k);
    if (b[k].bytes > 0) std::memcpy(dst, src, b[k].bytes);
  };

  copy(kTime, &time);
  {
    char* dst = header(kVelocity);
    for (std::size_t i = 0; i < n; ++i) {
      const double v[3] = {s.velocity[i].x, s.velocity[i].z, 0.0};
      std::memcpy(dst + 24 * i, v, 24);
    }
  }
  copy(kPressure, s.pressure.data());
  copy(kKind, s.kind.data());
  copy(kDensity, s.number_density.data());
  copy(kSurface, s.surface.data());
  copy(kId, s.id.data());
  copy(kGroup, s.group.data());
  {
    char* dst = header(kPoints);
    for (std::size_t i = 0; i < n; ++i) {
      const double r[3] = {s.position[i].x, s.position[i].z, 0.0};
      std::memcpy(dst + 24 * i, r, 24);
    }
  }
  {
    char* conn = header(kConn);
    char* offs = header(kOffsets);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t c = static_cast<std::int64_t>(i);
      const std::int64_t o = c + 1;
      std::memcpy(conn + 8 * i, &c, 8);
      std::memcpy(offs + 8 * i, &o, 8);
    }
  }
  {
    char* types = header(kTypes);
    if (n > 0) std::memset(types, kVtkVertex, n);
  }

  out +=
      "\n"
      "  </AppendedData>\n"
      "</VTKFile>\n";
  return out;
}

void write_vtu(const std::filesystem::path& p, const ParticleSet& s, double time) {
  write_file_atomic(p, vtu_contents(s, time));
}

PvdWriter::PvdWriter(std::filesystem::path path)
    : path_(std::move(path)),
      dir_(std::filesystem::absolute(path_).lexically_normal().parent_path()) {}

void PvdWriter::add_frame(double time, const std::filesystem::path& vtu_file) {
  const std::filesystem::path abs = std::filesystem::absolute(vtu_file).lexically_normal();
  frames_.push_back({time, abs.lexically_proximate(dir_).generic_string()});
  write_file_atomic(path_, contents());
}

void PvdWriter::resume(std::vector<Frame> frames) {
  frames_ = std::move(frames);
  write_file_atomic(path_, contents());
}

std::string PvdWriter::contents() const {
  std::string out;
  out.reserve(256 + 80 * frames_.size());
  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  auto it = std::back_inserter(out);
  for (const Frame& f : frames_) {
    fmt::format_to(it, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"", f.time);
    append_xml_attribute_text(out, f.file);
    out += "\"/>\n";
  }
  out +=
      "  </Collection>\n"
      "</VTKFile>\n";
  return out;
}

}  // namespace hywave::io
