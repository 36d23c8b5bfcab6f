// Typed errors of the library. Only the CLI's main() turns them into messages and exit codes.
#pragma once
#include <stdexcept>
#include <string>

namespace hywave {

/// Bad input: a case file or override that cannot be accepted. Formatted "FILE:LINE: key: what".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, std::string message)
      : std::runtime_error(format(file, line, key, message)),
        file_(std::move(file)), line_(line), key_(std::move(key)), message_(std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when the error has no line
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& message);
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

/// A simulation that cannot go on: NaN, too many particles lost, a solver that failed.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that could not be read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hywave
