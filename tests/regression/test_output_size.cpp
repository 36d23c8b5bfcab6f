// The output-size prediction of `hywave check` (stepper/output_size.hpp) against the folder a
// short run really writes, and the case's output section in the frames it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hywave/io/case_loader.hpp"
#include "hywave/stepper/runner.hpp"
#include "support/test_support.hpp"

namespace hywave {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test_support::scratch_path("outsize", name); }

struct Folder {
  double bytes = 0, vtu_bytes = 0;
  int frames = 0;
};

Folder measure(const fs::path& dir) {
  Folder f;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    f.bytes += static_cast<double>(e.file_size());
    if (e.path().extension() == ".vtu") {
      ++f.frames;
      f.vtu_bytes += static_cast<double>(e.file_size());
    }
  }
  return f;
}

/// Predicts and runs `c`; the prediction must be within `tolerance` of the folder's size.
Folder check_prediction(const Case& c, const std::string& name, double tolerance) {
  const CaseEstimate e = estimate_case(c);
  RunOptions opt;
  opt.outdir = fresh_dir(name);
  const RunResult r = run_case(c, opt);
  EXPECT_TRUE(r.completed) << r.message;
  const Folder f = measure(opt.outdir);
  EXPECT_EQ(e.output.frames, f.frames) << name;
  EXPECT_NEAR(e.output.vtu_bytes, f.vtu_bytes, tolerance * f.vtu_bytes) << name;
  EXPECT_NEAR(e.output.total_bytes(), f.bytes, tolerance * f.bytes) << name;
  std::printf(
      "[ %s ] %d frames, predicted %.0f B (VTU %.0f B), written %.0f B (VTU %.0f B), "
      "%+.1f%%\n",
      name.c_str(), f.frames, e.output.total_bytes(), e.output.vtu_bytes, f.bytes, f.vtu_bytes,
      100.0 * (e.output.total_bytes() / f.bytes - 1.0));
  fs::remove_all(opt.outdir);
  return f;
}

TEST(OutputSize, PredictionMatchesADamBreakRun) {
  // Dam break at a coarse spacing, 0.3 s, a frame every 0.05 s (the first frame at t = 0 is
  // the most compressible: still lattice, zero velocity and pressure).
  const Case zlib = load_case(HYWAVE_SOURCE_DIR "/examples/dambreak.yaml",
                              {"spacing=0.04", "time.end=0.3", "time.output_interval=0.05"});
  const Folder compressed = check_prediction(zlib, "dambreak_zlib", 0.10);
  Case raw = zlib;
  raw.output.compression = "none";
  const Folder plain = check_prediction(raw, "dambreak_raw", 0.02);
  EXPECT_LT(compressed.vtu_bytes, 0.75 * plain.vtu_bytes);
}

TEST(OutputSize, PredictionMatchesAHybridRunWithFewFields) {
  // The sloshing tank: hybrid (interface.csv every frame), gauges, two fields per frame.
  const Case c = load_case(HYWAVE_SOURCE_DIR "/examples/sloshing.yaml",
                           {"spacing=0.02", "interface.depth=0.16", "time.end=0.2", "output.fields=[pressure, kind]"});
  check_prediction(c, "sloshing", 0.10);
}

TEST(OutputSize, FramesHoldTheChosenFields) {
  const Case c = load_case(
      HYWAVE_SOURCE_DIR "/examples/dambreak.yaml",
      {"spacing=0.04", "time.end=0.02", "output.fields=[velocity]", "output.compression=none"});
  RunOptions opt;
  opt.outdir = fresh_dir("fields");
  ASSERT_TRUE(run_case(c, opt).completed);
  std::ifstream in(opt.outdir / "frames" / "particles_000000.vtu", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string header = text.substr(0, text.find("<AppendedData"));
  EXPECT_NE(header.find("Name=\"velocity\""), std::string::npos);
  EXPECT_EQ(header.find("Name=\"pressure\""), std::string::npos);
  EXPECT_EQ(header.find("compressor="), std::string::npos);
  fs::remove_all(opt.outdir);
}

}  // namespace
}  // namespace hywave
