// FNV-1a, 64 bit (Fowler, Noll, Vo): the checksum of checkpoints and of the CSV outputs they
// record. It is a running hash: fnv1a64(b, fnv1a64(a)) == fnv1a64(a + b).
#pragma once
#include <cstdint>
#include <string_view>

namespace hywave::io {

inline constexpr std::uint64_t kFnv1a64Offset = 1469598103934665603ULL;

/// FNV-1a of `data`, continuing from the hash `h` of what came before it.
inline std::uint64_t fnv1a64(std::string_view data, std::uint64_t h = kFnv1a64Offset) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace hywave::io
