// libFuzzer harness for --set overrides: the input is a case file, then a line "--set", then
// one override "key.path=value" per line, as `hywave run CASE --set ...` passes them
// (split_case_and_overrides; harness.hpp says what is checked).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string yaml;
  std::vector<std::string> overrides;
  hywave::fuzz::split_case_and_overrides(std::string(reinterpret_cast<const char*>(data), size),
                                         yaml, overrides);
  hywave::fuzz::exercise(yaml, overrides);
  return 0;
}
