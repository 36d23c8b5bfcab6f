// Checkpoints: the binary writer and reader, the file's checks (magic, version, length, hash),
// the output writers' resume, the removal of a killed run's temporary files, and the simulation's
// own save/load: a simulation loaded from a checkpoint steps on bit for bit as the original.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "hywave/errors.hpp"
#include "hywave/io/atomic_file.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/io/vtu_writer.hpp"
#include "hywave/stepper/mps_simulation.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace hywave;

namespace {

fs::path temp_dir(const std::string& name) { return test_support::scratch_dir("ckpt", name); }

std::string read(const fs::path& p) { return test_support::read_file(p); }

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// The message of the InputError `f` throws ("" when it throws none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace

TEST(Checkpoint, ValuesRoundTripBitForBit) {
  io::CheckpointWriter w;
  const double nan = std::bit_cast<double>(0x7ff8dead0000beefULL);  // a NaN with a payload
  const std::vector<double> d{0.1,   -0.0, 5e-324,
                              1e308, nan,  std::numeric_limits<double>::infinity()};
  const std::vector<Vec2> v{{1.0 / 3.0, -2.5}, {0.0, 7e-300}};
  const std::vector<std::int32_t> i32{-1, 0, 2147483647};
  const std::vector<std::int64_t> i64{-9000000000LL, 42};
  const std::vector<std::uint8_t> u8{0, 255, 7};
  w.begin_section("first");
  w.u8(200);
  w.i32(-123456);
  w.i64(-1234567890123LL);
  w.u64(18446744073709551615ULL);
  w.f64(M_PI);
  w.boolean(true);
  w.vec2({-1.5, 2.25});
  w.string(std::string("a\0b", 3));
  w.f64s(d);
  w.vec2s(v);
  w.i32s(i32);
  w.i64s(i64);
  w.u8s(u8);
  const double pair[2] = {3.0, 4.0};
  w.bytes(pair, sizeof pair);
  w.begin_section("second");

  io::CheckpointReader r(w.data(), "mem");
  r.expect_section("first");
  EXPECT_EQ(r.u8(), 200);
  EXPECT_EQ(r.i32(), -123456);
  EXPECT_EQ(r.i64(), -1234567890123LL);
  EXPECT_EQ(r.u64(), 18446744073709551615ULL);
  EXPECT_TRUE(same_bits(r.f64(), M_PI));
  EXPECT_TRUE(r.boolean());
  const Vec2 p = r.vec2();
  EXPECT_EQ(p.x, -1.5);
  EXPECT_EQ(p.z, 2.25);
  EXPECT_EQ(r.string(), std::string("a\0b", 3));
  const auto d2 = r.f64s();
  ASSERT_EQ(d2.size(), d.size());
  for (std::size_t k = 0; k < d.size(); ++k) EXPECT_TRUE(same_bits(d2[k], d[k])) << k;
  const auto v2 = r.vec2s();
  ASSERT_EQ(v2.size(), 2u);
  EXPECT_TRUE(same_bits(v2[0].x, v[0].x) && same_bits(v2[1].z, v[1].z));
  EXPECT_EQ(r.i32s(), i32);
  EXPECT_EQ(r.i64s(), i64);
  EXPECT_EQ(r.u8s(), u8);
  double back[2];
  r.bytes(back, sizeof back);
  EXPECT_EQ(back[0], 3.0);
  EXPECT_EQ(back[1], 4.0);
  r.expect_section("second");
  r.expect_end();
}

TEST(Checkpoint, ReaderRefusesShortDataAndWrongSections) {
  io::CheckpointWriter w;
  w.begin_section("interface");
  w.f64s(std::vector<double>(10, 1.0));
  const std::string data(w.data());
  // Truncated in the middle of the array: the read fails, naming the file.
  io::CheckpointReader cut(data.substr(0, data.size() - 3), "run/checkpoint.bin");
  cut.expect_section("interface");
  const std::string msg = input_error([&] { cut.f64s(); });
  EXPECT_NE(msg.find("run/checkpoint.bin: checkpoint ends early"), std::string::npos) << msg;
  // A reader out of step names the section it expected.
  io::CheckpointReader other(data, "c.bin");
  EXPECT_NE(
      input_error([&] { other.expect_section("particles"); }).find("expected section 'particles'"),
      std::string::npos);
  // Bytes left over are an error too.
  io::CheckpointReader rest(data, "c.bin");
  rest.expect_section("interface");
  EXPECT_NE(input_error([&] { rest.expect_end(); }).find("left over"), std::string::npos);
  // A huge array length does not allocate; it is refused.
  io::CheckpointWriter lie;
  lie.u64(std::uint64_t(1) << 60);
  io::CheckpointReader liar(lie.data(), "c.bin");
  EXPECT_NE(input_error([&] { liar.f64s(); }).find("ends early"), std::string::npos);
}

TEST(Checkpoint, FileChecksMagicVersionLengthAndHash) {
  const fs::path dir = temp_dir("file");
  const fs::path p = dir / "checkpoint.bin";
  io::CheckpointWriter w;
  w.begin_section("run");
  w.f64s(std::vector<double>(100, 0.5));
  io::write_checkpoint_file(p, w);
  {
    io::CheckpointReader r = io::read_checkpoint_file(p);
    r.expect_section("run");
    EXPECT_EQ(r.f64s().size(), 100u);
    r.expect_end();
  }
  const std::string good = read(p);
  ASSERT_EQ(good.size(), 28 + w.data().size());
  EXPECT_EQ(good.substr(0, 8), std::string("HYWCKPT\0", 8));

  auto refusal = [&](const std::string& bytes) {
    write(p, bytes);
    return input_error([&] { io::read_checkpoint_file(p); });
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_NE(refusal(flipped).find("checksum"), std::string::npos);
  EXPECT_NE(refusal(good.substr(0, good.size() - 1)).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(good.substr(0, 10)).find("not a hywave checkpoint"), std::string::npos);
  std::string version = good;
  version[8] = static_cast<char>(io::kCheckpointVersion + 1);
  const std::string v = refusal(version);
  EXPECT_NE(v.find(fmt::format("format version {}", io::kCheckpointVersion + 1)), std::string::npos)
      << v;
  fs::remove(p);
  EXPECT_NE(input_error([&] { io::read_checkpoint_file(p); }).find("no checkpoint"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(Checkpoint, CsvAndPvdResumeFromEarlierText) {
  const fs::path dir = temp_dir("resume");
  io::CsvWriter a(dir / "a.csv", {"x", "y"});
  const double r1[2] = {1.0, 2.0}, r2[2] = {0.1, -3.0};
  a.add_row(0.0, r1);
  a.add_row(0.5, r2);
  a.flush();
  const std::string mid = read(dir / "a.csv");
  EXPECT_EQ(a.size(), mid.size());
  EXPECT_EQ(a.hash(), io::fnv1a64(mid));
  a.add_row(1.0, r1);
  a.flush();
  // A restarted writer takes the text of the checkpoint and goes on from it exactly; what
  // followed that text on disk (rows of the run after its checkpoint) is replaced.
  std::ofstream(dir / "b.csv", std::ios::binary) << mid << "9,9,9\n";
  io::CsvWriter b(dir / "b.csv", {"x", "y"});
  b.resume(mid);
  EXPECT_EQ(b.rows(), 2u);
  EXPECT_EQ(b.hash(), io::fnv1a64(mid));
  b.add_row(1.0, r1);
  b.flush();
  EXPECT_EQ(read(dir / "b.csv"), read(dir / "a.csv"));
  EXPECT_EQ(b.size(), a.size());
  EXPECT_EQ(b.hash(), a.hash());
  io::CsvWriter c(dir / "c.csv", {"x", "z"});
  EXPECT_THROW(c.resume(mid), std::invalid_argument);                            // another header
  EXPECT_THROW(b.resume(mid.substr(0, mid.size() - 2)), std::invalid_argument);  // torn row

  io::PvdWriter pvd(dir / "particles.pvd");
  pvd.add_frame(0.0, dir / "frames/f0.vtu");
  pvd.add_frame(0.1, dir / "frames/f1.vtu");
  const auto frames = pvd.frames();
  pvd.add_frame(0.2, dir / "frames/f2.vtu");
  io::PvdWriter again(dir / "particles.pvd");
  again.resume(frames);
  EXPECT_EQ(read(dir / "particles.pvd"), again.contents());
  EXPECT_EQ(again.frames().size(), 2u);
  again.add_frame(0.2, dir / "frames/f2.vtu");
  EXPECT_EQ(again.contents(), pvd.contents());
  fs::remove_all(dir);
}

TEST(Checkpoint, StaleTempFilesOfDeadProcessesAreRemoved) {
  const fs::path dir = temp_dir("stale");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // its pid now names no process
  const std::string dead = std::to_string(child), self = std::to_string(::getpid());
  for (const std::string& name :
       std::vector<std::string>{"probes.csv.tmp." + dead + ".3", "probes.csv.tmp." + self + ".0",
                                "notes.tmp.x.1", "probes.csv", "a.tmp." + dead})
    write(dir / name, "x");
  EXPECT_EQ(io::remove_stale_temp_files(dir), 1u);
  EXPECT_FALSE(fs::exists(dir / ("probes.csv.tmp." + dead + ".3")));
  for (const std::string& name : {"probes.csv.tmp." + self + ".0", std::string("notes.tmp.x.1"),
                                  std::string("probes.csv"), "a.tmp." + dead})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  fs::remove_all(dir);
}

namespace {
// A hybrid channel with a plunger, a moored floating box and the AMG pressure solver: every
// module with state that outlives a step takes part.
const char* kHybridCase =
    "name: ckpt\n"
    "spacing: 0.02\n"
    "mps: {pressure_gradient: corrected_minimum, shifting: fickian}\n"
    "time: {end: 1.0, dt_max: 1.0e-3}\n"
    "pressure: {amg_min_rows: 200, amg_reuse: 8}\n"
    "geometry: {channel: {length: 2.0, depth: 0.5, wall_height: 0.15}}\n"
    "hybrid: true\n"
    "interface: {depth: 0.16}\n"
    "wavemaker: {type: plunger, period: 0.8, amplitude: 0.02, ramp_periods: 1, draft: 0.08,\n"
    "            width: 0.3, top: 0.1}\n"
    "absorber: {length: 0.5}\n"
    "bodies:\n"
    "  - name: box\n"
    "    rectangle: {x: [1.0, 1.2], z: [-0.06, 0.04]}\n"
    "    density: 600\n"
    "    added_mass_interval: 7\n"
    "    moorings: [{attachment: [1.0, 0.0], anchor: [0.6, 0.0], stiffness: 20}]\n";

void expect_same_state(const MpsSimulation& a, const MpsSimulation& b) {
  ASSERT_EQ(a.steps(), b.steps());
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_TRUE(same_bits(a.next_dt(), b.next_dt()));
  const ParticleSet &p = a.particles(), &q = b.particles();
  ASSERT_EQ(p.size(), q.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    differ += p.id[i] != q.id[i] || !same_bits(p.position[i].x, q.position[i].x) ||
              !same_bits(p.position[i].z, q.position[i].z) ||
              !same_bits(p.velocity[i].x, q.velocity[i].x) ||
              !same_bits(p.velocity[i].z, q.velocity[i].z) ||
              !same_bits(p.pressure[i], q.pressure[i]) ||
              !same_bits(p.number_density[i], q.number_density[i]);
  EXPECT_EQ(differ, 0u) << "particles that differ";
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (std::size_t k = 0; k < a.bodies().size(); ++k) {
    EXPECT_TRUE(same_bits(a.bodies()[k].position().z, b.bodies()[k].position().z));
    EXPECT_TRUE(same_bits(a.bodies()[k].angular_velocity(), b.bodies()[k].angular_velocity()));
    EXPECT_TRUE(same_bits(a.bodies()[k].added_mass()[1][1], b.bodies()[k].added_mass()[1][1]));
  }
  const auto *ia = a.hybrid_interface(), *ib = b.hybrid_interface();
  ASSERT_TRUE(ia && ib);
  for (std::size_t n = 0; n < ia->node_x().size(); ++n) {
    EXPECT_TRUE(same_bits(ia->node_phi(n), ib->node_phi(n))) << n;
    EXPECT_TRUE(same_bits(ia->velocity_at(ia->node_x()[n]).z, ib->velocity_at(ib->node_x()[n]).z))
        << n;
  }
}
}  // namespace

TEST(Checkpoint, SimulationLoadedFromACheckpointStepsOnBitForBit) {
  const Case c = load_case_from_string(kHybridCase, "ckpt.yaml");
  MpsSimulation a(c);
  for (int k = 0; k < 45; ++k) a.advance(a.next_dt());
  io::CheckpointWriter w;
  a.save_state(w);
  MpsSimulation b(c);
  io::CheckpointReader r(w.data(), "mem");
  b.load_state(r);
  r.expect_end();
  expect_same_state(a, b);
  // On through a neighbour-list rebuild, added-mass measurements and AMG set-ups.
  for (int k = 0; k < 40; ++k) {
    a.advance(a.next_dt());
    b.advance(b.next_dt());
  }
  expect_same_state(a, b);
}

TEST(Checkpoint, SimulationRefusesACheckpointOfAnotherCase) {
  const Case c = load_case_from_string(kHybridCase, "ckpt.yaml");
  MpsSimulation a(c);
  a.advance(a.next_dt());
  io::CheckpointWriter w;
  a.save_state(w);
  // Without its body the case has other particles and no body to load.
  std::string text = kHybridCase;
  text = text.substr(0, text.find("bodies:"));
  MpsSimulation b(load_case_from_string(text, "nobody.yaml"));
  io::CheckpointReader r(w.data(), "run/checkpoint.bin");
  const std::string msg = input_error([&] { b.load_state(r); });
  EXPECT_NE(msg.find("run/checkpoint.bin: checkpoint holds another number of bodies"),
            std::string::npos)
      << msg;
}
