// Unit tests of the loader's refusals of absurd sizes and of the findings of the libFuzzer
// harnesses (fuzz/, scripts/fuzz.sh): every input below was once accepted into a state that
// crashed, hung or ran out of memory later, or crashed the loader itself. Each must now be
// refused with one InputError naming the key, before anything large is allocated.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../fuzz/harness.hpp"
#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/case_loader.hpp"
#include "support/test_support.hpp"

namespace hywave {
namespace {

/// What a refused case must report (file not checked: overrides are named "--set").
struct Refusal {
  int line;
  std::string key;
  std::string message;  ///< must occur in the message
};

void expect_refused(const std::string& text, const std::vector<std::string>& overrides,
                    const Refusal& want) {
  test_support::expect_load_error(text, overrides, {"", want.line, want.key, want.message});
}

const std::string kChannel =
    "spacing: 0.02\n"                                  // 1
    "time: {end: 1}\n"                                 // 2
    "geometry: {channel: {length: 4, depth: 0.5}}\n";  // 3

/// The same channel, with geometry in block style so that walls can follow (line 5 on).
const std::string kChannelWalls =
    "spacing: 0.02\n"                        // 1
    "time: {end: 1}\n"                       // 2
    "geometry:\n"                            // 3
    "  channel: {length: 4, depth: 0.5}\n";  // 4

TEST(CaseLoaderLimits, TinySpacingInAHugeTankIsRefusedBeforeAllocating) {
  // 1e5 m x 10 m at 1e-6 m would be 1e18 lattice points; generate_particles tried to build them.
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused("spacing: 1e-6\ntime: {end: 1}\ngeometry: {channel: {length: 1e5, depth: 10}}\n",
                 {}, {1, "spacing", "the initial lattice would span 2.02e+18 points"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // Just inside the limit is accepted: 4 m x 0.7 m at 0.001 m is about 3 million points.
  EXPECT_NO_THROW(load_case_from_string(kChannel, "case.yaml", {"spacing=0.001"}));
  // The same refusal from the geometry stage for a Case built without the loader.
  Case c = load_case_from_string(kChannel, "case.yaml");
  c.spacing = 1e-7;
  EXPECT_THROW(geometry::generate_particles(c), InputError);
}

TEST(CaseLoaderLimits, AThinButLongDiagonalWallCountsItsWholeBox) {
  // The wall has few particles, but the lattice generation scans its bounding box.
  expect_refused(kChannelWalls + "  walls: [{points: [[0, 0], [1e4, 1e4]]}]\n", {},
                 {1, "spacing", "the initial lattice would span"});
}

TEST(CaseLoaderLimits, WallLayersEnterTheLatticeBound) {
  expect_refused(kChannelWalls + "  walls: [{points: [[1, 0], [2, 0]], layers: 2000000000}]\n", {},
                 {1, "spacing", "the initial lattice would span"});
}

TEST(CaseLoaderLimits, GeometryFarFromTheOriginIsRefused) {
  // Lattice indices beyond a long's range were undefined behaviour in the conversion.
  expect_refused(
      "spacing: 0.01\ntime: {end: 1}\n"
      "geometry: {fluid: [{rectangle: {x: [1e300, 1.0000001e300], z: [0, 1]}}]}\n",
      {}, {1, "spacing", "the geometry reaches more than 1e+12 spacings"});
}

TEST(CaseLoaderLimits, StandingWaveWithTooManySamplesIsRefused) {
  // fluid_blocks samples the surface every l0/4: 4 Lx / l0 did not fit an int.
  expect_refused(
      "spacing: 1e-9\ntime: {end: 1}\n"
      "geometry: {channel: {length: 100, depth: 1e-8, standing_wave: {amplitude: 1e-9}}}\n",
      {}, {1, "spacing", "the initial lattice would span"});
}

TEST(CaseLoaderLimits, TooManyPointsInAnOutline) {
  std::string pts = "[[0, 0]";
  for (int i = 1; i <= 10000; ++i) pts += ", [" + std::to_string(i * 1e-3) + ", 0]";
  pts += "]";
  expect_refused(kChannelWalls + "  walls: [{points: " + pts + "}]\n", {},
                 {5, "geometry.walls[0].points", "at most 10000 points (got 10001)"});
}

TEST(CaseLoaderLimits, ThreadCount) {
  // The CLI passes the count to omp_set_num_threads: two billion threads were asked of OpenMP.
  expect_refused(kChannel, {"threads=2000000000"},
                 {0, "threads", "must be <= 1024 (got 2000000000)"});
  EXPECT_EQ(load_case_from_string(kChannel, "case.yaml", {"threads=1024"}).threads, 1024);
}

TEST(CaseLoaderLimits, StepsFramesAndProbeSamples) {
  // A fixed step below the rounding of t never reaches time.end; with an output interval of
  // 1e-20 s the runner's "next frame" loop spun for ever after the second frame (main's hywave
  // run on the dam break: still spinning after 10 min, deaf to SIGTERM).
  expect_refused(kChannel, {"time.dt=1e-20"}, {0, "time.dt", "steps, more than 1e+09"});
  expect_refused(kChannel, {"time.dt_max=1e-12"}, {0, "time.dt_max", "steps, more than 1e+09"});
  expect_refused(kChannel, {"time.output_interval=1e-20"},
                 {0, "time.output_interval", "frames, more than 1e+06"});
  expect_refused(kChannel, {"time.probe_interval=1e-20"},
                 {0, "time.probe_interval", "samples, more than 1e+08"});
  EXPECT_NO_THROW(load_case_from_string(kChannel, "case.yaml", {"time.output_interval=1e-6"}));
}

TEST(CaseLoaderLimits, WaveMakerWithoutGravity) {
  // gravity 0: the wave number was NaN, so was the stroke resolved from a wave height, and the
  // run failed at its first step with "non-finite state" (exit 1, an internal error).
  expect_refused(
      "spacing: 0.02\ngravity: 0\ntime: {end: 1}\n"
      "geometry: {channel: {length: 4, depth: 0.5}}\n"
      "wavemaker: {type: piston, period: 1, height: 0.02}\n",
      {}, {2, "gravity", "gravity must be > 0"});
}

TEST(CaseLoaderLimits, WaveMakerStrokeMustBeFinite) {
  // A period so short that omega^2 overflows: kh is infinite, the Biesel ratio inf/inf.
  expect_refused(kChannel + "wavemaker: {type: piston, period: 1e-160, height: 0.02}\n", {},
                 {4, "wavemaker.height", "no finite paddle stroke"});
}

TEST(CaseLoaderLimits, AbsorberDefaultsMustBeFinite) {
  expect_refused(kChannel +
                     "wavemaker: {type: piston, period: 1e-160, stroke: 0.02}\n"
                     "absorber: {}\n",
                 {}, {5, "absorber.length", "not finite"});
}

// ---- fuzz findings ---------------------------------------------------------------------------

/// Inputs in tests/data/fuzz/, each as the harness saw it (an overrides harness input has a
/// "--set" line). The first line is a comment "# expect: KEY: MESSAGE" naming the refusal.
TEST(CaseLoaderFuzzFindings, StoredInputsAreRefusedCleanly) {
  const std::filesystem::path dir = HYWAVE_SOURCE_DIR "/tests/data/fuzz";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".txt") continue;
    ++files;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string input = ss.str();
    const std::string head = input.substr(0, input.find('\n'));
    ASSERT_EQ(head.rfind("# expect: ", 0), 0u) << entry.path();
    const std::string expect = head.substr(10);
    const std::string key = expect.substr(0, expect.find(": "));
    const std::string message = expect.substr(expect.find(": ") + 2);
    std::string yaml;
    std::vector<std::string> overrides;
    fuzz::split_case_and_overrides(input, yaml, overrides);
    try {
      load_case_from_string(yaml, "fuzz.yaml", overrides);
      ADD_FAILURE() << entry.path() << " accepted; expected " << expect;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << entry.path() << ": " << e.what();
      EXPECT_NE(e.message().find(message), std::string::npos) << entry.path() << ": " << e.what();
    }
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace hywave
