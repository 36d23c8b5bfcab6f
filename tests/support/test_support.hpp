// Helpers the test tiers share: scratch folders, whole-file reads, running the CLI, and the
// check of a case-loader refusal (FILE:LINE: key: message).
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hywave/errors.hpp"
#include "hywave/io/case_loader.hpp"

namespace hywave::test_support {

/// A path in the temporary folder unique to this process ("hywave_<prefix>_<name>_<pid>"),
/// emptied: nothing exists there on return.
inline std::filesystem::path scratch_path(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() /
      ("hywave_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

/// scratch_path, created as an empty folder.
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d = scratch_path(prefix, name);
  std::filesystem::create_directories(d);
  return d;
}

/// The whole file, byte for byte ("" when it cannot be opened).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct CommandResult {
  int code;            ///< exit status, -1 when killed by a signal
  std::string output;  ///< stdout and stderr together
};

/// Runs the command line through the shell with one OpenMP thread, capturing its output.
inline CommandResult run_command(const std::string& command) {
  const std::string cmd = "OMP_NUM_THREADS=1 " + command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// What a refused case must report.
struct LoadError {
  std::string file;  ///< "" to leave the file unchecked (an override names "--set", say)
  int line;
  std::string key;
  std::string message;  ///< must occur in the message
};

/// Loading `text` (as file case.yaml, with the --set overrides) must throw InputError naming
/// want's file (unless empty), line and key, with want.message in its message.
inline void expect_load_error(const std::string& text, const std::vector<std::string>& overrides,
                              const LoadError& want) {
  try {
    load_case_from_string(text, "case.yaml", overrides);
    ADD_FAILURE() << "no error; expected " << want.key << ": " << want.message << "\n" << text;
  } catch (const InputError& e) {
    if (!want.file.empty()) EXPECT_EQ(e.file(), want.file) << e.what();
    EXPECT_EQ(e.line(), want.line) << e.what();
    EXPECT_EQ(e.key(), want.key) << e.what();
    EXPECT_NE(e.message().find(want.message), std::string::npos) << e.what();
  }
}

}  // namespace hywave::test_support
