#include "hywave/errors.hpp"

#include <fmt/format.h>

namespace hywave {

std::string InputError::format(const std::string& file, int line, const std::string& key,
                               const std::string& message) {
  const std::string where = line > 0 ? fmt::format("{}:{}", file, line) : file;
  return key.empty() ? fmt::format("{}: {}", where, message)
                     : fmt::format("{}: {}: {}", where, key, message);
}

}  // namespace hywave
