// Tests of the output writers: atomic file replacement, CSV time series, VTU/PVD particle
// files (read back byte for byte) and the JSON summary writer.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hywave/errors.hpp"
#include "hywave/io/atomic_file.hpp"
#include "hywave/io/checksum.hpp"
#include "hywave/io/json.hpp"
#include "hywave/io/vtu_writer.hpp"

namespace fs = std::filesystem;
using hywave::IoError;
using hywave::Kind;
using hywave::OutputSpec;
using hywave::ParticleSet;
using hywave::Vec2;
using namespace hywave::io;

namespace {

class IoOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hywave_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in.good()) << p;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// ---------------------------------------------------------------- write_file_atomic

TEST_F(IoOutputTest, AtomicWriteReplacesContentAndLeavesNoTempFiles) {
  const fs::path p = dir_ / "out.txt";
  write_file_atomic(p, "first version, rather long\n");
  EXPECT_EQ(read_all(p), "first version, rather long\n");
  write_file_atomic(p, "second");
  EXPECT_EQ(read_all(p), "second");
  std::string big(3'000'000, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7919 % 251);
  write_file_atomic(p, big);
  EXPECT_EQ(read_all(p), big);
  write_file_atomic(p, "");
  EXPECT_EQ(fs::file_size(p), 0u);
  EXPECT_EQ(listing(), std::vector<std::string>{"out.txt"});
}

TEST_F(IoOutputTest, AtomicWriteIntoMissingDirectoryThrowsIoError) {
  const fs::path p = dir_ / "no_such_dir" / "out.txt";
  try {
    write_file_atomic(p, "x");
    FAIL() << "no exception";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(IoOutputTest, AtomicWriteFailingRenameRemovesTempFile) {
  // The temporary file is created and written, then rename() fails: a directory is in the way.
  fs::create_directory(dir_ / "target");
  fs::create_directory(dir_ / "target" / "keep");
  EXPECT_THROW(write_file_atomic(dir_ / "target", "data"), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"target"});
}

// ---------------------------------------------------------------- CsvWriter

TEST_F(IoOutputTest, CsvRoundTripsExactly) {
  const fs::path p = dir_ / "probes.csv";
  CsvWriter csv(p, {"eta_1", "p,\"2\""});
  EXPECT_FALSE(fs::exists(p));  // nothing until flush

  const std::vector<std::vector<double>> rows = {
      {0.0, 0.1, 1.0 / 3.0},
      {1e-3, -0.0, 5e-324},
      {0.30000000000000004, std::numeric_limits<double>::max(), -2.2250738585072014e-308},
      {123456.789, M_PI, 1e22},
  };
  for (const auto& r : rows) csv.add_row(r[0], std::span<const double>(r).subspan(1));
  csv.flush();
  EXPECT_EQ(listing(), std::vector<std::string>{"probes.csv"});

  std::istringstream in(read_all(p));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,eta_1,\"p,\"\"2\"\"\"");
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, rows.size());
    std::vector<double> got;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) {
      char* end = nullptr;
      got.push_back(std::strtod(field.c_str(), &end));
      EXPECT_EQ(*end, '\0') << field;
    }
    ASSERT_EQ(got.size(), 3u) << line;
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_TRUE(same_bits(got[j], rows[k][j])) << "row " << k << " col " << j << ": " << line;
    }
    ++k;
  }
  EXPECT_EQ(k, rows.size());
  EXPECT_EQ(csv.rows(), rows.size());

  // A later flush appends the new rows to what is on disk, and leaves the rest alone.
  const std::string before = read_all(p);
  const double more[2] = {7.0, 8.0};
  csv.add_row(2.5, more);
  csv.flush();
  csv.flush();  // nothing new: nothing written
  const std::string text = read_all(p);
  EXPECT_EQ(text, before + "2.5,7,8\n");
  EXPECT_EQ(csv.size(), text.size());
  EXPECT_EQ(csv.hash(), fnv1a64(text));
  EXPECT_EQ(CsvWriter::row_text(2.5, more), "2.5,7,8\n");
  EXPECT_EQ(CsvWriter::header_text({"eta_1", "p,\"2\""}), "t,eta_1,\"p,\"\"2\"\"\"\n");
}

TEST_F(IoOutputTest, CsvAppendFailsLoudlyWhenTheFileWasRemoved) {
  CsvWriter csv(dir_ / "a.csv", {"a"});
  const double one[1] = {1.0};
  csv.add_row(0.0, one);
  csv.flush();
  fs::remove(dir_ / "a.csv");
  csv.add_row(0.1, one);
  EXPECT_THROW(csv.flush(), IoError);
}

TEST_F(IoOutputTest, CsvRejectsRowOfWrongWidth) {
  CsvWriter csv(dir_ / "a.csv", {"a", "b"});
  const double one[1] = {1.0};
  EXPECT_THROW(csv.add_row(0.0, one), std::invalid_argument);
  EXPECT_EQ(csv.rows(), 0u);
}

TEST_F(IoOutputTest, CsvFlushIntoMissingDirectoryThrowsIoError) {
  CsvWriter csv(dir_ / "missing" / "a.csv", {"a"});
  EXPECT_THROW(csv.flush(), IoError);
}

// ---------------------------------------------------------------- VTU

struct VtuArray {
  std::string type;
  int components = 1;
  std::uint64_t offset = 0;
  std::string bytes;  // the data, without the UInt64 size header (inflated when compressed)
};

struct VtuFile {
  std::string header;  // XML text before the appended data
  std::map<std::string, VtuArray> arrays;
};

std::string attribute(const std::string& tag, const std::string& name) {
  std::smatch m;
  if (std::regex_search(tag, m, std::regex("\\b" + name + "=\"([^\"]*)\""))) return m[1];
  return {};
}

std::size_t type_size(const std::string& type) {
  if (type == "Float64" || type == "Int64" || type == "UInt64") return 8;
  if (type == "UInt8" || type == "Int8") return 1;
  if (type == "Int32" || type == "UInt32") return 4;
  ADD_FAILURE() << "unexpected type " << type;
  return 1;
}

// A reader for exactly what the VTK XML format says, independent of the writer's code.
VtuFile read_vtu(const fs::path& p, std::uint64_t n_points) {
  const std::string text = read_all(p);
  VtuFile f;
  const std::string open_tag = "<AppendedData encoding=\"raw\">";
  const std::size_t a = text.find(open_tag);
  EXPECT_NE(a, std::string::npos);
  if (a == std::string::npos) return f;
  const std::size_t base = text.find('_', a + open_tag.size()) + 1;
  f.header = text.substr(0, a);
  EXPECT_NE(f.header.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(f.header.find("byte_order=\"LittleEndian\""), std::string::npos);
  EXPECT_NE(f.header.find("type=\"UnstructuredGrid\""), std::string::npos);
  const bool compressed =
      f.header.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos;

  std::uint64_t end_of_data = base;
  const std::regex tag_re("<DataArray[^>]*/>");
  for (auto it = std::sregex_iterator(f.header.begin(), f.header.end(), tag_re);
       it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    EXPECT_EQ(attribute(tag, "format"), "appended") << tag;
    VtuArray arr;
    arr.type = attribute(tag, "type");
    const std::string nc = attribute(tag, "NumberOfComponents");
    arr.components = nc.empty() ? 1 : std::stoi(nc);
    arr.offset = std::stoull(attribute(tag, "offset"));
    const std::string name = attribute(tag, "Name");
    EXPECT_LE(base + arr.offset + 8, text.size()) << name;
    if (base + arr.offset + 8 > text.size()) continue;
    const std::uint64_t tuples = name == "TIME" ? 1 : n_points;
    const std::uint64_t want = tuples * arr.components * type_size(arr.type);
    auto u64_at = [&](std::uint64_t pos) {
      std::uint64_t v = 0;
      if (pos + 8 <= text.size()) std::memcpy(&v, text.data() + pos, 8);
      return v;
    };
    if (compressed) {
      // vtkZLibDataCompressor: [chunks, chunk size, last partial chunk's size, compressed
      // sizes], then one zlib stream per chunk.
      const std::uint64_t at = base + arr.offset;
      const std::uint64_t chunks = u64_at(at), chunk = u64_at(at + 8), last = u64_at(at + 16);
      std::uint64_t pos = at + 24 + 8 * chunks;
      for (std::uint64_t k = 0; k < chunks; ++k) {
        const std::uint64_t csize = u64_at(at + 24 + 8 * k);
        const std::uint64_t usize = (k + 1 == chunks && last) ? last : chunk;
        std::string part(usize, '\0');
        uLongf got = usize;
        EXPECT_LE(pos + csize, text.size()) << name;
        if (pos + csize > text.size()) break;
        EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(part.data()), &got,
                             reinterpret_cast<const Bytef*>(text.data() + pos), csize),
                  Z_OK)
            << name << " chunk " << k;
        EXPECT_EQ(got, usize) << name;
        arr.bytes += part;
        pos += csize;
      }
      EXPECT_EQ(arr.bytes.size(), want) << name;
      end_of_data = std::max<std::uint64_t>(end_of_data, pos);
    } else {
      const std::uint64_t nbytes = u64_at(base + arr.offset);
      EXPECT_EQ(nbytes, want) << name;
      EXPECT_LE(base + arr.offset + 8 + nbytes, text.size()) << name;
      arr.bytes = text.substr(base + arr.offset + 8, nbytes);
      end_of_data = std::max<std::uint64_t>(end_of_data, base + arr.offset + 8 + nbytes);
    }
    EXPECT_TRUE(f.arrays.emplace(name, std::move(arr)).second) << "duplicate " << name;
  }
  // The last block ends exactly where the closing tags begin.
  EXPECT_EQ(text.substr(end_of_data), "\n  </AppendedData>\n</VTKFile>\n");
  return f;
}

template <class T>
std::vector<T> values(const VtuFile& f, const std::string& name) {
  auto it = f.arrays.find(name);
  EXPECT_NE(it, f.arrays.end()) << name;
  if (it == f.arrays.end()) return {};
  std::vector<T> v(it->second.bytes.size() / sizeof(T));
  // An empty vector's data() may be null, which memcpy must not be given even for 0 bytes.
  if (!v.empty()) std::memcpy(v.data(), it->second.bytes.data(), v.size() * sizeof(T));
  return v;
}

ParticleSet sample_particles() {
  ParticleSet s;
  s.push_back(Kind::Fluid, {0.1, 0.2});
  s.push_back(Kind::Wall, {-1.0 / 3.0, 1e-12});
  s.push_back(Kind::Dummy, {2.5, -0.75}, 3);
  s.push_back(Kind::Fluid, {1e6, 7.0 / 9.0});
  s.push_back(Kind::Wall, {0.0, -0.0});
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.id[i] = 1000 - 37 * static_cast<std::int64_t>(i);
    s.velocity[i] = {0.5 * i - 1.1, 0.01 * i + 0.3};
    s.pressure[i] = 9810.0 * i + 0.123456789;
    s.number_density[i] = 6.5 + 0.1 * i;
    s.surface[i] = static_cast<std::uint8_t>(i % 2);
  }
  return s;
}

TEST_F(IoOutputTest, VtuArraysReadBackExactly) {
  for (const bool compress : {false, true}) {
    SCOPED_TRACE(compress ? "zlib" : "raw");
    const ParticleSet s = sample_particles();
    const std::size_t n = s.size();
    const fs::path p = dir_ / "frame.vtu";
    const double time = 1.0 / 7.0;
    VtuOptions options;
    options.compress = compress;
    write_vtu(p, s, time, options);
    EXPECT_EQ(listing(), std::vector<std::string>{"frame.vtu"});

    const VtuFile f = read_vtu(p, n);
    EXPECT_NE(f.header.find("NumberOfPoints=\"5\" NumberOfCells=\"5\""), std::string::npos);
    EXPECT_EQ(f.arrays.size(), 12u);
    const std::map<std::string, std::string> types = {{"TIME", "Float64"},
                                                      {"velocity", "Float64"},
                                                      {"pressure", "Float64"},
                                                      {"kind", "UInt8"},
                                                      {"number_density", "Float64"},
                                                      {"free_surface", "UInt8"},
                                                      {"id", "Int64"},
                                                      {"group", "Int32"},
                                                      {"Points", "Float64"},
                                                      {"connectivity", "Int64"},
                                                      {"offsets", "Int64"},
                                                      {"types", "UInt8"}};
    for (const auto& [name, type] : types) {
      ASSERT_TRUE(f.arrays.count(name)) << name;
      EXPECT_EQ(f.arrays.at(name).type, type) << name;
    }

    const auto t = values<double>(f, "TIME");
    ASSERT_EQ(t.size(), 1u);
    EXPECT_TRUE(same_bits(t[0], time));

    const auto pts = values<double>(f, "Points");
    const auto vel = values<double>(f, "velocity");
    const auto pres = values<double>(f, "pressure");
    const auto dens = values<double>(f, "number_density");
    const auto kind = values<std::uint8_t>(f, "kind");
    const auto surf = values<std::uint8_t>(f, "free_surface");
    const auto id = values<std::int64_t>(f, "id");
    const auto group = values<std::int32_t>(f, "group");
    const auto conn = values<std::int64_t>(f, "connectivity");
    const auto offs = values<std::int64_t>(f, "offsets");
    const auto cell_types = values<std::uint8_t>(f, "types");
    ASSERT_EQ(pts.size(), 3 * n);
    ASSERT_EQ(vel.size(), 3 * n);
    ASSERT_EQ(pres.size(), n);
    ASSERT_EQ(dens.size(), n);
    ASSERT_EQ(kind.size(), n);
    ASSERT_EQ(surf.size(), n);
    ASSERT_EQ(id.size(), n);
    ASSERT_EQ(group.size(), n);
    ASSERT_EQ(conn.size(), n);
    ASSERT_EQ(offs.size(), n);
    ASSERT_EQ(cell_types.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      SCOPED_TRACE(i);
      EXPECT_TRUE(same_bits(pts[3 * i], s.position[i].x));
      EXPECT_TRUE(same_bits(pts[3 * i + 1], s.position[i].z));  // tank z -> VTU y
      EXPECT_TRUE(same_bits(pts[3 * i + 2], 0.0));
      EXPECT_TRUE(same_bits(vel[3 * i], s.velocity[i].x));
      EXPECT_TRUE(same_bits(vel[3 * i + 1], s.velocity[i].z));
      EXPECT_TRUE(same_bits(vel[3 * i + 2], 0.0));
      EXPECT_TRUE(same_bits(pres[i], s.pressure[i]));
      EXPECT_TRUE(same_bits(dens[i], s.number_density[i]));
      EXPECT_EQ(kind[i], static_cast<std::uint8_t>(s.kind[i]));
      EXPECT_EQ(surf[i], s.surface[i]);
      EXPECT_EQ(id[i], s.id[i]);
      EXPECT_EQ(group[i], s.group[i]);
      EXPECT_EQ(conn[i], static_cast<std::int64_t>(i));
      EXPECT_EQ(offs[i], static_cast<std::int64_t>(i + 1));
      EXPECT_EQ(cell_types[i], 1);  // VTK_VERTEX
    }
  }
}

/// Particles of a 200 x 100 lattice block after some motion: positions and velocities with
/// full-precision noise, as in a frame of a run.
ParticleSet moving_lattice() {
  ParticleSet s;
  std::uint64_t state = 12345;
  auto noise = [&] {  // uniform in [-0.5, 0.5), a fixed LCG so the test is reproducible
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  };
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 200; ++i) {
      s.push_back(j < 3 ? Kind::Wall : Kind::Fluid,
                  {0.01 * (i + 0.5) + 1e-4 * noise(), 0.01 * (j + 0.5) + 1e-4 * noise()});
      s.velocity.back() = {0.1 * noise(), 0.1 * noise()};
      s.pressure.back() = 9810.0 * (1.0 - 0.01 * j) + noise();
      s.number_density.back() = 6.5 + 0.01 * noise();
      s.id.back() = static_cast<std::int64_t>(s.size());
    }
  return s;
}

TEST_F(IoOutputTest, CompressedVtuIsSmallerAndReadsBackTheSame) {
  const ParticleSet s = moving_lattice();
  VtuOptions zlib;
  zlib.compress = true;
  const std::string raw_text = vtu_contents(s, 0.5), zlib_text = vtu_contents(s, 0.5, zlib);
  // Measured 3.09 MB raw, 1.69 MB with zlib level 1 (the cells, ids, kinds and groups
  // compress to almost nothing; noisy doubles barely at all).
  EXPECT_LT(zlib_text.size(), 0.7 * raw_text.size())
      << raw_text.size() << " -> " << zlib_text.size();
  write_vtu(dir_ / "raw.vtu", s, 0.5);
  write_vtu(dir_ / "zlib.vtu", s, 0.5, zlib);
  const VtuFile a = read_vtu(dir_ / "raw.vtu", s.size()), b = read_vtu(dir_ / "zlib.vtu", s.size());
  ASSERT_EQ(a.arrays.size(), b.arrays.size());
  for (const auto& [name, arr] : a.arrays) {
    ASSERT_TRUE(b.arrays.count(name)) << name;
    EXPECT_TRUE(arr.bytes == b.arrays.at(name).bytes) << name;  // 3.2 MB over 32 KiB chunks
  }
}

TEST_F(IoOutputTest, VtuWritesOnlyTheChosenFields) {
  const ParticleSet s = sample_particles();
  VtuOptions options;
  options.fields = {"pressure", "group"};
  write_vtu(dir_ / "f.vtu", s, 0.0, options);
  const VtuFile f = read_vtu(dir_ / "f.vtu", s.size());
  std::vector<std::string> names;
  for (const auto& kv : f.arrays) names.push_back(kv.first);
  EXPECT_EQ(names, (std::vector<std::string>{"Points", "TIME", "connectivity", "group", "offsets",
                                             "pressure", "types"}));
  EXPECT_EQ(f.header.find("Vectors="), std::string::npos);  // no velocity to name
  options.fields = {};
  write_vtu(dir_ / "g.vtu", s, 0.0, options);
  EXPECT_EQ(read_vtu(dir_ / "g.vtu", s.size()).arrays.size(), 5u);
  options.fields = {"vorticity"};
  EXPECT_THROW(vtu_contents(s, 0.0, options), std::invalid_argument);
  // The case's default field list is every field.
  EXPECT_EQ(OutputSpec{}.fields, vtu_field_names());
}

TEST_F(IoOutputTest, VtuOfEmptySetIsWellFormed) {
  const fs::path p = dir_ / "empty.vtu";
  write_vtu(p, ParticleSet{}, 0.0);
  const VtuFile f = read_vtu(p, 0);
  EXPECT_EQ(f.arrays.size(), 12u);
  EXPECT_TRUE(values<double>(f, "Points").empty());
  EXPECT_NE(f.header.find("NumberOfPoints=\"0\""), std::string::npos);
}

TEST_F(IoOutputTest, VtuRejectsInconsistentArrays) {
  ParticleSet s = sample_particles();
  s.pressure.pop_back();
  EXPECT_THROW(write_vtu(dir_ / "bad.vtu", s, 0.0), std::invalid_argument);
  EXPECT_TRUE(listing().empty());
}

TEST_F(IoOutputTest, VtuIntoMissingDirectoryThrowsIoError) {
  EXPECT_THROW(write_vtu(dir_ / "missing" / "f.vtu", sample_particles(), 0.0), IoError);
}

// ---------------------------------------------------------------- PVD

TEST_F(IoOutputTest, PvdListsFramesInOrder) {
  fs::create_directory(dir_ / "vtu");
  const fs::path pvd = dir_ / "particles.pvd";
  PvdWriter w(pvd);
  const std::vector<double> times = {0.0, 0.05, 0.1, 1.0 / 3.0};
  const std::regex ds_re("<DataSet timestep=\"([^\"]*)\"[^>]*file=\"([^\"]*)\"/>");
  for (std::size_t k = 0; k < times.size(); ++k) {
    const fs::path frame = dir_ / "vtu" / ("particles_" + std::to_string(k) + ".vtu");
    write_vtu(frame, sample_particles(), times[k]);
    w.add_frame(times[k], frame);

    // Rewritten after each frame, with every frame so far in order.
    const std::string text = read_all(pvd);
    EXPECT_EQ(text, w.contents());
    EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
    std::vector<std::pair<double, std::string>> got;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), ds_re);
         it != std::sregex_iterator(); ++it) {
      got.emplace_back(std::strtod((*it)[1].str().c_str(), nullptr), (*it)[2].str());
    }
    ASSERT_EQ(got.size(), k + 1);
    for (std::size_t j = 0; j <= k; ++j) {
      EXPECT_TRUE(same_bits(got[j].first, times[j])) << j;
      EXPECT_EQ(got[j].second, "vtu/particles_" + std::to_string(j) + ".vtu");
      EXPECT_TRUE(fs::exists(dir_ / got[j].second));
    }
  }
  std::vector<std::string> expect = {"particles.pvd", "vtu"};
  EXPECT_EQ(listing(), expect);
}

TEST_F(IoOutputTest, PvdEscapesFileNames) {
  PvdWriter w(dir_ / "c.pvd");
  w.add_frame(1.5, dir_ / "a&b\"<c>.vtu");
  EXPECT_NE(w.contents().find("timestep=\"1.5\" group=\"\" part=\"0\" "
                              "file=\"a&amp;b&quot;&lt;c&gt;.vtu\""),
            std::string::npos)
      << w.contents();
}

// ---------------------------------------------------------------- JSON

TEST(JsonTest, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_quote("plain"), "\"plain\"");
  EXPECT_EQ(json_quote("a\"b\\c/d"), R"("a\"b\\c/d")");
  EXPECT_EQ(json_quote("\b\f\n\r\t"), R"("\b\f\n\r\t")");
  EXPECT_EQ(json_quote(std::string("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\x7f\"");
  EXPECT_EQ(json_quote(std::string("a\0b", 3)), R"("a\u0000b")");
  EXPECT_EQ(json_quote("\xc3\xa9t\xc3\xa9"), "\"\xc3\xa9t\xc3\xa9\"");  // UTF-8 kept as is

  hywave::io::JsonObject o;
  o.add("k\"ey\n", "v\\al\"ue");
  EXPECT_EQ(o.str(0), R"({"k\"ey\n":"v\\al\"ue"})");
}

TEST(JsonTest, NestedObjectsPrettyAndCompact) {
  hywave::io::JsonObject inner;
  inner.add("x", 0.1).add("n", 3).add("ok", true);
  hywave::io::JsonObject empty;
  hywave::io::JsonObject o;
  o.add("name", "dam break")
      .add("steps", std::int64_t{-42})
      .add("inner", inner)
      .add("empty", empty)
      .add("last", false);
  EXPECT_EQ(o.str(0), R"({"name":"dam break","steps":-42,"inner":{"x":0.1,"n":3,"ok":true},)"
                      R"("empty":{},"last":false})");
  EXPECT_EQ(o.str(),
            "{\n"
            "  \"name\": \"dam break\",\n"
            "  \"steps\": -42,\n"
            "  \"inner\": {\n"
            "    \"x\": 0.1,\n"
            "    \"n\": 3,\n"
            "    \"ok\": true\n"
            "  },\n"
            "  \"empty\": {},\n"
            "  \"last\": false\n"
            "}");
  EXPECT_EQ(o.str(4).substr(0, 16), "{\n    \"name\": \"d");
  EXPECT_EQ(hywave::io::JsonObject().str(), "{}");
}

TEST(JsonTest, ArraysOfStrings) {
  hywave::io::JsonObject inner;
  inner.add("none", std::vector<std::string>{});
  hywave::io::JsonObject o;
  o.add("warnings", std::vector<std::string>{"a \"b\"", "c"}).add("inner", inner);
  EXPECT_EQ(o.str(0), R"({"warnings":["a \"b\"","c"],"inner":{"none":[]}})");
  EXPECT_EQ(o.str(),
            "{\n"
            "  \"warnings\": [\n"
            "    \"a \\\"b\\\"\",\n"
            "    \"c\"\n"
            "  ],\n"
            "  \"inner\": {\n"
            "    \"none\": []\n"
            "  }\n"
            "}");
}

TEST(JsonTest, NumbersRoundTripAndNonFiniteIsNull) {
  hywave::io::JsonObject o;
  const double third = 1.0 / 3.0;
  o.add("third", third)
      .add("tiny", 5e-324)
      .add("big", 1e300)
      .add("nan", std::nan(""))
      .add("inf", std::numeric_limits<double>::infinity())
      .add("ninf", -std::numeric_limits<double>::infinity())
      .add("i64min", std::numeric_limits<std::int64_t>::min())
      .add("u64max", std::numeric_limits<std::uint64_t>::max())
      .add("size", std::size_t{7});
  const std::string s = o.str(0);
  EXPECT_EQ(s,
            "{\"third\":0.3333333333333333,\"tiny\":5e-324,\"big\":1e+300,\"nan\":null,"
            "\"inf\":null,\"ninf\":null,\"i64min\":-9223372036854775808,"
            "\"u64max\":18446744073709551615,\"size\":7}");
  EXPECT_TRUE(same_bits(std::strtod("0.3333333333333333", nullptr), third));
}

TEST(JsonTest, DuplicateKeyThrows) {
  hywave::io::JsonObject o;
  o.add("a", 1);
  EXPECT_THROW(o.add("a", 2.0), std::invalid_argument);
  EXPECT_EQ(o.size(), 1u);
}

TEST_F(IoOutputTest, JsonFileIsWrittenAtomically) {
  hywave::io::JsonObject o;
  o.add("a", 1);
  write_json_file(dir_ / "summary.json", o);
  EXPECT_EQ(read_all(dir_ / "summary.json"), "{\n  \"a\": 1\n}\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"summary.json"});
}

}  // namespace
