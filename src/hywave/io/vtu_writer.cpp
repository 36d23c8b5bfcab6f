// VTK XML UnstructuredGrid and collection writers. Each array is first laid out as raw bytes,
// then encoded as an appended block (raw: its UInt64 byte count and the bytes; zlib: the
// vtkZLibDataCompressor header and one deflate stream per 32 KiB chunk); the XML header, whose
// offsets are then known, is written in front of the blocks.
#include "hywave/io/vtu_writer.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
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
/// Uncompressed bytes per zlib chunk: VTK's own default block size, so that readers that
/// inflate chunk by chunk need no more memory than for VTK's files.
constexpr std::size_t kChunk = 32768;

// One appended array: its XML attributes and its encoded block.
struct Block {
  std::string_view name;
  std::string_view type;
  int components;
  std::string data;          // raw values
  std::uint64_t offset = 0;  // from the byte after '_' to the block
};

void append_u64(std::string& out, std::uint64_t v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// The block as the appended section stores it.
void encode(const std::string& data, bool compress, int level, std::string& out) {
  if (!compress) {
    append_u64(out, data.size());
    out += data;
    return;
  }
  // vtkZLibDataCompressor, header_type UInt64: [chunks, chunk size, size of the last chunk
  // when partial (0 when full), compressed size of each chunk], then the chunks' zlib streams.
  const std::size_t chunks = (data.size() + kChunk - 1) / kChunk;
  const std::size_t header_at = out.size();
  append_u64(out, chunks);
  append_u64(out, kChunk);
  append_u64(out, data.size() % kChunk);
  out.resize(out.size() + 8 * chunks);
  for (std::size_t k = 0; k < chunks; ++k) {
    const std::size_t begin = k * kChunk, n = std::min(kChunk, data.size() - begin);
    uLongf size = compressBound(static_cast<uLong>(n));
    const std::size_t at = out.size();
    out.resize(at + size);
    const int rc = compress2(reinterpret_cast<Bytef*>(out.data() + at), &size,
                             reinterpret_cast<const Bytef*>(data.data() + begin),
                             static_cast<uLong>(n), level);
    if (rc != Z_OK) throw std::runtime_error(fmt::format("write_vtu: zlib error {}", rc));
    out.resize(at + size);
    const std::uint64_t s64 = size;
    std::memcpy(out.data() + header_at + 24 + 8 * k, &s64, 8);
  }
}

template <class T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

/// (x, z) pairs as (x, z, 0) triples: the tank's plane is the VTU's (x, y) plane.
std::string triples(const std::vector<Vec2>& v) {
  std::string out(24 * v.size(), '\0');
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double r[3] = {v[i].x, v[i].z, 0.0};
    std::memcpy(out.data() + 24 * i, r, 24);
  }
  return out;
}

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

const std::vector<std::string>& vtu_field_names() {
  static const std::vector<std::string> names{"velocity",     "pressure", "kind", "number_density",
                                              "free_surface", "id",       "group"};
  return names;
}

VtuOptions vtu_options(const OutputSpec& output) {
  VtuOptions o;
  o.fields = output.fields;
  o.compress = output.compression == "zlib";
  return o;
}

std::string vtu_contents(const ParticleSet& s, double time, const VtuOptions& options) {
  const std::size_t n = s.size();
  if (s.id.size() != n || s.kind.size() != n || s.velocity.size() != n || s.pressure.size() != n ||
      s.number_density.size() != n || s.surface.size() != n || s.group.size() != n) {
    throw std::invalid_argument("write_vtu: the particle arrays differ in size");
  }
  for (const std::string& f : options.fields) {
    const auto& all = vtu_field_names();
    if (std::find(all.begin(), all.end(), f) == all.end())
      throw std::invalid_argument("write_vtu: unknown field '" + f + "'");
  }
  auto wanted = [&](std::string_view name) {
    return std::find(options.fields.begin(), options.fields.end(), name) != options.fields.end();
  };

  // The blocks in the order of the appended section: field data, point data (in the order of
  // vtu_field_names), points, cells.
  std::vector<Block> field, point, points, cells;
  field.push_back({"TIME", "Float64", 1, std::string(reinterpret_cast<const char*>(&time), 8)});
  if (wanted("velocity")) point.push_back({"velocity", "Float64", 3, triples(s.velocity)});
  if (wanted("pressure")) point.push_back({"pressure", "Float64", 1, bytes_of(s.pressure)});
  if (wanted("kind")) point.push_back({"kind", "UInt8", 1, bytes_of(s.kind)});
  if (wanted("number_density"))
    point.push_back({"number_density", "Float64", 1, bytes_of(s.number_density)});
  if (wanted("free_surface")) point.push_back({"free_surface", "UInt8", 1, bytes_of(s.surface)});
  if (wanted("id")) point.push_back({"id", "Int64", 1, bytes_of(s.id)});
  if (wanted("group")) point.push_back({"group", "Int32", 1, bytes_of(s.group)});
  points.push_back({"Points", "Float64", 3, triples(s.position)});
  {
    std::vector<std::int64_t> conn(n), offs(n);
    for (std::size_t i = 0; i < n; ++i) {
      conn[i] = static_cast<std::int64_t>(i);
      offs[i] = static_cast<std::int64_t>(i) + 1;
    }
    cells.push_back({"connectivity", "Int64", 1, bytes_of(conn)});
    cells.push_back({"offsets", "Int64", 1, bytes_of(offs)});
    cells.push_back({"types", "UInt8", 1, std::string(n, static_cast<char>(kVtkVertex))});
  }

  std::string appended;
  for (auto* group : {&field, &point, &points, &cells}) {
    for (Block& blk : *group) {
      blk.offset = appended.size();
      encode(blk.data, options.compress, options.compression_level, appended);
      blk.data = std::string();  // release the raw copy early
    }
  }

  std::string out;
  out.reserve(2048 + appended.size());
  auto it = std::back_inserter(out);
  auto array_tags = [&](const std::vector<Block>& blocks, std::string_view indent) {
    for (const Block& blk : blocks) {
      fmt::format_to(it, "{}<DataArray type=\"{}\" Name=\"{}\"", indent, blk.type, blk.name);
      if (blk.components != 1) fmt::format_to(it, " NumberOfComponents=\"{}\"", blk.components);
      if (blk.name == "TIME") out += " NumberOfTuples=\"1\"";
      fmt::format_to(it, " format=\"appended\" offset=\"{}\"/>\n", blk.offset);
    }
  };

  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\""
      " header_type=\"UInt64\"";
  if (options.compress) out += " compressor=\"vtkZLibDataCompressor\"";
  out +=
      ">\n"
      "  <UnstructuredGrid>\n"
      "    <FieldData>\n";
  array_tags(field, "      ");
  out += "    </FieldData>\n";
  fmt::format_to(it, "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  out += "      <PointData";
  if (wanted("pressure")) out += " Scalars=\"pressure\"";
  if (wanted("velocity")) out += " Vectors=\"velocity\"";
  out += ">\n";
  array_tags(point, "        ");
  out += "      </PointData>\n      <Points>\n";
  array_tags(points, "        ");
  out += "      </Points>\n      <Cells>\n";
  array_tags(cells, "        ");
  out +=
      "      </Cells>\n"
      "    </Piece>\n"
      "  </UnstructuredGrid>\n"
      "  <AppendedData encoding=\"raw\">\n"
      "_";
  out += appended;
  out +=
      "\n"
      "  </AppendedData>\n"
      "</VTKFile>\n";
  return out;
}

void write_vtu(const std::filesystem::path& p, const ParticleSet& s, double time,
               const VtuOptions& options) {
  write_file_atomic(p, vtu_contents(s, time, options));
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
