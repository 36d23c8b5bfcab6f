// The command-line program end to end: exit codes, messages, and what it writes (or does not).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hywave/io/case_loader.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Result = hywave::test_support::CommandResult;

/// The CLI with these arguments.
Result run(const std::string& args) {
  return hywave::test_support::run_command(std::string(HYWAVE_CLI) + " " + args);
}

/// An emptied scratch path (not created: some tests need the CLI to create it).
fs::path temp_dir(const std::string& name) {
  return hywave::test_support::scratch_path("cli", name);
}

std::string write_case(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string read(const fs::path& p) { return hywave::test_support::read_file(p); }

const char* kSmallCase =
    "name: small\n"
    "spacing: 0.02\n"
    "time: {end: 0.05, output_interval: 0.02, probe_interval: 0.01}\n"
    "geometry:\n"
    "  fluid: [{rectangle: {x: [0.0, 0.2], z: [0.0, 0.2]}}]\n"
    "  walls: [{points: [[0.0, 0.4], [0.0, 0.0], [0.6, 0.0], [0.6, 0.4]]}]\n"
    "probes:\n"
    "  - {name: front, kind: front}\n"
    "  - {name: p0, kind: pressure, x: 0.1, z: 0.0}\n";

}  // namespace

TEST(Cli, VersionAndHelp) {
  auto r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("hywave " HYWAVE_VERSION), std::string::npos) << r.output;
  r = run("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--end-time"), std::string::npos);
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, MissingFileFailsWithExitTwoAndWritesNothing) {
  const fs::path out = temp_dir("missing");
  const auto r = run("run /nonexistent/case.yaml -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/case.yaml: cannot open file"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnknownKeyNamesFileLineAndKey) {
  const fs::path dir = temp_dir("typo");
  std::string text = kSmallCase;
  text.replace(text.find("probe_interval"), 14, "probe_intervall");
  const std::string file = write_case(dir, "typo.yaml", text);
  const auto r = run("run " + file + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(file + ":3: time.probe_intervall: unknown key; did you mean "
                                 "'probe_interval'?"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(Cli, BadOverrideIsRejected) {
  const fs::path dir = temp_dir("set");
  const std::string file = write_case(dir, "c.yaml", kSmallCase);
  const auto r = run("check " + file + " --set time.cfl=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("time.cfl"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Cli, CheckPrintsTheResolvedCaseAndCounts) {
  const fs::path dir = temp_dir("check");
  const std::string file = write_case(dir, "c.yaml", kSmallCase);
  const auto r = run("check " + file);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("# particles: 100 fluid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("re_laplacian"), std::string::npos);
  EXPECT_NE(r.output.find("# estimated wall time"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, RunWritesEveryOutput) {
  const fs::path dir = temp_dir("run");
  const std::string file = write_case(dir, "c.yaml", kSmallCase);
  const fs::path out = dir / "out";
  const auto r = run("run " + file + " -o " + out.string() + " --set time.end=0.04");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("output in " + out.string()), std::string::npos);
  for (const char* f : {"case.yaml", "probes.csv", "probes.json", "particles.pvd", "summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(read(out / "probes.csv").substr(0, 11), "t,front,p0\n");
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"ppe_solve\""), std::string::npos);
  // The resolved case loads again and carries the override.
  const hywave::Case c = hywave::load_case((out / "case.yaml").string());
  EXPECT_DOUBLE_EQ(c.time.end, 0.04);
  // Frames at t = 0, 0.02, 0.04.
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(out / "frames"))
    frames += e.path().extension() == ".vtu";
  EXPECT_EQ(frames, 3u);
  fs::remove_all(dir);
}

namespace {
// A 0.2 m block of water with no walls (spacing 0.02 m): it falls out of its domain, its bottom
// row of 10 particles first, at t = 0.09 s. `extra`: more top-level keys.
std::string falling_block(const std::string& extra) {
  return "spacing: 0.02\n" + extra +
         "geometry:\n"
         "  fluid: [{rectangle: {x: [0.0, 0.2], z: [0.0, 0.2]}}]\n";
}
}  // namespace

TEST(Cli, UnstableRunFailsWithExitThreeAndASummary) {
  const fs::path dir = temp_dir("unstable");
  const std::string file = write_case(dir, "falling.yaml", falling_block("time: {end: 2.0}\n"));
  const fs::path out = dir / "out";
  const auto r = run("run " + file + " -o " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("run failed"), std::string::npos);
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("outside the domain"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, ParticlesLostBelowTheLimitAreReportedWithWhereAndWhen) {
  const fs::path dir = temp_dir("lost");
  const std::string file = write_case(
      dir, "falling.yaml", falling_block("time: {end: 0.1}\nlimits: {max_lost_fraction: 0.5}\n"));
  const fs::path out = dir / "out";
  const auto r = run("run " + file + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string what =
      "10 fluid particle(s) left the domain (limit limits.max_lost_fraction = 0.5); the first: "
      "at t = 0.09 s particle 0 is at (x, z) = (0.01, ";
  EXPECT_NE(r.output.find("hywave: warning: " + what), std::string::npos) << r.output;
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"lost_particles\": 10,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"warnings\": [\n    \"" + what), std::string::npos) << summary;
  // A run that loses none has no warnings.
  const auto calm = run("run " + file + " -o " + (dir / "calm").string() + " --set time.end=0.02");
  EXPECT_EQ(calm.code, 0) << calm.output;
  EXPECT_EQ(calm.output.find("warning"), std::string::npos) << calm.output;
  EXPECT_NE(read(dir / "calm" / "summary.json").find("\"warnings\": [],"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, RefusesAnotherCasesOutputFolderUnlessForced) {
  const fs::path dir = temp_dir("force");
  const std::string a = write_case(dir, "a.yaml", kSmallCase);
  std::string other = kSmallCase;
  other.replace(other.find("name: small"), 11, "name: other");
  const std::string b = write_case(dir, "b.yaml", other);
  const fs::path out = dir / "out";
  ASSERT_EQ(run("run " + a + " -o " + out.string()).code, 0);
  const std::string summary = read(out / "summary.json");
  // Another case into the same folder: refused, nothing overwritten.
  auto r = run("run " + b + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the results of case 'small', not 'other'"), std::string::npos)
      << r.output;
  EXPECT_EQ(read(out / "summary.json"), summary);
  // The same case again is a rerun and allowed; --force lets the other one in.
  EXPECT_EQ(run("run " + a + " -o " + out.string()).code, 0);
  r = run("run " + b + " -o " + out.string() + " --force");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(read(out / "case.yaml").find("name: \"other\""), std::string::npos);
  // A folder with unrelated files is refused too.
  const fs::path foreign = dir / "foreign";
  write_case(foreign, "notes.txt", "mine\n");
  r = run("run " + a + " -o " + foreign.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("holds no hywave run"), std::string::npos) << r.output;
  EXPECT_EQ(read(foreign / "notes.txt"), "mine\n");
  fs::remove_all(dir);
}

TEST(Cli, SigtermStopsCleanlyWithAWholeSummary) {
  const fs::path dir = temp_dir("sigterm");
  std::string text = kSmallCase;
  text.replace(text.find("end: 0.05"), 9, "end: 500.0");  // far longer than the test waits
  const std::string c = write_case(dir, "long.yaml", text);
  const fs::path out = dir / "out";
  const std::string cmd = std::string("env OMP_NUM_THREADS=1 ") + HYWAVE_CLI + " run " + c +
                          " -o " + out.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is stepping (its first frame exists), then ask it to stop.
  for (int k = 0; k < 200 && !fs::exists(out / "summary.json") &&
                  !fs::exists(out / "frames" / "particles_000001.vtu");
       ++k)
    usleep(50000);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read(dir / "log.txt");
  const std::string summary = read(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_NE(read(dir / "log.txt").find("interrupted at t = "), std::string::npos);
  // probes.csv is whole: a header and complete rows of three columns.
  std::istringstream probes(read(out / "probes.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(probes, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 2) << line;
    ++rows;
  }
  EXPECT_GE(rows, 2);
  fs::remove_all(dir);
}

TEST(Cli, RenderAndPlotWritePngs) {
  const fs::path dir = temp_dir("pictures");
  const std::string c = write_case(dir, "small.yaml", kSmallCase);
  const fs::path out = dir / "out";
  ASSERT_EQ(run("run " + c + " -o " + out.string()).code, 0);
  auto is_png = [](const fs::path& p) {
    const std::string s = read(p);
    return s.size() > 1000 && s.compare(1, 3, "PNG") == 0;
  };
  auto r = run("render " + out.string() + " --field velocity -o " + (dir / "snap.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(is_png(dir / "snap.png"));
  r = run("plot " + out.string() + " -o " + (dir / "plots").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(is_png(dir / "plots" / "probes_pressure.png")) << r.output;
  EXPECT_TRUE(is_png(dir / "plots" / "probes_front.png")) << r.output;
  // Not an output folder: a message and a non-zero exit.
  r = run("plot " + dir.string() + "/nothing -o " + (dir / "p2").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("not a hywave output folder"), std::string::npos) << r.output;
  fs::remove_all(dir);
}
