// Unit tests of io/case_loader: values and defaults of a valid case, the location (file, line,
// key) and wording of each class of error, overrides, the resolved-YAML round trip, the key
// list, and a mutation fuzz that must only ever raise InputError.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "hywave/errors.hpp"
#include "hywave/io/case_loader.hpp"
#include "support/test_support.hpp"

namespace hywave {
namespace {

// Line numbers below refer to this text (line 1 is "name: dam").
const std::string kValid =
    "name: dam\n"                                         // 1
    "spacing: 0.02\n"                                     // 2
    "time:\n"                                             // 3
    "  end: 2.0\n"                                        // 4
    "  output_interval: 0.1\n"                            // 5
    "pressure:\n"                                         // 6
    "  negative: allow\n"                                 // 7
    "  max_iterations: 500\n"                             // 8
    "geometry:\n"                                         // 9
    "  fluid:\n"                                          // 10
    "    - rectangle: {x: [0, 1], z: [0, 2]}\n"           // 11
    "    - polygon: [[2, 0], [3, 0], [2.5, 1]]\n"         // 12
    "      velocity: [0.5, -0.25]\n"                      // 13
    "  walls:\n"                                          // 14
    "    - points: [[0, 3], [0, 0], [4, 0], [4, 3]]\n"    // 15
    "      solid_side: right\n"                           // 16
    "    - points: [[5, 0], [6, 0], [6, 1]]\n"            // 17
    "      closed: true\n"                                // 18
    "      layers: 3\n"                                   // 19
    "probes:\n"                                           // 20
    "  - {name: p_wall, kind: pressure, x: 4, z: 0.1}\n"  // 21
    "  - {name: h1, kind: elevation, x: 2}\n"             // 22
    "  - {name: front, kind: front}\n"                    // 23
    "limits:\n"                                           // 24
    "  domain: {x: [-1, 5], z: [-1, 10]}\n";              // 25

Case load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_case_from_string(text, "case.yaml", overrides);
}

/// Replaces the first occurrence of `from` in kValid by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

using Expected = test_support::LoadError;

void expect_error(const std::string& text, const std::vector<std::string>& overrides,
                  const Expected& want) {
  test_support::expect_load_error(text, overrides, want);
}

void expect_error(const std::string& text, const Expected& want) { expect_error(text, {}, want); }

// ---- valid input -----------------------------------------------------------------------------

TEST(CaseLoader, ValidCaseValues) {
  const Case c = load(kValid);
  EXPECT_EQ(c.source_file, "case.yaml");
  EXPECT_EQ(c.name, "dam");
  EXPECT_DOUBLE_EQ(c.spacing, 0.02);
  EXPECT_DOUBLE_EQ(c.time.end, 2.0);
  EXPECT_DOUBLE_EQ(c.time.output_interval, 0.1);
  EXPECT_EQ(c.pressure.negative, "allow");
  EXPECT_EQ(c.pressure.max_iterations, 500);

  ASSERT_EQ(c.fluid_blocks.size(), 2u);
  const FluidBlock& r = c.fluid_blocks[0];
  EXPECT_EQ(r.shape, "rectangle");
  EXPECT_EQ(r.line, 11);
  const std::vector<Vec2> corners{{0, 0}, {1, 0}, {1, 2}, {0, 2}};  // counter-clockwise
  EXPECT_EQ(r.polygon, corners);
  EXPECT_EQ(r.velocity, Vec2(0, 0));
  const FluidBlock& p = c.fluid_blocks[1];
  EXPECT_EQ(p.shape, "polygon");
  EXPECT_EQ(p.line, 12);
  const std::vector<Vec2> tri{{2, 0}, {3, 0}, {2.5, 1}};
  EXPECT_EQ(p.polygon, tri);
  EXPECT_EQ(p.velocity, Vec2(0.5, -0.25));

  ASSERT_EQ(c.walls.size(), 2u);
  EXPECT_EQ(c.walls[0].points.size(), 4u);
  EXPECT_EQ(c.walls[0].solid_side, "right");
  EXPECT_FALSE(c.walls[0].closed);
  EXPECT_EQ(c.walls[0].layers, 0);
  EXPECT_EQ(c.walls[0].line, 15);
  EXPECT_TRUE(c.walls[1].closed);
  EXPECT_EQ(c.walls[1].solid_side, "auto");
  EXPECT_EQ(c.walls[1].layers, 3);
  EXPECT_EQ(c.walls[1].line, 17);

  ASSERT_EQ(c.probes.size(), 3u);
  EXPECT_EQ(c.probes[0].name, "p_wall");
  EXPECT_EQ(c.probes[0].kind, "pressure");
  EXPECT_DOUBLE_EQ(c.probes[0].x, 4.0);
  EXPECT_DOUBLE_EQ(c.probes[0].z, 0.1);
  EXPECT_EQ(c.probes[1].kind, "elevation");
  EXPECT_DOUBLE_EQ(c.probes[1].x, 2.0);
  EXPECT_EQ(c.probes[2].kind, "front");

  EXPECT_DOUBLE_EQ(c.limits.x_min, -1);
  EXPECT_DOUBLE_EQ(c.limits.x_max, 5);
  EXPECT_DOUBLE_EQ(c.limits.z_min, -1);
  EXPECT_DOUBLE_EQ(c.limits.z_max, 10);
}

TEST(CaseLoader, DefaultsFilledIn) {
  const Case c = load_case_from_string(
      "spacing: 0.01\ntime: {end: 1}\ngeometry: {fluid: [{rectangle: {x: [0, 1], z: [0, 1]}}]}\n",
      "cases/minimal.yaml");
  EXPECT_EQ(c.name, "minimal");  // file stem
  EXPECT_EQ(c.description, "");
  EXPECT_EQ(c.gravity, 9.81);
  EXPECT_EQ(c.threads, 0);
  EXPECT_EQ(c.fluid.density, 1000.0);
  EXPECT_EQ(c.fluid.kinematic_viscosity, 1e-6);
  EXPECT_EQ(c.mps.re_number_density, 3.1);
  EXPECT_EQ(c.mps.re_laplacian, 3.1);
  EXPECT_EQ(c.mps.surface_threshold, 0.97);
  EXPECT_EQ(c.mps.surface_detection, "number_density");
  EXPECT_EQ(c.mps.surface_neighbor_ratio, 0.85);
  EXPECT_EQ(c.mps.collision_distance, 0.5);
  EXPECT_EQ(c.mps.collision_restitution, 0.2);
  EXPECT_EQ(c.pressure.solver, "auto");
  EXPECT_EQ(c.pressure.tolerance, 1e-8);
  EXPECT_EQ(c.pressure.max_iterations, 2000);
  EXPECT_EQ(c.pressure.relaxation, 0.05);
  EXPECT_EQ(c.pressure.source, "mixed");
  EXPECT_EQ(c.pressure.compressibility, 1e-8);
  EXPECT_EQ(c.pressure.negative, "clamp");
  EXPECT_EQ(c.time.dt, 0.0);
  EXPECT_EQ(c.time.dt_max, 1e-3);
  EXPECT_EQ(c.time.cfl, 0.2);
  EXPECT_EQ(c.time.output_interval, 0.05);
  EXPECT_EQ(c.time.probe_interval, 0.01);
  EXPECT_TRUE(c.walls.empty());
  EXPECT_TRUE(c.probes.empty());
  EXPECT_EQ(c.limits.max_lost_fraction, 0.01);
  EXPECT_EQ(c.limits.x_min, 0.0);
  EXPECT_EQ(c.limits.x_max, 0.0);
}

TEST(CaseLoader, LoadsFromFile) {
  const auto path = std::filesystem::temp_directory_path() / "hywave_test_case_loader.yaml";
  {
    std::ofstream out(path);
    out << kValid;
  }
  const Case c = load_case(path.string(), {"time.end=3"});
  std::filesystem::remove(path);
  EXPECT_EQ(c.source_file, path.string());
  EXPECT_EQ(c.time.end, 3.0);
}

// ---- errors ----------------------------------------------------------------------------------

TEST(CaseLoaderErrors, UnknownKeySuggestsNearest) {
  expect_error(
      edited("  output_interval: 0.1", "  output_intervall: 0.1"),
      {"case.yaml", 5, "time.output_intervall", "unknown key; did you mean 'output_interval'?"});
  expect_error(edited("name: dam", "nmae: dam"), {"case.yaml", 1, "nmae", "did you mean 'name'?"});
}

TEST(CaseLoaderErrors, MisspeltRequiredKeyIsReportedAsMisspelt) {
  expect_error(edited("geometry:", "geomtry:"),
               {"case.yaml", 9, "geomtry", "unknown key; did you mean 'geometry'?"});
  expect_error(edited("  end: 2.0", "  edn: 2.0"),
               {"case.yaml", 4, "time.edn", "unknown key; did you mean 'end'?"});
  // A valid key near the missing one is not taken for a misspelling.
  expect_error(edited("{x: [0, 1], z: [0, 2]}", "{z: [0, 2]}"),
               {"case.yaml", 11, "geometry.fluid[0].rectangle.x", "required key missing"});
}

TEST(CaseLoaderErrors, UnknownKeyFarFromAnyListsValidKeys) {
  try {
    load(edited("  end: 2.0", "  end: 2.0\n  banana: 1"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.key(), "time.banana");
    EXPECT_EQ(e.message().find("did you mean"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("output_interval"), std::string::npos) << e.what();
  }
}

TEST(CaseLoaderErrors, WrongType) {
  expect_error(edited("  end: 2.0", "  end: abc"),
               {"case.yaml", 4, "time.end", "expected a number, got 'abc'"});
  expect_error(edited("  end: 2.0", "  end: [1, 2]"),
               {"case.yaml", 4, "time.end", "expected a number, got a list"});
  expect_error(edited("  max_iterations: 500", "  max_iterations: 2.5"),
               {"case.yaml", 8, "pressure.max_iterations", "expected an integer, got '2.5'"});
  expect_error(
      edited("    - rectangle: {x: [0, 1], z: [0, 2]}", "    - rectangle: {x: [0, q], z: [0, 2]}"),
      {"case.yaml", 11, "geometry.fluid[0].rectangle.x[1]", "expected a number"});
  expect_error(edited("      closed: true", "      closed: maybe"),
               {"case.yaml", 18, "geometry.walls[1].closed", "expected true or false"});
  expect_error(edited("time:\n  end: 2.0\n  output_interval: 0.1\n", "time: 5\n"),
               {"case.yaml", 3, "time", "expected a mapping"});
}

TEST(CaseLoaderErrors, NonFiniteRejected) {
  expect_error(edited("  end: 2.0", "  end: .inf"), {"case.yaml", 4, "time.end", "must be finite"});
  expect_error(edited("  end: 2.0", "  end: .nan"), {"case.yaml", 4, "time.end", "must be finite"});
  expect_error(edited("  end: 2.0", "  end: 1e999"),
               {"case.yaml", 4, "time.end", "must be finite"});
}

TEST(CaseLoaderErrors, OutOfRange) {
  expect_error(edited("spacing: 0.02", "spacing: -1"),
               {"case.yaml", 2, "spacing", "must be > 0 (got -1)"});
  expect_error(edited("spacing: 0.02", "spacing: 0.02\nmps: {surface_threshold: 1}"),
               {"case.yaml", 3, "mps.surface_threshold", "must be in (0, 1) (got 1)"});
  expect_error(edited("spacing: 0.02", "spacing: 0.02\nmps: {surface_neighbor_ratio: 0}"),
               {"case.yaml", 3, "mps.surface_neighbor_ratio", "must be in (0, 1] (got 0)"});
  expect_error(edited("spacing: 0.02", "spacing: 0.02\nmps: {surface_detection: count}"),
               {"case.yaml", 3, "mps.surface_detection", "number_density, neighbor_count"});
  expect_error(edited("  end: 2.0", "  end: 2.0\n  dt: 3"),
               {"case.yaml", 5, "time.dt", "must be <= time.end"});
  expect_error(edited("      layers: 3", "      layers: -1"),
               {"case.yaml", 19, "geometry.walls[1].layers", "must be >= 0 (got -1)"});
  expect_error(edited("{x: [0, 1], z: [0, 2]}", "{x: [1, 0], z: [0, 2]}"),
               {"case.yaml", 11, "geometry.fluid[0].rectangle.x", "must be increasing"});
}

TEST(CaseLoaderErrors, MissingRequired) {
  expect_error(edited("spacing: 0.02\n", ""), {"case.yaml", 1, "spacing", "required key missing"});
  expect_error(edited("  end: 2.0\n", ""), {"case.yaml", 4, "time.end", "required key missing"});
  expect_error(edited("  - {name: h1, kind: elevation, x: 2}", "  - {name: h1, kind: elevation}"),
               {"case.yaml", 22, "probes[1].x", "required key missing"});
  expect_error(edited("  - {name: front, kind: front}", "  - {name: front, kind: front, x: 1}"),
               {"case.yaml", 23, "probes[2].x", "not allowed"});
  expect_error(edited("    - polygon: [[2, 0], [3, 0], [2.5, 1]]\n      velocity: [0.5, -0.25]\n",
                      "    - {velocity: [1, 0]}\n"),
               {"case.yaml", 12, "geometry.fluid[1]", "required key missing"});
}

TEST(CaseLoaderErrors, BadEnum) {
  expect_error(edited("  negative: allow", "  negative: zero"),
               {"case.yaml", 7, "pressure.negative", "expected one of: clamp, allow"});
  expect_error(
      edited("  negative: allow", "  solver: magic"),
      {"case.yaml", 7, "pressure.solver",
       "expected one of: auto, bicgstab_amg, bicgstab_jacobi, cg_amg, cg_jacobi, gmres_amg, "
       "gmres_jacobi"});
  expect_error(edited("kind: front}", "kind: speed}"),
               {"case.yaml", 23, "probes[2].kind", "expected one of: pressure, elevation, front"});
}

TEST(CaseLoaderErrors, PeriodicMeanFlowFilterNeedsAWaveMaker) {
  const std::string channel =
      "spacing: 0.01\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 2.0, depth: 0.5}}\n"
      "hybrid: true\n"
      "interface: {mean_flow_filter: periodic}\n";
  expect_error(channel, {"case.yaml", 5, "interface", "no wave maker"});
  EXPECT_NO_THROW(load(channel + "wavemaker: {period: 1.0, amplitude: 0.02}\n"));
}

// A hybrid interface between lattice rows would leave the interface group without its row (only
// dummies), so the run would be an MPS tank on a fixed floor: refused, with the depths that fit.
TEST(CaseLoaderErrors, InterfaceDepthMustBeAWholeNumberOfSpacings) {
  const std::string channel =
      "spacing: 0.02\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 2.0, depth: 0.5}}\n"
      "hybrid: true\n"
      "interface: {depth: 0.15}\n";
  expect_error(channel, {"case.yaml", 4, "hybrid", "whole number of spacings (0.02 m)"});
  expect_error(channel, {"case.yaml", 4, "hybrid", "use 0.14 or 0.16 m"});
  EXPECT_NO_THROW(load(channel, {"interface.depth=0.16"}));
  EXPECT_NO_THROW(load(channel, {"spacing=0.01"}));
}

TEST(CaseLoaderErrors, ProbeNames) {
  expect_error(edited("name: h1,", "name: p_wall,"),
               {"case.yaml", 22, "probes[1].name", "duplicate probe name 'p_wall'"});
  expect_error(edited("name: h1,", "name: 1h,"), {"case.yaml", 22, "probes[1].name", "must be"});
  expect_error(edited("name: h1,", "name: t,"), {"case.yaml", 22, "probes[1].name", "reserved"});
}

TEST(CaseLoaderErrors, BadPolygon) {
  expect_error(edited("[[2, 0], [3, 0], [2.5, 1]]", "[[0, 0], [1, 1], [1, 0], [0, 1]]"),
               {"case.yaml", 12, "geometry.fluid[1].polygon", "self-intersecting"});
  expect_error(edited("[[2, 0], [3, 0], [2.5, 1]]", "[[0, 0], [1, 0], [2, 0]]"),
               {"case.yaml", 12, "geometry.fluid[1].polygon", "self-intersecting"});
  expect_error(edited("[[2, 0], [3, 0], [2.5, 1]]", "[[0, 0], [1, 0]]"),
               {"case.yaml", 12, "geometry.fluid[1].polygon", "at least 3"});
  // Simple but non-convex: accepted.
  EXPECT_NO_THROW(
      load(edited("[[2, 0], [3, 0], [2.5, 1]]", "[[0, 0], [2, 0], [1, 0.5], [2, 1], [0, 1]]")));
}

TEST(CaseLoaderErrors, BadWall) {
  expect_error(edited("[[5, 0], [6, 0], [6, 1]]", "[[5, 0], [5, 0], [6, 1]]"),
               {"case.yaml", 17, "geometry.walls[1].points", "coincide"});
  expect_error(edited("[[5, 0], [6, 0], [6, 1]]", "[[5, 0]]"),
               {"case.yaml", 17, "geometry.walls[1].points", "at least 2"});
}

TEST(CaseLoaderErrors, DuplicateKey) {
  expect_error(edited("spacing: 0.02", "spacing: 0.02\nspacing: 0.03"),
               {"case.yaml", 3, "spacing", "duplicate key"});
}

TEST(CaseLoaderErrors, YamlSyntaxError) {
  try {
    load(edited("  end: 2.0", "  end: [2.0"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "case.yaml");
    EXPECT_EQ(e.key(), "");
    EXPECT_GE(e.line(), 4) << e.what();
    EXPECT_FALSE(e.message().empty());
  }
  expect_error("a: 1\nb: [1, 2\nc: {d: }}\n", {"case.yaml", 3, "", ""});
}

TEST(CaseLoaderErrors, MissingFile) {
  try {
    load_case("/nonexistent/dir/case.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/case.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
    EXPECT_EQ(e.message(), "cannot open file");
  }
}

TEST(CaseLoaderErrors, EmptyAndNonMapDocuments) {
  expect_error("", {"case.yaml", 0, "spacing", "required key missing"});
  expect_error("- 1\n- 2\n", {"case.yaml", 1, "", "expected a mapping"});
  expect_error("just text\n", {"case.yaml", 1, "", "expected a mapping"});
}

// ---- overrides -------------------------------------------------------------------------------

TEST(CaseLoaderOverrides, SetValues) {
  const Case c = load(kValid, {"time.end=5", "probes.0.x=2", "geometry.walls.1.layers=4",
                               "geometry.walls.0.closed=true", "gravity=0",
                               "geometry.fluid.0.velocity=[1, 2]", "description=a b c"});
  EXPECT_EQ(c.time.end, 5.0);
  EXPECT_EQ(c.probes[0].x, 2.0);
  EXPECT_EQ(c.walls[1].layers, 4);
  EXPECT_TRUE(c.walls[0].closed);
  EXPECT_EQ(c.gravity, 0.0);
  EXPECT_EQ(c.fluid_blocks[0].velocity, Vec2(1, 2));
  EXPECT_EQ(c.description, "a b c");
}

TEST(CaseLoaderOverrides, CreatesKeysAndMaps) {
  const Case c = load(edited("limits:\n  domain: {x: [-1, 5], z: [-1, 10]}\n", ""),
                      {"limits.domain={x: [0, 1], z: [0, 2]}", "mps.re_laplacian=3.5"});
  EXPECT_EQ(c.limits.x_max, 1.0);
  EXPECT_EQ(c.limits.z_max, 2.0);
  EXPECT_EQ(c.mps.re_laplacian, 3.5);
}

TEST(CaseLoaderOverrides, BuildAnEmptyFile) {
  const Case c = load(
      "", {"spacing=0.1", "time.end=1", "geometry.fluid=[{rectangle: {x: [0, 1], z: [0, 1]}}]"});
  EXPECT_EQ(c.spacing, 0.1);
  ASSERT_EQ(c.fluid_blocks.size(), 1u);
  EXPECT_EQ(c.fluid_blocks[0].line, 0);  // from an override: no line in the file
  expect_error("", {"spacing=0.1", "time.end=1"}, {"--set", 0, "geometry", "required key missing"});
}

TEST(CaseLoaderOverrides, ErrorsNameTheOverride) {
  expect_error(kValid, {"time.end=abc"}, {"--set", 0, "time.end", "expected a number, got 'abc'"});
  expect_error(kValid, {"time.end=-2"}, {"--set", 0, "time.end", "must be > 0"});
  expect_error(kValid, {"time.ennd=2"}, {"--set", 0, "time.ennd", "did you mean 'end'?"});
  expect_error(kValid, {"probes.5.x=1"},
               {"--set", 0, "probes.5.x", "index 5 out of range (3 items)"});
  expect_error(kValid, {"probes.a.x=1"}, {"--set", 0, "probes.a.x", "index"});
  expect_error(kValid, {"time.end"}, {"--set", 0, "time.end", "expected key=value"});
  expect_error(kValid, {"=3"}, {"--set", 0, "=3", "expected key=value"});
  expect_error(kValid, {"time..end=3"}, {"--set", 0, "time..end", "empty key segment"});
  expect_error(kValid, {"spacing.x=3"}, {"--set", 0, "spacing.x", "single value"});
  expect_error(kValid, {"time.end=[1"}, {"--set", 0, "time.end", "cannot parse value"});
}

// ---- round trip and keys ---------------------------------------------------------------------

void expect_same(const Case& a, const Case& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.spacing, b.spacing);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.fluid.density, b.fluid.density);
  EXPECT_EQ(a.fluid.kinematic_viscosity, b.fluid.kinematic_viscosity);
  EXPECT_EQ(a.mps.re_number_density, b.mps.re_number_density);
  EXPECT_EQ(a.mps.re_laplacian, b.mps.re_laplacian);
  EXPECT_EQ(a.mps.surface_threshold, b.mps.surface_threshold);
  EXPECT_EQ(a.mps.surface_detection, b.mps.surface_detection);
  EXPECT_EQ(a.mps.surface_neighbor_ratio, b.mps.surface_neighbor_ratio);
  EXPECT_EQ(a.mps.collision_distance, b.mps.collision_distance);
  EXPECT_EQ(a.mps.collision_restitution, b.mps.collision_restitution);
  EXPECT_EQ(a.pressure.solver, b.pressure.solver);
  EXPECT_EQ(a.pressure.tolerance, b.pressure.tolerance);
  EXPECT_EQ(a.pressure.max_iterations, b.pressure.max_iterations);
  EXPECT_EQ(a.pressure.relaxation, b.pressure.relaxation);
  EXPECT_EQ(a.pressure.compressibility, b.pressure.compressibility);
  EXPECT_EQ(a.pressure.negative, b.pressure.negative);
  EXPECT_EQ(a.time.end, b.time.end);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.dt_max, b.time.dt_max);
  EXPECT_EQ(a.time.cfl, b.time.cfl);
  EXPECT_EQ(a.time.output_interval, b.time.output_interval);
  EXPECT_EQ(a.time.probe_interval, b.time.probe_interval);
  ASSERT_EQ(a.fluid_blocks.size(), b.fluid_blocks.size());
  for (std::size_t i = 0; i < a.fluid_blocks.size(); ++i) {
    EXPECT_EQ(a.fluid_blocks[i].shape, b.fluid_blocks[i].shape);
    EXPECT_EQ(a.fluid_blocks[i].polygon, b.fluid_blocks[i].polygon);
    EXPECT_EQ(a.fluid_blocks[i].velocity, b.fluid_blocks[i].velocity);
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    EXPECT_EQ(a.walls[i].points, b.walls[i].points);
    EXPECT_EQ(a.walls[i].closed, b.walls[i].closed);
    EXPECT_EQ(a.walls[i].solid_side, b.walls[i].solid_side);
    EXPECT_EQ(a.walls[i].layers, b.walls[i].layers);
  }
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    EXPECT_EQ(a.probes[i].name, b.probes[i].name);
    EXPECT_EQ(a.probes[i].kind, b.probes[i].kind);
    EXPECT_EQ(a.probes[i].x, b.probes[i].x);
    EXPECT_EQ(a.probes[i].z, b.probes[i].z);
  }
  EXPECT_EQ(a.limits.max_lost_fraction, b.limits.max_lost_fraction);
  EXPECT_EQ(a.limits.x_min, b.limits.x_min);
  EXPECT_EQ(a.limits.x_max, b.limits.x_max);
  EXPECT_EQ(a.limits.z_min, b.limits.z_min);
  EXPECT_EQ(a.limits.z_max, b.limits.z_max);
}

TEST(CaseLoaderRoundTrip, ResolvedYamlReproducesCase) {
  // Awkward doubles and text, to test exact round trip and quoting.
  const Case a =
      load(kValid, {"spacing=0.1234567890123456789", "gravity=9.80665",
                    "fluid.kinematic_viscosity=1.0034e-6", "time.end=0.3",
                    "description='yes: [not a list] # or a comment'", "name='123'", "threads=4"});
  const std::string yaml = resolved_case_yaml(a);
  const Case b = load(yaml);
  expect_same(a, b);
  EXPECT_EQ(b.description, "yes: [not a list] # or a comment");
  EXPECT_EQ(b.name, "123");
  // Every default is written out.
  for (const char* key : {"re_laplacian:", "dt_max:", "collision_restitution:", "layers:",
                          "max_lost_fraction:", "domain:", "rectangle:"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  // And the resolved text is stable.
  EXPECT_EQ(resolved_case_yaml(b), yaml);
}

TEST(CaseLoaderRoundTrip, DefaultsOnly) {
  const Case a = load(
      "spacing: 0.01\ntime: {end: 1}\ngeometry: {fluid: [{polygon: [[0, 0], [1, 0], [0, 1]]}]}\n");
  expect_same(a, load(resolved_case_yaml(a)));
}

TEST(CaseLoaderKeys, KnownKeys) {
  const std::vector<std::string> keys = known_case_keys();
  for (const char* k : {"spacing", "time.dt", "geometry.fluid[].rectangle.x",
                        "geometry.fluid[].polygon", "geometry.walls[].points", "probes[].kind",
                        "limits.domain.x", "pressure.negative", "threads"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
  std::vector<std::string> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "duplicates";
  EXPECT_EQ(keys.size(), 150u);  // update when the schema grows (and document the new key)
}

TEST(CaseLoaderKeys, EveryKnownKeyIsWrittenByResolvedYaml) {
  // The resolved YAML of a case using every optional part mentions every leaf key name.
  // A channel case covers the parts a fluid-block case cannot have (channel, wave maker, gauges).
  const std::string channel =
      "spacing: 0.01\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 2.0, depth: 0.5,\n"
      "                     standing_wave: {amplitude: 0.01, mode: 2}}}\n"
      "hybrid: true\n"
      "wavemaker: {period: 1.0, amplitude: 0.02}\n"
      "gauges: {from: 0.5, to: 1.5}\n"
      "bodies:\n"
      "  - {name: hull, rectangle: {x: [0.9, 1.1], z: [-0.05, 0.05]}, density: 500,\n"
      "     motion: {roll: forced}, forced: {roll: {amplitude: 0.1, period: 1}},\n"
      "     initial: {offset: [0, 0.01]},\n"
      "     moorings: [{attachment: [0.9, 0], anchor: [0.5, 0], stiffness: 1}]}\n"
      "  - {rectangle: {x: [1.4, 1.6], z: [-0.05, 0.05]}, mass: 10}\n";
  // ... and a flap with an absorbing zone covers the paddle's and the absorber's keys.
  const std::string flap =
      "spacing: 0.01\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 5.0, depth: 0.3}}\n"
      "wavemaker: {type: flap, period: 1.0, height: 0.02, hinge_depth: 0.2}\n"
      "absorber: {}\n";
  // ... and a piston its second-order switch.
  const std::string piston =
      "spacing: 0.01\n"
      "time: {end: 1.0}\n"
      "geometry: {channel: {length: 5.0, depth: 0.3}}\n"
      "wavemaker: {type: piston, period: 1.5, height: 0.02, second_order: true}\n";
  const std::string yaml = resolved_case_yaml(load(kValid)) +
                           resolved_case_yaml(load_case_from_string(channel, "channel.yaml")) +
                           resolved_case_yaml(load_case_from_string(flap, "flap.yaml")) +
                           resolved_case_yaml(load_case_from_string(piston, "piston.yaml"));
  for (const std::string& key : known_case_keys()) {
    const std::string leaf = key.substr(key.find_last_of(".]") + 1);
    if (leaf == "polygon" || leaf == "rectangle") continue;  // one of the two per block
    EXPECT_NE(yaml.find(leaf + ":"), std::string::npos) << key;
  }
}

// ---- robustness ------------------------------------------------------------------------------

std::string mutate(std::string s, std::mt19937& rng) {
  static const std::string kChars = ":-[]{},#&*!|>'\"%@`?\n\t  .0123456789eEaz_~";
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n)(rng); };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t pos = pick(s.size() - 1);
    switch (pick(5)) {
      case 0:  // delete a run
        s.erase(pos, 1 + pick(8));
        break;
      case 1:  // insert a special character
        s.insert(pos, 1, kChars[pick(kChars.size() - 1)]);
        break;
      case 2:  // replace a character
        s[pos] = kChars[pick(kChars.size() - 1)];
        break;
      case 3: {  // duplicate a chunk
        const std::string chunk = s.substr(pos, 1 + pick(40));
        s.insert(pick(s.size() - 1), chunk);
        break;
      }
      case 4:  // random byte
        s[pos] = static_cast<char>(pick(255));
        break;
      default:  // shift indentation of a line
        s.insert(s.rfind('\n', pos) == std::string::npos ? 0 : s.rfind('\n', pos) + 1, " ");
        break;
    }
  }
  return s;
}

TEST(CaseLoaderRobustness, MutatedInputOnlyRaisesInputError) {
  std::mt19937 rng(12345);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 600; ++i) {
    const std::string text = mutate(kValid, rng);
    try {
      load(text);
      ++accepted;
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_FALSE(e.message().empty());
      EXPECT_GE(e.line(), 0);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "non-InputError exception: " << e.what() << "\n--- input:\n" << text;
    }
  }
  EXPECT_GT(rejected, 100);  // the mutations do break things
  EXPECT_GT(accepted, 0);
}

TEST(CaseLoaderRobustness, SelfReferencingAliasesAndDeepNesting) {
  const std::string head = "spacing: 0.02\ntime: {end: 1}\n";
  expect_error(head + "geometry: &g {fluid: *g}\n",
               {"case.yaml", 3, "geometry.fluid", "expected a list, got a mapping"});
  expect_error(head + "geometry: {fluid: &f [*f]}\n",
               {"case.yaml", 3, "geometry.fluid[0]", "expected a mapping"});
  expect_error(kValid, {"geometry.fluid=&f [*f]"},
               {"--set", 0, "geometry.fluid[0]", "expected a mapping"});
  EXPECT_THROW(load("spacing: " + std::string(5000, '[') + std::string(5000, ']') + "\n"),
               InputError);
}

TEST(CaseLoaderRobustness, RandomOverridesOnlyRaiseInputError) {
  std::mt19937 rng(777);
  const std::vector<std::string> paths{"time.end",
                                       "probes.0",
                                       "probes.9.x",
                                       "geometry.fluid.0",
                                       "geometry.walls.1.points",
                                       "limits.domain.x",
                                       "mps",
                                       "geometry",
                                       "spacing.a.b",
                                       "probes.0.name",
                                       ""};
  const std::vector<std::string> values{"",       "1",        "-1",     "[",    "[1, 2]",
                                        "{a: 1}", "~",        "nan",    "true", "[[0,0],[1,1]]",
                                        "'x'",    "{x: [0]}", "&a [*a]"};
  for (int i = 0; i < 300; ++i) {
    std::string o = paths[rng() % paths.size()];
    if (rng() % 8 != 0) o += "=" + values[rng() % values.size()];
    try {
      load(kValid, {o});
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "non-InputError exception for '" << o << "': " << e.what();
    }
  }
}

}  // namespace
}  // namespace hywave
