// Loading and validating a case file (YAML). Every key is checked once, here:
// unknown keys, wrong types and impossible values raise InputError "FILE:LINE: key: what",
// with the nearest valid key suggested for a typo.
#pragma once
#include <string>
#include <vector>

#include "hywave/io/case.hpp"

namespace hywave {

/// Load `path`, apply `overrides` ("key.path=value", YAML value syntax, list items by index:
/// "probes.0.x=1.5") before validation, and return the validated case. Throws InputError.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from YAML text; `file_label` names it in messages.
Case load_case_from_string(const std::string& yaml_text, const std::string& file_label,
                           const std::vector<std::string>& overrides = {});

/// The resolved case (every default filled in) as YAML text that load_case accepts again.
std::string resolved_case_yaml(const Case& c);

/// Every key path the loader accepts, e.g. "time.dt", "geometry.walls[].points": mappings
/// ("time"), their keys, and list items written "[]". Generated from the reader itself.
std::vector<std::string> known_case_keys();

}  // namespace hywave
