// Restart and crash safety end to end: a run stopped and continued with --restart writes the
// same bytes as one never stopped (at 1 and 2 threads); runs killed with SIGKILL at seeded
// pseudo-random moments leave only whole files and continue to the same outputs; restarts that
// cannot continue are refused with exit code 2 and a message, writing nothing.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "hywave/errors.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/io/checksum.hpp"
#include "hywave/stepper/runner.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace hywave;

namespace {

// The smallest hybrid channel that has every kind of state: plunger, absorber, a moored floating
// box, gauges, the AMG pressure solver reusing its hierarchy, checkpoints every 0.1 s. 300 steps
// of 1 ms, about 2.5 s on one thread.
const char* kChannelCase =
    "name: restart_channel\n"
    "spacing: 0.02\n"
    "mps: {pressure_gradient: corrected_minimum}\n"
    "time: {end: 0.3, dt_max: 1.0e-3, output_interval: 0.05, probe_interval: 0.01,\n"
    "       checkpoint_interval: 0.1}\n"
    "pressure: {amg_min_rows: 200, amg_reuse: 8}\n"
    "geometry: {channel: {length: 2.0, depth: 0.5, wall_height: 0.15}}\n"
    "hybrid: true\n"
    "interface: {depth: 0.16}\n"
    "wavemaker: {type: plunger, period: 0.8, amplitude: 0.02, ramp_periods: 1, draft: 0.08,\n"
    "            width: 0.3, top: 0.1}\n"
    "absorber: {length: 0.5}\n"
    "gauges: {from: 0.5, to: 1.5, step: 0.25}\n"
    "bodies:\n"
    "  - name: box\n"
    "    rectangle: {x: [1.0, 1.2], z: [-0.06, 0.04]}\n"
    "    density: 600\n"
    "    added_mass_interval: 20\n"
    "    moorings: [{attachment: [1.0, 0.0], anchor: [0.6, 0.0], stiffness: 20, pretension: 2}]\n";

fs::path temp_dir(const std::string& name) {
  return hywave::test_support::scratch_dir("restart", name);
}

std::string read(const fs::path& p) { return hywave::test_support::read_file(p); }

std::string write_case(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// Every file under `dir`, by path relative to it.
std::map<std::string, std::string> folder_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read(e.path());
  return files;
}

/// summary.json without its wall-clock timings (wall_time_s, us_per_particle_step, phases_s).
std::string without_timings(const std::string& summary) {
  std::istringstream in(summary);
  std::string out;
  bool in_phases = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"phases_s\"") != std::string::npos) in_phases = true;
    const bool skip = in_phases || line.find("\"wall_time_s\"") != std::string::npos ||
                      line.find("\"us_per_particle_step\"") != std::string::npos;
    if (in_phases && line.find('}') != std::string::npos) in_phases = false;
    if (!skip) out += line + "\n";
  }
  return out;
}

/// The outputs of `got` are those of `ref`, byte for byte: the same files, every one the same
/// but checkpoint.bin (its phase timers) and summary.json (compared without timings).
void expect_same_outputs(const fs::path& ref, const fs::path& got) {
  const auto a = folder_files(ref), b = folder_files(got);
  std::vector<std::string> names_a, names_b;
  for (const auto& [n, _] : a) names_a.push_back(n);
  for (const auto& [n, _] : b) names_b.push_back(n);
  ASSERT_EQ(names_a, names_b) << "the two folders hold other files";
  int compared = 0;
  for (const auto& [name, text] : a) {
    if (name == kCheckpointFile) continue;
    if (name == "summary.json") {
      EXPECT_EQ(without_timings(text), without_timings(b.at(name)));
      EXPECT_NE(text.find("\"status\": \"completed\""), std::string::npos);
      continue;
    }
    EXPECT_TRUE(text == b.at(name))
        << name << " differs (" << text.size() << " against " << b.at(name).size() << " bytes)";
    ++compared;
  }
  // case.yaml, probes.json, bodies.json, probes.csv, bodies.csv, interface.csv, particles.pvd
  // and the 7 frames.
  EXPECT_EQ(compared, 14);
}

}  // namespace

// In-process: stopped (as by Ctrl-C, after a chosen step) twice, once before the first periodic
// checkpoint and once between two, and continued each time; at 1 and at 2 threads.
class RestartIdentity : public ::testing::TestWithParam<int> {};

TEST_P(RestartIdentity, StoppedAndContinuedRunWritesTheSameBytes) {
  const int threads = GetParam();
  const fs::path dir = temp_dir("identity_" + std::to_string(threads));
  const Case c = load_case_from_string(kChannelCase, "restart_channel.yaml",
                                       {"threads=" + std::to_string(threads)});
  RunOptions ref;
  ref.outdir = dir / "uninterrupted";
  ASSERT_TRUE(run_case(c, ref).completed);

  long steps = 0, stop_at = 0;
  RunOptions o;
  o.outdir = dir / "continued";
  o.on_progress = [&](const Progress& p) { steps = p.steps; };
  o.stop_requested = [&] { return steps == stop_at; };
  stop_at = 37;
  RunResult r = run_case(c, o);
  ASSERT_TRUE(r.interrupted) << r.message;
  EXPECT_NE(r.message.find("interrupted at t = 0.037 s (step 37)"), std::string::npos) << r.message;
  EXPECT_NE(read(o.outdir / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  o.restart = true;
  stop_at = 230;
  r = run_case(c, o);
  ASSERT_TRUE(r.interrupted) << r.message;
  EXPECT_NE(r.message.find("(step 230)"), std::string::npos) << r.message;
  stop_at = -1;
  r = run_case(c, o);
  ASSERT_TRUE(r.completed) << r.message;
  expect_same_outputs(ref.outdir, o.outdir);
  omp_set_num_threads(1);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Threads, RestartIdentity, ::testing::Values(1, 2));

namespace {

/// A JSON text's syntax (RFC 8259), enough to tell a whole file from a torn one.
class JsonCheck {
 public:
  explicit JsonCheck(const std::string& s) : s_(s) {}
  bool whole() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    ws();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  bool string() {
    if (!eat('"')) return false;
    while (i_ < s_.size() && s_[i_] != '"') i_ += s_[i_] == '\\' ? 2 : 1;
    return i_ < s_.size() && s_[i_++] == '"';
  }
  bool value() {
    ws();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      ++i_;
      const char close = c == '{' ? '}' : ']';
      if (eat(close)) return true;
      do {
        if (c == '{' && !(string() && eat(':'))) return false;
        if (!value()) return false;
      } while (eat(','));
      return eat(close);
    }
    if (c == '"') return string();
    for (const char* word : {"true", "false", "null"})
      if (s_.compare(i_, std::strlen(word), word) == 0) return i_ += std::strlen(word), true;
    const std::size_t start = i_;
    while (i_ < s_.size() && std::strchr("+-0123456789.eE", s_[i_])) ++i_;
    return i_ > start;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

/// Every file of a run's folder is whole: CSV lines all have the header's column count (a CSV
/// is appended to, so a kill during an append may leave its last row partly written; that row
/// is left out of the check, as a restart cuts it off; io/atomic_file.hpp), JSON parses, VTU/PVD end with their closing tag, case.yaml loads, the
/// checkpoint passes its own checks. Temporary files of an interrupted atomic write may stand
/// beside them (the next run removes them); their number is returned.
int expect_whole_files(const fs::path& dir) {
  int temps = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    const std::string name = p.filename().string(), text = read(p);
    if (name.find(".tmp.") != std::string::npos) {
      ++temps;
      continue;
    }
    const std::string ext = p.extension().string();
    if (ext == ".csv") {
      if (text.find('\n') == std::string::npos) {
        ADD_FAILURE() << p << " has no whole header line";
        continue;
      }
      std::istringstream lines(text.substr(0, text.rfind('\n') + 1));
      std::string line;
      std::getline(lines, line);
      const auto columns = std::count(line.begin(), line.end(), ',');
      int bad = 0;
      for (int n = 2; std::getline(lines, line); ++n)
        if (std::count(line.begin(), line.end(), ',') != columns && bad++ == 0)
          ADD_FAILURE() << p << " line " << n << " has another column count than the header";
    } else if (ext == ".json") {
      EXPECT_TRUE(JsonCheck(text).whole()) << p << " is not whole JSON";
    } else if (ext == ".vtu" || ext == ".pvd") {
      EXPECT_EQ(text.rfind("<?xml", 0), 0u) << p;
      EXPECT_TRUE(text.size() > 11 && text.compare(text.size() - 11, 11, "</VTKFile>\n") == 0)
          << p << " lacks its closing tag";
    } else if (name == "case.yaml") {
      EXPECT_NO_THROW(load_case(p.string())) << p;
    } else if (name == kCheckpointFile) {
      EXPECT_NO_THROW(io::read_checkpoint_file(p)) << p;
    } else if (name != "log.txt") {
      ADD_FAILURE() << "unexpected file " << p;
    }
  }
  return temps;
}

/// Starts `hywave run` on its own (output to `log`), single-threaded. Under the sanitizers
/// (make sanitize) the children it starts skip LeakSanitizer's exit check: on Debian 12's GCC 12
/// LeakSanitizer read a bogus dynamic-TLS range ("DTLS 9 at 0x49b2-0x400005ab4") in the last
/// restarted run of RestartCrash and crashed ("Tracer caught signal 11") after the run had
/// completed, also with the threaded multigrid cycle and BEM product reverted. This test is about
/// whole files and identical outputs; the restart path's leaks stay checked by RestartIdentity
/// (in the test process) and by RestartRefusal's hywave runs.
pid_t launch(const std::string& args, const fs::path& log) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string no_leak_check =
      asan ? std::string("ASAN_OPTIONS=") + asan + ":detect_leaks=0 " : std::string();
  const std::string cmd = std::string("exec env OMP_NUM_THREADS=1 ") + no_leak_check +
                          HYWAVE_CLI + " run " + args + " > " + log.string() + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

// The hywave program killed with SIGKILL at seeded pseudo-random moments, after a first stop by
// SIGTERM: after every kill each file is whole; --restart goes on from the last checkpoint, and
// the final outputs are those of the run that was never interrupted. A run killed before its
// first checkpoint cannot be restarted, and says so.
TEST(RestartCrash, KilledAtRandomMomentsLeavesWholeFilesAndContinuesToTheSameOutputs) {
  const fs::path dir = temp_dir("kill");
  std::string text = kChannelCase;
  text.replace(text.find("checkpoint_interval: 0.1"), 24, "checkpoint_interval: 0.05");
  const std::string c = write_case(dir, "channel.yaml", text);
  const fs::path ref = dir / "uninterrupted", out = dir / "killed", log = dir / "log.txt";
  const auto t0 = std::chrono::steady_clock::now();
  int status = wait_status(launch(c + " -o " + ref.string(), log));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(log);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double c_output_share = 0.05 / 0.3;  // output_interval / time.end

  // Killed while it starts: no checkpoint yet, so --restart is refused with a message.
  const fs::path early = dir / "early";
  pid_t pid = launch(c + " -o " + early.string(), log);
  usleep(20000);
  kill(pid, SIGKILL);
  wait_status(pid);
  if (fs::exists(early)) expect_whole_files(early);
  if (!fs::exists(early / kCheckpointFile)) {
    status = wait_status(launch(c + " -o " + early.string() + " --restart", log));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << read(log);
    EXPECT_NE(read(log).find("no checkpoint to restart from"), std::string::npos) << read(log);
  }

  // SIGTERM once the run is stepping: exit 130 and a line saying how to resume.
  pid = launch(c + " -o " + out.string(), log);
  for (int k = 0; k < 400 && !fs::exists(out / "frames" / "particles_000001.vtu"); ++k)
    usleep(10000);
  kill(pid, SIGTERM);
  status = wait_status(pid);
  ASSERT_TRUE(WIFEXITED(status)) << read(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << read(log);
  const std::string stop = read(log);
  EXPECT_NE(stop.find("; resume with: " + std::string(HYWAVE_CLI) + " run " + c + " -o " +
                      out.string() + " --restart\n"),
            std::string::npos)
      << stop;
  EXPECT_EQ(expect_whole_files(out), 0);

  // SIGKILL restarted runs: first one while it starts up and restores the outputs, then four
  // each once it has written a frame past the last kill's outputs, after a seeded delay of up
  // to about one frame's wall time (inside a step, a frame's writing or a checkpoint's), so
  // every kill lands somewhere else in the run. Each restart goes back to the last checkpoint.
  std::mt19937 rng(20261213);
  const double frame_s = run_s * c_output_share;  // wall time of one output interval
  std::uniform_real_distribution<double> start_delay(0.02, 0.15), frame_delay(0.0, frame_s);
  auto time_on_disk = [&] {  // the last probe row's t (probes.csv is flushed at each frame)
    const std::string rows = read(out / "probes.csv");
    if (rows.size() < 2) return 0.0;
    const auto last = rows.rfind('\n', rows.size() - 2);
    return std::stod(rows.substr(last + 1, rows.find(',', last) - last - 1));
  };
  int kills = 0;
  std::string moments;
  for (int round = 0; round < 5; ++round) {
    ASSERT_TRUE(fs::exists(out / kCheckpointFile));
    const double reached = time_on_disk();
    pid = launch(c + " -o " + out.string() + " --restart", log);
    double wait_s = start_delay(rng);
    if (round > 0) {
      for (int k = 0; k < 6000 && time_on_disk() <= reached + 1e-9; ++k) usleep(5000);
      wait_s = frame_delay(rng);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    kill(pid, SIGKILL);
    status = wait_status(pid);
    if (WIFEXITED(status)) {  // it finished first
      ASSERT_EQ(WEXITSTATUS(status), 0) << read(log);
      moments += " (finished first)";
      break;
    }
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    ++kills;
    const int temps = expect_whole_files(out);
    moments += fmt::format("\n  {} {:.3f} s after {}: t = {:.3f} s on disk{}", kills, wait_s,
                           round ? "a new frame" : "the launch", time_on_disk(),
                           temps ? fmt::format(", {} temporary file(s) left", temps) : "");
  }
  std::printf("uninterrupted run %.2f s; SIGKILL%s\n", run_s, moments.c_str());
  EXPECT_GE(kills, 4);
  // On to the end, from wherever the last kill left it; a run killed after its final
  // checkpoint (written after everything else) has nothing left to do, and says so.
  status = wait_status(launch(c + " -o " + out.string() + " --restart", log));
  ASSERT_TRUE(WIFEXITED(status)) << read(log);
  if (WEXITSTATUS(status) == 2)
    EXPECT_NE(read(log).find("nothing to continue"), std::string::npos) << read(log);
  else
    ASSERT_EQ(WEXITSTATUS(status), 0) << read(log);
  EXPECT_EQ(expect_whole_files(out), 0) << "the last run left temporary files";
  expect_same_outputs(ref, out);
  fs::remove_all(dir);
}

namespace {

using Cli = hywave::test_support::CommandResult;

/// `hywave run` with these arguments.
Cli run_cli(const std::string& args) {
  return hywave::test_support::run_command(std::string(HYWAVE_CLI) + " run " + args);
}

const char* kSmallCase =
    "name: small\n"
    "spacing: 0.02\n"
    "time: {end: 0.05, output_interval: 0.02, probe_interval: 0.01}\n"
    "geometry:\n"
    "  fluid: [{rectangle: {x: [0.0, 0.2], z: [0.0, 0.2]}}]\n"
    "  walls: [{points: [[0.0, 0.4], [0.0, 0.0], [0.6, 0.0], [0.6, 0.4]]}]\n"
    "probes: [{name: front, kind: front}]\n";

}  // namespace

TEST(RestartRefusal, EveryRestartThatCannotContinueIsRefusedAndWritesNothing) {
  const fs::path dir = temp_dir("refusal");
  const std::string c = write_case(dir, "small.yaml", kSmallCase);
  const fs::path out = dir / "out";
  const std::string o = c + " -o " + out.string();

  Cli r = run_cli(o + " --restart");  // nothing there yet
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(out.string() + "/checkpoint.bin: no checkpoint to restart from; run "
                                         "without --restart to start afresh"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));

  ASSERT_EQ(run_cli(o).code, 0);
  const auto before = folder_files(out);
  auto unchanged = [&] {
    const auto now = folder_files(out);
    EXPECT_TRUE(now == before) << "a refused restart changed the folder";
  };
  r = run_cli(o + " --restart");  // completed, and the end time not extended
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the checkpoint is at t = 0.05 s (step 50), not before time.end = "
                          "0.05 s: nothing to continue; give a later --end-time"),
            std::string::npos)
      << r.output;
  r = run_cli(o + " --restart --force");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("excludes"), std::string::npos) << r.output;
  r = run_cli(o + " --restart --end-time 0.08 --set time.cfl=0.1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the checkpoint is of another case than the one given (line "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("cfl: 0.2' in the checkpoint and '  cfl: 0.1' now"), std::string::npos)
      << r.output;
  unchanged();

  // Damaged checkpoints.
  const fs::path ck = out / kCheckpointFile;
  const std::string good = read(ck);
  auto refused_with = [&](const std::string& bytes, const std::string& what) {
    std::ofstream(ck, std::ios::binary) << bytes;
    const Cli x = run_cli(o + " --restart --end-time 0.08");
    EXPECT_EQ(x.code, 2) << x.output;
    EXPECT_NE(x.output.find(what), std::string::npos) << x.output;
  };
  std::string flipped = good;
  flipped[good.size() - 100] ^= 1;
  refused_with(flipped, "checkpoint is damaged (its checksum does not match)");
  refused_with(good.substr(0, good.size() / 2), "checkpoint is truncated or damaged");
  std::string version = good;
  version[8] = 99;
  refused_with(version, "checkpoint of format version 99, this hywave reads version");
  refused_with("", "not a hywave checkpoint");
  {  // a whole checkpoint written by another hywave version (same length, hash recomputed)
    const std::string v = HYWAVE_VERSION;
    io::CheckpointWriter as_stored;  // the version as the run section stores it
    as_stored.string(v);
    const std::string pattern(as_stored.data());
    const std::size_t at = good.find(pattern, io::kCheckpointHeaderSize);
    ASSERT_NE(at, std::string::npos);
    std::string other = good;
    const std::size_t last = at + pattern.size() - 1;
    other[last] = other[last] == '9' ? '8' : '9';
    const std::string older = other.substr(at + pattern.size() - v.size(), v.size());
    // The header's last field is the payload's hash.
    io::CheckpointWriter hash;
    hash.u64(io::fnv1a64(std::string_view(other).substr(io::kCheckpointHeaderSize)));
    other.replace(io::kCheckpointHeaderSize - 8, 8, hash.data());
    refused_with(other, fmt::format("the checkpoint was written by hywave {}, this is hywave {}: "
                                    "a continued run would not be the same",
                                    older, v));
  }
  std::ofstream(ck, std::ios::binary) << good;
  // An output changed after the checkpoint.
  const std::string probes = read(out / "probes.csv");
  std::ofstream(out / "probes.csv", std::ios::binary) << probes.substr(0, probes.size() - 5);
  r = run_cli(o + " --restart --end-time 0.08");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("probes.csv: holds "), std::string::npos) << r.output;
  std::string altered = probes;
  altered[altered.find('\n') + 1] = '9';
  std::ofstream(out / "probes.csv", std::ios::binary) << altered;
  r = run_cli(o + " --restart --end-time 0.08");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("probes.csv: differs from what it held at the checkpoint"),
            std::string::npos)
      << r.output;
  std::ofstream(out / "probes.csv", std::ios::binary) << probes;
  unchanged();

  // A later end time extends the completed run: the old rows stay, new ones follow.
  r = run_cli(o + " --restart --end-time 0.08");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string longer = read(out / "probes.csv");
  EXPECT_EQ(longer.compare(0, probes.size(), probes), 0);
  EXPECT_GT(longer.size(), probes.size());
  EXPECT_NE(read(out / "summary.json").find("\"t_end\": 0.08"), std::string::npos);
  EXPECT_EQ(load_case((out / "case.yaml").string()).time.end, 0.08);
  // A fresh run into the folder starts over and replaces the checkpoint.
  r = run_cli(o);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read(out / "probes.csv"), probes);
  fs::remove_all(dir);
}
