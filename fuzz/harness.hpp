// What both fuzz harnesses check for one input: the loader either accepts the case or refuses
// it with InputError; any other exception escapes to libFuzzer (a crash), as do ASan and UBSan
// reports, a hang (-timeout) and memory beyond -rss_limit_mb. An accepted case must also
//  * resolve to YAML that loads again and resolves to the same text (hywave run writes it to
//    the output folder as case.yaml, so it must be a valid case), and
//  * when its lattice is small, give a simulation (particles, boundary elements, wave maker,
//    bodies) or an InputError from the geometry stage.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/case_loader.hpp"
#include "hywave/stepper/mps_simulation.hpp"

namespace hywave::fuzz {

/// Lattice points up to which an accepted case is also turned into a simulation (a few ms).
constexpr double kGenerateBelow = 4000;

[[noreturn]] inline void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "hywave fuzz: %s\n%s\n", what, detail.c_str());
  std::abort();
}

/// The overrides harness's input: a case file, a line "--set", then one override per line.
/// Without such a line the whole input is the case; an input starting with "--set" has an
/// empty case.
inline void split_case_and_overrides(const std::string& input, std::string& yaml,
                                     std::vector<std::string>& overrides) {
  const std::string marker = "--set\n";
  std::string rest;
  yaml = input;
  overrides.clear();
  if (input.compare(0, marker.size(), marker) == 0) {
    yaml.clear();
    rest = input.substr(marker.size());
  } else if (const std::size_t split = input.rfind("\n" + marker); split != std::string::npos) {
    yaml = input.substr(0, split + 1);
    rest = input.substr(split + 1 + marker.size());
  } else {
    return;
  }
  for (std::size_t pos = 0; pos < rest.size();) {
    const std::size_t end = rest.find('\n', pos);
    overrides.push_back(rest.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    pos = end == std::string::npos ? rest.size() : end + 1;
  }
}

/// The resolved case notes a paddle stroke derived from a wave height in a comment, which a
/// second resolution (from the stroke) no longer has; the values are the same.
inline std::string without_stroke_note(std::string yaml) {
  const std::string note = "  # from height ";
  for (std::size_t p; (p = yaml.find(note)) != std::string::npos;)
    yaml.erase(p, yaml.find('\n', p) - p);
  return yaml;
}

inline void exercise(const std::string& yaml, const std::vector<std::string>& overrides) {
  Case c;
  try {
    c = load_case_from_string(yaml, "fuzz.yaml", overrides);
  } catch (const InputError& e) {
    if (e.message().empty()) fail("InputError without a message", e.what());
    return;
  }
  const std::string resolved = without_stroke_note(resolved_case_yaml(c));
  try {
    const std::string again = resolved_case_yaml(load_case_from_string(resolved, "resolved"));
    if (again != resolved)
      fail("resolved case changes when loaded again", resolved + "\n---\n" + again);
  } catch (const InputError& e) {
    fail("resolved case does not load", std::string(e.what()) + "\n---\n" + resolved);
  }
  if (geometry::lattice_points_scanned(c) <= kGenerateBelow) {
    // What `hywave check` and `hywave run` do next: build the particles, the lower region's
    // boundary elements, the wave maker and the bodies, and find the first neighbours.
    try {
      const MpsSimulation sim(c);
    } catch (const InputError&) {
    }
  }
}

}  // namespace hywave::fuzz
