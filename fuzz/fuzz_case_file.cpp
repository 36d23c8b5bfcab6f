// libFuzzer harness: the input bytes are a case file (scripts/fuzz.sh; harness.hpp says what
// is checked).
#include <cstddef>
#include <cstdint>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hywave::fuzz::exercise(std::string(reinterpret_cast<const char*>(data), size), {});
  return 0;
}
