// Case loader: parses the YAML case file, applies --set overrides to the tree, reads every key
// through the schema reader (the schema is the read_* functions below; the same code run dry
// lists the known keys), checks the geometry, and writes the resolved case back as YAML.
#include "hywave/io/case_loader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <numbers>
#include <sstream>

#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/geometry/polygon.hpp"
#include "hywave/io/schema_reader.hpp"
#include "hywave/io/vtu_writer.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/wavemakers/linear_theory.hpp"
#include "hywave/wavemakers/second_order.hpp"

namespace hywave {

namespace {

using io_detail::at_least;
using io_detail::between;
using io_detail::format_number;
using io_detail::greater_than;
using io_detail::MapReader;
using io_detail::SourceContext;

const std::vector<std::string> kNegativePressure{"clamp", "allow"};
const std::vector<std::string> kPressureSources{"mixed", "number_density"};
const std::vector<std::string> kShifting{"none", "fickian"};
const std::vector<std::string> kSurfaceDetection{"number_density", "neighbor_count"};
const std::vector<std::string> kPressureGradients{"symmetric", "minimum", "corrected_minimum"};
const std::vector<std::string> kSolidSides{"auto", "left", "right"};
const std::vector<std::string> kProbeKinds{"pressure", "elevation", "front"};

// Sizes beyond which a case is refused rather than run: each guards a loop or an allocation
// whose size the case file sets (docs/case-format.md, "Limits").
constexpr int kMaxThreads = 1024;
constexpr double kMaxSteps = 1e9;          ///< lower bound of time.end / step
constexpr double kMaxFrames = 1e6;         ///< time.end / time.output_interval
constexpr double kMaxProbeSamples = 1e8;   ///< time.end / time.probe_interval

// ---- geometry checks -------------------------------------------------------------------------

int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}

/// p is collinear with a-b; true when it lies within the segment.
bool within(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.z, b.z) <= p.z &&
         p.z <= std::max(a.z, b.z);
}

/// Closed segments a-b and c-d share at least one point.
bool segments_touch(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) ||
         (o3 == 0 && within(c, d, a)) || (o4 == 0 && within(c, d, b));
}

/// Empty when `p` is a simple polygon with non-zero area; otherwise what is wrong with it.
std::string polygon_problem(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p[i] == p[(i + 1) % n]) {
      return fmt::format("vertices {} and {} coincide", i, (i + 1) % n);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
    if (orientation(a, b, c) == 0 && dot(a - b, c - b) > 0.0) {
      return fmt::format("self-intersecting: edges at vertex {} fold back on each other",
                         (i + 1) % n);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_touch(p[i], p[i + 1], p[j], p[(j + 1) % n])) {
        return fmt::format("self-intersecting: edge {} crosses edge {}", i, j);
      }
    }
  }
  double area2 = 0.0, extent = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += cross(p[i], p[(i + 1) % n]);
    extent = std::max({extent, std::abs(p[i].x - p[0].x), std::abs(p[i].z - p[0].z)});
  }
  if (std::abs(area2) <= 1e-14 * extent * extent) return "has zero area";
  return "";
}

// ---- the schema ------------------------------------------------------------------------------

/// A required [lo, hi] pair with lo < hi.
Vec2 read_interval(MapReader& r, const std::string& key) {
  const bool present = r.has(key);
  if (r.dry_run()) return {0.0, 1.0};
  if (!present) r.fail_missing(key);
  const Vec2 v = r.pair(key, {});
  if (!(v.x < v.z)) {
    r.fail(key, fmt::format("must be increasing (got [{}, {}])", format_number(v.x),
                            format_number(v.z)));
  }
  return v;
}

void read_fluid_properties(MapReader& r, FluidProperties& f) {
  f.density = r.number("density", f.density, greater_than(0.0));
  f.kinematic_viscosity = r.number("kinematic_viscosity", f.kinematic_viscosity, at_least(0.0));
  r.finish();
}

void read_mps(MapReader& r, MpsParameters& m) {
  m.re_number_density =
      r.number("re_number_density", m.re_number_density, between(1.0, false, 6.0, false));
  m.re_laplacian = r.number("re_laplacian", m.re_laplacian, between(1.0, false, 8.0, false));
  m.surface_threshold =
      r.number("surface_threshold", m.surface_threshold, between(0.0, false, 1.0, false));
  m.surface_detection = r.choice("surface_detection", m.surface_detection, kSurfaceDetection);
  m.surface_neighbor_ratio = r.number("surface_neighbor_ratio", m.surface_neighbor_ratio,
                                      between(0.0, false, 1.0, true));
  m.collision_distance =
      r.number("collision_distance", m.collision_distance, between(0.0, true, 1.0, false));
  m.collision_restitution =
      r.number("collision_restitution", m.collision_restitution, between(0.0, true, 1.0, true));
  m.pressure_gradient = r.choice("pressure_gradient", m.pressure_gradient, kPressureGradients);
  m.shifting = r.choice("shifting", m.shifting, kShifting);
  m.shifting_coefficient =
      r.number("shifting_coefficient", m.shifting_coefficient, between(0.0, true, 0.5, true));
  r.finish();
}

void read_pressure(MapReader& r, PressureParameters& p) {
  p.solver = r.choice("solver", p.solver, pressure::pressure_solver_names());
  p.source = r.choice("source", p.source, kPressureSources);
  p.tolerance = r.number("tolerance", p.tolerance, between(0.0, false, 0.1, false));
  p.max_iterations = r.integer("max_iterations", p.max_iterations, 1);
  p.amg_min_rows = r.integer("amg_min_rows", p.amg_min_rows, 0);
  p.amg_reuse = r.integer("amg_reuse", p.amg_reuse, 1);
  p.relaxation = r.number("relaxation", p.relaxation, between(0.0, false, 1.0, true));
  p.near_surface_density =
      r.choice("near_surface_density", p.near_surface_density, {"both", "compression"});
  p.compressibility = r.number("compressibility", p.compressibility, at_least(0.0));
  p.negative = r.choice("negative", p.negative, kNegativePressure);
  r.finish();
}

void read_time(MapReader& r, TimeParameters& t) {
  t.end = r.required_number("end", greater_than(0.0));
  t.dt = r.number("dt", t.dt, at_least(0.0));
  t.dt_max = r.number("dt_max", t.dt_max, greater_than(0.0));
  t.gravity_ramp = r.number("gravity_ramp", t.gravity_ramp, at_least(0.0));
  t.settle = r.number("settle", t.settle, at_least(0.0));
  t.settle_damping = r.number("settle_damping", t.settle_damping, at_least(0.0));
  t.cfl = r.number("cfl", t.cfl, between(0.0, false, 1.0, true));
  t.pressure_cfl = r.number("pressure_cfl", t.pressure_cfl, between(0.0, true, 1.0, true));
  t.output_interval = r.number("output_interval", t.output_interval, greater_than(0.0));
  t.probe_interval = r.number("probe_interval", t.probe_interval, greater_than(0.0));
  t.checkpoint_interval = r.number("checkpoint_interval", t.checkpoint_interval, at_least(0.0));
  r.finish();
  if (r.dry_run()) return;
  if (t.dt > t.end) {
    r.fail("dt", fmt::format("must be <= time.end (got {} > {})", format_number(t.dt),
                             format_number(t.end)));
  }
  // A step below the rounding of the time could never reach time.end; long before that the run
  // would take years. The adaptive step is at most dt_max, so end / dt_max steps at least.
  const double step = t.dt > 0.0 ? t.dt : t.dt_max;
  if (t.end / step > kMaxSteps)
    r.fail(t.dt > 0.0 ? "dt" : "dt_max",
           fmt::format("time.end / {} = {:.3g} steps, more than {:.0e}", format_number(step),
                       t.end / step, kMaxSteps));
  if (t.end / t.output_interval > kMaxFrames)
    r.fail("output_interval", fmt::format("time.end / output_interval = {:.3g} frames, more than "
                                          "{:.0e}",
                                          t.end / t.output_interval, kMaxFrames));
  if (t.end / t.probe_interval > kMaxProbeSamples)
    r.fail("probe_interval", fmt::format("time.end / probe_interval = {:.3g} samples, more than "
                                         "{:.0e}",
                                         t.end / t.probe_interval, kMaxProbeSamples));
}

/// An outline given either as `rectangle: {x: [x0, x1], z: [z0, z1]}` or as a list of points
/// under `polygon_key` (fluid blocks, body hulls).
struct OutlineKeys {
  std::string polygon_key;
  std::optional<std::vector<Vec2>> rectangle, polygon;  ///< a rectangle as its 4 corners

  /// Declares and reads both keys of the mapping.
  static OutlineKeys read(MapReader& r, const std::string& polygon_key) {
    OutlineKeys o{polygon_key, {}, {}};
    if (std::optional<MapReader> rect = r.map("rectangle")) {
      const Vec2 x = read_interval(*rect, "x");
      const Vec2 z = read_interval(*rect, "z");
      rect->finish();
      o.rectangle = std::vector<Vec2>{{x.x, z.x}, {x.z, z.x}, {x.z, z.z}, {x.x, z.z}};
    }
    o.polygon = r.optional_points(polygon_key, 3);
    return o;
  }

  /// The outline, after r.finish(); InputError unless exactly one form is given and a polygon
  /// is simple with non-zero area.
  std::vector<Vec2> resolve(MapReader& r) const {
    if (rectangle && polygon)
      r.fail(polygon_key, "give either 'rectangle' or '" + polygon_key + "', not both");
    if (!rectangle && !polygon)
      r.fail("", "required key missing: give 'rectangle' or '" + polygon_key + "'");
    if (rectangle) return *rectangle;
    const std::string problem = polygon_problem(*polygon);
    if (!problem.empty()) r.fail(polygon_key, problem);
    return *polygon;
  }
};

FluidBlock read_fluid_block(MapReader& r) {
  FluidBlock b;
  const OutlineKeys outline = OutlineKeys::read(r, "polygon");
  b.velocity = r.pair("velocity", b.velocity);
  r.finish();
  if (r.dry_run()) return b;
  b.line = r.line();
  b.polygon = outline.resolve(r);
  b.shape = outline.rectangle ? "rectangle" : "polygon";
  return b;
}

WallSpec read_wall(MapReader& r) {
  WallSpec w;
  w.points = r.points("points", 2);
  w.closed = r.boolean("closed", w.closed);
  w.solid_side = r.choice("solid_side", w.solid_side, kSolidSides);
  w.layers = r.integer("layers", w.layers, 0);
  r.finish();
  if (r.dry_run()) return w;
  w.line = r.line();
  for (std::size_t i = 0; i + 1 < w.points.size(); ++i) {
    if (w.points[i] == w.points[i + 1]) {
      r.fail("points", fmt::format("points {} and {} coincide", i, i + 1));
    }
  }
  if (w.closed) {
    if (w.points.size() < 3) r.fail("points", "a closed wall needs at least 3 points");
    if (w.points.front() == w.points.back()) {
      r.fail("points", "first and last point coincide; closed: true already joins them");
    }
  }
  return w;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

ProbeSpec read_probe(MapReader& r) {
  ProbeSpec p;
  p.name = r.required_string("name");
  p.kind = r.choice("kind", "", kProbeKinds);
  const std::optional<double> x = r.optional_number("x");
  const std::optional<double> z = r.optional_number("z");
  r.finish();
  if (r.dry_run()) return p;
  if (!is_identifier(p.name)) {
    r.fail("name", "must be a name of letters, digits and '_', not starting with a digit");
  }
  if (p.name == "t") r.fail("name", "'t' is reserved for the time column");
  const bool needs_x = p.kind != "front", needs_z = p.kind == "pressure";
  const auto check = [&](const char* key, const std::optional<double>& value, bool needed) {
    if (needed && !value) r.fail_missing(key);
    if (!needed && value) r.fail(key, "not allowed for kind '" + p.kind + "'");
  };
  check("x", x, needs_x);
  check("z", z, needs_z);
  p.x = x.value_or(0.0);
  p.z = z.value_or(0.0);
  return p;
}

const std::vector<std::string> kSmoothings{"binomial", "savitzky_golay", "running_average", "none"};
const std::vector<std::string> kWaveMakerTypes{"plunger", "piston", "flap"};

void read_channel(MapReader& r, ChannelSpec& ch) {
  ch.enabled = true;
  ch.length = r.required_number("length", greater_than(0.0));
  ch.depth = r.required_number("depth", greater_than(0.0));
  ch.wall_height = r.number("wall_height", ch.wall_height, greater_than(0.0));
  if (auto sw = r.map("standing_wave")) {
    ch.standing_amplitude = sw->required_number("amplitude", at_least(0.0));
    ch.standing_mode = sw->integer("mode", ch.standing_mode, 1);
    sw->finish();
  }
  r.finish();
  if (!r.dry_run() && ch.standing_amplitude >= ch.wall_height)
    r.fail("standing_wave", "the initial wave crest must stay below the end walls' top");
}

void read_interface(MapReader& r, InterfaceSpec& in) {
  in.depth = r.number("depth", in.depth, greater_than(0.0));
  in.smoothing = r.choice("smoothing", in.smoothing, kSmoothings);
  in.smoothing_width = r.integer("smoothing_width", in.smoothing_width, 1);
  in.coupling = r.choice("coupling", in.coupling, {"implicit", "explicit"});
  in.relaxation_time = r.number("relaxation_time", in.relaxation_time, at_least(0.0));
  in.relaxation = r.choice("relaxation", in.relaxation, {"ends", "everywhere", "slow"});
  in.relaxation_length = r.number("relaxation_length", in.relaxation_length, greater_than(0.0));
  in.relaxation_volume = r.choice("relaxation_volume", in.relaxation_volume, {"conserved", "free"});
  in.dummy_velocity = r.choice("dummy_velocity", in.dummy_velocity, {"potential", "row"});
  in.short_wave_damping = r.boolean("short_wave_damping", in.short_wave_damping);
  in.bernoulli = r.choice("bernoulli", in.bernoulli, {"linear", "quadratic"});
  in.kinematics = r.choice("kinematics", in.kinematics, {"linear", "nonlinear"});
  in.mean_flow_time = r.number("mean_flow_time", in.mean_flow_time, at_least(0.0));
  in.mean_flow_filter =
      r.choice("mean_flow_filter", in.mean_flow_filter, {"auto", "exponential", "periodic"});
  r.finish();
  if (!r.dry_run() && in.smoothing_width % 2 == 0)
    r.fail("smoothing_width", fmt::format("must be odd (got {})", in.smoothing_width));
  if (!r.dry_run() && in.smoothing == "savitzky_golay" && in.smoothing_width < 5 &&
      in.smoothing_width != 1)
    r.fail("smoothing_width", "a quadratic Savitzky-Golay window needs at least 5 nodes (or 1)");
}

void read_wavemaker(MapReader& r, const Case& c, WaveMakerSpec& w) {
  w.enabled = true;
  w.type = r.choice("type", w.type, kWaveMakerTypes);
  w.period = r.required_number("period", greater_than(0.0));
  const std::optional<double> amplitude = r.optional_number("amplitude", at_least(0.0));
  w.ramp_periods = r.number("ramp_periods", w.ramp_periods, at_least(0.0));
  const std::optional<double> draft = r.optional_number("draft", greater_than(0.0));
  const std::optional<double> width = r.optional_number("width", greater_than(0.0));
  const std::optional<double> top = r.optional_number("top", greater_than(0.0));
  const std::optional<double> stroke = r.optional_number("stroke", greater_than(0.0));
  const std::optional<double> height = r.optional_number("height", greater_than(0.0));
  const std::optional<double> hinge = r.optional_number("hinge_depth", greater_than(0.0));
  w.second_order = r.boolean("second_order", w.second_order);
  r.finish();
  if (r.dry_run()) return;
  const bool plunger = w.type == "plunger";
  const auto only_for = [&](const char* key, bool present, bool allowed, const char* types) {
    if (present && !allowed)
      r.fail(key, fmt::format("not used by wavemaker.type {} (only by {})", w.type, types));
  };
  only_for("amplitude", amplitude.has_value(), plunger, "plunger");
  only_for("draft", draft.has_value(), plunger, "plunger");
  only_for("width", width.has_value(), plunger, "plunger");
  only_for("top", top.has_value(), plunger, "plunger");
  only_for("stroke", stroke.has_value(), !plunger, "piston and flap");
  only_for("height", height.has_value(), !plunger, "piston and flap");
  only_for("hinge_depth", hinge.has_value(), w.type == "flap", "flap");
  only_for("second_order", w.second_order, w.type == "piston", "piston");
  if (plunger) {
    if (!amplitude) r.fail_missing("amplitude");
    w.amplitude = *amplitude;
    w.draft = draft.value_or(w.draft);
    w.width = width.value_or(w.width);
    w.top = top.value_or(w.top);
    return;
  }
  if (!c.channel.enabled) r.fail("type", "a piston or flap wave maker needs geometry.channel");
  if (stroke && height) r.fail("height", "give either 'stroke' or 'height', not both");
  if (!stroke && !height) r.fail("", "required key missing: give 'stroke' or 'height'");
  const double h = c.channel.depth;
  w.hinge_depth = w.type == "flap" ? hinge.value_or(h) : h;
  if (w.hinge_depth > h * (1.0 + 1e-12))
    r.fail("hinge_depth", fmt::format("the hinge ({} m below the calm level) lies below the "
                                      "bottom (geometry.channel.depth = {} m)",
                                      format_number(w.hinge_depth), format_number(h)));
  const double kh =
      wavemakers::wavenumber(2.0 * std::numbers::pi / w.period, h, c.gravity) * h;
  const double ratio = w.type == "flap"
                           ? wavemakers::flap_height_to_stroke(kh, w.hinge_depth / h)
                           : wavemakers::piston_height_to_stroke(kh);
  w.height = height.value_or(0.0);
  w.stroke = stroke ? *stroke : *height / ratio;  // Biesel (wavemakers/linear_theory.hpp)
  if (!std::isfinite(w.stroke) || !(w.stroke > 0.0))
    r.fail("height", fmt::format("linear theory gives no finite paddle stroke for this height at "
                                 "kh = {:.4g} (period {} s, depth {} m); give 'stroke'",
                                 kh, format_number(w.period), format_number(h)));
  // Madsen's second-order motion, from the height the stroke makes by Biesel's transfer function
  // (wavemakers/second_order.hpp, eq. 1).
  if (w.second_order)
    w.second_order_amplitude = wavemakers::madsen_piston_amplitude(kh, ratio * w.stroke, h);
  // The paddle's largest excursion, at the top of the end wall.
  const double lever =
      w.type == "flap" ? (c.channel.wall_height + w.hinge_depth) / w.hinge_depth : 1.0;
  const double reach = 0.5 * w.stroke * lever + std::abs(w.second_order_amplitude);
  if (reach >= 0.25 * c.channel.length)
    r.fail(stroke ? "stroke" : "height",
           fmt::format("the paddle would travel {:.4g} m from its rest position, more than a "
                       "quarter of the channel (stroke {:.4g} m)",
                       reach, w.stroke));
}

void read_absorber(MapReader& r, const Case& c, AbsorberSpec& a) {
  a.enabled = true;
  const std::optional<double> length = r.optional_number("length", greater_than(0.0));
  const std::optional<double> strength = r.optional_number("strength", greater_than(0.0));
  r.finish();
  if (r.dry_run()) return;
  if (!c.channel.enabled) r.fail("", "an absorber needs geometry.channel (it sits at its right end)");
  if (!c.wavemaker.enabled && !(length && strength))
    r.fail(length ? "strength" : "length",
           "without a wave maker there is no period to take the defaults from: give "
           "absorber.length and absorber.strength");
  const double omega = c.wavemaker.enabled ? 2.0 * std::numbers::pi / c.wavemaker.period : 0.0;
  a.length = length ? *length
                    : 1.5 * wavemakers::wavelength(c.wavemaker.period, c.channel.depth, c.gravity);
  a.strength = strength.value_or(2.0 * omega);
  if (!std::isfinite(a.length) || !std::isfinite(a.strength))
    r.fail(length ? "strength" : "length",
           "the default from the wave maker's period is not finite; give absorber.length and "
           "absorber.strength");
  if (a.length > 0.5 * c.channel.length)
    r.fail(length ? "length" : "",
           fmt::format("the absorbing zone ({:.4g} m{}) is longer than half the channel "
                       "({:.4g} m); give a shorter absorber.length or a longer channel",
                       a.length, length ? "" : ", the default 1.5 wavelengths",
                       0.5 * c.channel.length));
}

const std::vector<std::string> kDofModes{"free", "fixed", "forced"};
const char* const kDofNames[3] = {"sway", "heave", "roll"};

MooringSpec read_mooring(MapReader& r) {
  MooringSpec m;
  m.attachment = r.pair("attachment", m.attachment);
  m.anchor = r.pair("anchor", m.anchor);
  m.stiffness = r.required_number("stiffness", at_least(0.0));
  m.pretension = r.number("pretension", m.pretension, at_least(0.0));
  m.damping = r.number("damping", m.damping, at_least(0.0));
  r.finish();
  if (!r.dry_run() && m.pretension > 0.0 && m.anchor.x == m.attachment.x)
    r.fail("pretension", "a horizontal line with pretension needs its anchor beside the "
                         "attachment point (anchor x differs from attachment x)");
  return m;
}

BodySpec read_body(MapReader& r, int index) {
  BodySpec b;
  b.name = r.string("name", fmt::format("body{}", index));
  const OutlineKeys outline = OutlineKeys::read(r, "hull");
  const std::optional<double> density = r.optional_number("density", greater_than(0.0));
  const std::optional<double> mass = r.optional_number("mass", greater_than(0.0));
  const bool has_cog = r.has("center_of_gravity");
  const Vec2 cog = r.pair("center_of_gravity", {});
  const std::optional<double> inertia = r.optional_number("inertia", greater_than(0.0));
  DofMotion* dofs[3] = {&b.sway, &b.heave, &b.roll};
  if (auto m = r.map("motion")) {
    for (int k = 0; k < 3; ++k) dofs[k]->mode = m->choice(kDofNames[k], "free", kDofModes);
    m->finish();
  }
  bool forced_given[3] = {false, false, false};
  if (auto f = r.map("forced")) {
    for (int k = 0; k < 3; ++k) {
      if (auto d = f->map(kDofNames[k])) {
        forced_given[k] = !r.dry_run();
        DofMotion& q = *dofs[k];
        q.amplitude = d->required_number("amplitude", {});
        q.period = d->required_number("period", greater_than(0.0));
        q.phase = d->number("phase", q.phase, {});
        q.ramp_periods = d->number("ramp_periods", q.ramp_periods, at_least(0.0));
        d->finish();
      }
    }
    f->finish();
  }
  if (auto init = r.map("initial")) {
    b.initial_offset = init->pair("offset", b.initial_offset);
    b.initial_angle = init->number("angle", b.initial_angle, between(-3.2, true, 3.2, true));
    init->finish();
  }
  r.list("moorings", false, [&](MapReader& m, int) { b.moorings.push_back(read_mooring(m)); });
  b.layers = r.integer("layers", b.layers, 0);
  b.added_mass_interval = r.integer("added_mass_interval", b.added_mass_interval, 1);
  r.finish();
  if (r.dry_run()) return b;
  b.line = r.line();
  b.hull = outline.resolve(r);
  for (int k = 0; k < 3; ++k) {
    if (dofs[k]->mode == "forced" && !forced_given[k])
      r.fail("forced", fmt::format("motion.{} is forced: give forced.{} (amplitude, period)",
                                   kDofNames[k], kDofNames[k]));
    if (dofs[k]->mode != "forced" && forced_given[k])
      r.fail("forced", fmt::format("forced.{} is given but motion.{} is {}", kDofNames[k],
                                   kDofNames[k], dofs[k]->mode));
  }
  // Mass properties: given, or those of a uniform body of the given density.
  const geometry::AreaProperties ap = geometry::area_properties(b.hull);
  if (density && mass) r.fail("mass", "give either 'density' or 'mass', not both");
  if (!density && !mass) r.fail("", "required key missing: give 'density' or 'mass'");
  b.density = density.value_or(0.0);
  b.mass = mass ? *mass : *density * ap.area;
  b.center_of_gravity = has_cog ? cog : ap.centroid;
  // A uniform body's inertia about its centroid, moved to the centre of gravity (parallel axes).
  b.inertia = inertia ? *inertia
                      : b.mass * (ap.polar_moment / ap.area + norm2(b.center_of_gravity - ap.centroid));
  // Extreme coordinates can overflow (or a tiny hull underflow) the area integrals.
  if (!(std::isfinite(b.mass) && b.mass > 0.0 && std::isfinite(b.inertia) && b.inertia > 0.0 &&
        std::isfinite(b.center_of_gravity.x) && std::isfinite(b.center_of_gravity.z)))
    r.fail("hull", fmt::format("the hull's mass properties are not finite and positive (area "
                               "{:.3g} m^2, mass {:.3g} kg/m, inertia {:.3g} kg m^2/m)",
                               ap.area, b.mass, b.inertia));
  return b;
}

void read_gauges(MapReader& r, GaugeArraySpec& g) {
  g.enabled = true;
  g.from = r.required_number("from", {});
  g.to = r.required_number("to", {});
  g.step = r.number("step", g.step, greater_than(0.0));
  r.finish();
  if (!r.dry_run() && g.to < g.from)
    r.fail("to", fmt::format("must not be less than from ({})", format_number(g.from)));
  if (!r.dry_run() && (g.to - g.from) / g.step > 100000)
    r.fail("step", "too many gauges (more than 100000)");
}

void read_output(MapReader& r, OutputSpec& o) {
  o.fields = r.string_list("fields", o.fields, io::vtu_field_names());
  o.compression = r.choice("compression", o.compression, {"zlib", "none"});
  r.finish();
}

void read_limits(MapReader& r, LimitParameters& l) {
  l.max_lost_fraction =
      r.number("max_lost_fraction", l.max_lost_fraction, between(0.0, true, 1.0, true));
  if (std::optional<MapReader> domain = r.map("domain")) {
    const Vec2 x = read_interval(*domain, "x");
    const Vec2 z = read_interval(*domain, "z");
    domain->finish();
    if (!r.dry_run()) l.x_min = x.x, l.x_max = x.z, l.z_min = z.x, l.z_max = z.z;
  }
  r.finish();
}

/// A body must lie in the particle region, clear of the other solids.
void check_body(MapReader& r, const Case& c, std::size_t index) {
  const BodySpec& b = c.bodies[index];
  const auto placed = geometry::placed_hull;
  auto box = [](const std::vector<Vec2>& h, Vec2& lo, Vec2& hi) {
    lo = hi = h[0];
    for (Vec2 p : h) {
      lo = {std::min(lo.x, p.x), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.z, p.z)};
    }
  };
  Vec2 lo, hi;
  box(placed(b), lo, hi);
  const double gap = 2.0 * c.spacing;
  if (c.channel.enabled) {
    const double floor = c.hybrid ? -c.interface.depth : -c.channel.depth;
    if (lo.x < gap || hi.x > c.channel.length - gap)
      r.fail("hull", fmt::format("the body spans x = [{:.4g}, {:.4g}] m; it must stay two spacings "
                                 "inside the channel's end walls (x = 0 and {:.4g} m)",
                                 lo.x, hi.x, c.channel.length));
    if (lo.z < floor + gap)
      r.fail("hull", fmt::format("the body reaches down to z = {:.4g} m, within two spacings of "
                                 "the {} at z = {:.4g} m",
                                 lo.z, c.hybrid ? "MPS/BEM interface" : "bottom", floor));
    const WaveMakerSpec& m = c.wavemaker;
    const double reach =
        m.type == "plunger" ? m.width
        : m.type == "flap"  ? 0.5 * m.stroke * (c.channel.wall_height + m.hinge_depth) / m.hinge_depth
                            : 0.5 * m.stroke;
    if (c.wavemaker.enabled && lo.x < reach + gap)
      r.fail("hull", fmt::format("the body (from x = {:.4g} m) overlaps the wave maker's reach "
                                 "(to x = {:.4g} m)",
                                 lo.x, reach + gap));
  }
  for (std::size_t j = 0; j < index; ++j) {
    if (c.bodies[j].name == b.name)
      r.fail("name", fmt::format("duplicate body name '{}' (also bodies[{}])", b.name, j));
    Vec2 lo2, hi2;
    box(placed(c.bodies[j]), lo2, hi2);
    if (lo.x < hi2.x + gap && lo2.x < hi.x + gap && lo.z < hi2.z + gap && lo2.z < hi.z + gap)
      r.fail("hull", fmt::format("body '{}' overlaps body '{}' (bounding boxes closer than two "
                                 "spacings)",
                                 b.name, c.bodies[j].name));
  }
  if (std::min(hi.x - lo.x, hi.z - lo.z) < 3.0 * c.spacing)
    r.fail("hull", fmt::format("the body is thinner than three particle spacings ({:.4g} m)",
                               3.0 * c.spacing));
}

/// Reads the whole case from `root`; in a dry run only declares the keys.
void read_case(MapReader& root, Case& c, const std::string& default_name) {
  c.name = root.string("name", default_name);
  c.description = root.string("description", "");
  c.spacing = root.required_number("spacing", greater_than(0.0));
  c.gravity = root.number("gravity", c.gravity, at_least(0.0));
  c.threads = root.integer("threads", c.threads, 0, kMaxThreads);
  if (auto r = root.map("fluid")) read_fluid_properties(*r, c.fluid);
  if (auto r = root.map("mps")) read_mps(*r, c.mps);
  if (auto r = root.map("pressure")) read_pressure(*r, c.pressure);
  std::optional<MapReader> time = root.map("time");
  if (!time && !root.dry_run()) root.fail_missing("time");
  read_time(*time, c.time);
  std::optional<MapReader> geometry = root.map("geometry");
  if (!geometry && !root.dry_run()) root.fail_missing("geometry");
  if (auto r = geometry->map("channel")) read_channel(*r, c.channel);
  geometry->list("fluid", !c.channel.enabled && !geometry->dry_run(),
                 [&](MapReader& r, int) { c.fluid_blocks.push_back(read_fluid_block(r)); });
  geometry->list("walls", false, [&](MapReader& r, int) { c.walls.push_back(read_wall(r)); });
  if (!geometry->dry_run() && c.channel.enabled && !c.fluid_blocks.empty())
    geometry->fail("fluid", "a channel fills itself with water; remove geometry.fluid");
  geometry->finish();
  c.hybrid = root.boolean("hybrid", c.hybrid);
  if (auto r = root.map("interface")) read_interface(*r, c.interface);
  if (!root.dry_run() && c.hybrid) {
    if (!c.channel.enabled) root.fail("hybrid", "a hybrid run needs geometry.channel");
    if (c.interface.depth >= c.channel.depth - 2.0 * c.spacing)
      root.fail("hybrid",
                fmt::format("interface.depth ({} m) must lie at least two spacings "
                            "above the bottom (geometry.channel.depth = {} m)",
                            format_number(c.interface.depth), format_number(c.channel.depth)));
    // The particles stand at (j + 1/2) l0: the interface row is the lattice row just below
    // z = -d only when d is a whole number of spacings. Otherwise the lattice has no row there,
    // the interface group holds dummies only and the run would silently be an MPS tank of
    // depth d on a fixed floor.
    const double layers = c.interface.depth / c.spacing;
    if (std::abs(layers - std::round(layers)) > 1e-6 * std::max(1.0, layers))
      root.fail("hybrid",
                fmt::format("interface.depth ({} m) must be a whole number of spacings ({} m), "
                            "so that the interface row stands on the particle lattice; it is "
                            "{:.4g} spacings (use {} or {} m)",
                            format_number(c.interface.depth), format_number(c.spacing), layers,
                            format_number(std::floor(layers) * c.spacing),
                            format_number(std::ceil(layers) * c.spacing)));
  }
  if (!root.dry_run() && c.hybrid && c.interface.coupling == "implicit" &&
      c.pressure.solver.starts_with("cg_"))
    root.fail("pressure", fmt::format("pressure.solver {0} needs a symmetric matrix, which the "
                                      "implicit MPS/BEM coupling (interface.coupling = implicit) "
                                      "does not give; use auto, gmres_{1} or bicgstab_{1}",
                                      c.pressure.solver, c.pressure.solver.substr(3)));
  if (!root.dry_run() && c.pressure.solver.ends_with("_amg") && !pressure::amg_available())
    root.fail("pressure", fmt::format("pressure.solver {} needs hypre, which this hywave was "
                                      "built without: install libhypre-dev (make deps does) and "
                                      "rebuild",
                                      c.pressure.solver));
  if (!root.dry_run() && c.channel.enabled) {
    const double bottom = c.hybrid ? c.interface.depth : c.channel.depth;
    if (c.channel.standing_amplitude > 0.5 * bottom)
      root.fail("geometry",
                fmt::format("geometry.channel.standing_wave.amplitude ({} m) must be "
                            "at most half the depth of the particle region ({} m)",
                            format_number(c.channel.standing_amplitude), format_number(bottom)));
  }
  if (!root.dry_run() && root.has("wavemaker") && !(c.gravity > 0.0))
    root.fail("gravity", "a wave maker makes gravity waves: gravity must be > 0");
  if (auto r = root.map("wavemaker")) read_wavemaker(*r, c, c.wavemaker);
  if (auto r = root.map("absorber")) read_absorber(*r, c, c.absorber);
  if (!root.dry_run() && c.hybrid && c.interface.mean_flow_filter == "periodic" &&
      !c.wavemaker.enabled)
    root.fail("interface",
              "interface.mean_flow_filter periodic averages over the wave maker's "
              "period, and this case has no wave maker; use exponential");
  if (!root.dry_run() && c.wavemaker.enabled && c.wavemaker.type == "plunger") {
    if (!c.channel.enabled) root.fail("wavemaker", "a wave maker needs geometry.channel");
    const double deepest = c.wavemaker.draft + c.wavemaker.amplitude;
    const double floor = c.hybrid ? c.interface.depth : c.channel.depth;
    if (deepest >= floor - c.spacing)
      root.fail("wavemaker", fmt::format("the wedge reaches z = -{:.4g} m at its lowest, too close "
                                         "to z = -{:.4g} m",
                                         deepest, floor));
    if (c.wavemaker.width >= c.channel.length / 2)
      root.fail("wavemaker", "the wedge is wider than half the channel");
  }
  root.list("bodies", false, [&](MapReader& r, int index) {
    c.bodies.push_back(read_body(r, index));
    if (!r.dry_run()) check_body(r, c, c.bodies.size() - 1);
  });
  if (auto r = root.map("gauges")) read_gauges(*r, c.gauges);
  root.list("probes", false, [&](MapReader& r, int) {
    ProbeSpec p = read_probe(r);
    if (!r.dry_run()) {
      for (std::size_t i = 0; i < c.probes.size(); ++i) {
        if (c.probes[i].name == p.name) {
          r.fail("name", fmt::format("duplicate probe name '{}' (also probes[{}])", p.name, i));
        }
      }
    }
    c.probes.push_back(p);
  });
  if (auto r = root.map("limits")) read_limits(*r, c.limits);
  if (auto r = root.map("output")) read_output(*r, c.output);
  root.finish();
  if (root.dry_run()) return;
  // Before anything is allocated: the lattice that generate_particles would scan.
  const double scanned = geometry::lattice_points_scanned(c);
  if (!std::isfinite(scanned))
    root.fail("spacing", fmt::format("the geometry reaches more than {:.0e} spacings ({} m) from "
                                     "the origin",
                                     geometry::kMaxLatticeIndex, format_number(c.spacing)));
  if (scanned > geometry::kMaxLatticePoints)
    root.fail("spacing", fmt::format("the initial lattice would span {:.3g} points at this "
                                     "spacing (at most {:.0e}); use a larger spacing or a smaller "
                                     "domain",
                                     scanned, geometry::kMaxLatticePoints));
}

// ---- parsing and overrides -------------------------------------------------------------------

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  }
}

bool parse_index(const std::string& s, std::size_t& index) {
  if (s.empty() || s.size() > 9) return false;
  if (!std::all_of(s.begin(), s.end(), [](unsigned char ch) { return std::isdigit(ch); })) {
    return false;
  }
  index = std::stoul(s);
  return true;
}

/// Applies "key.path=value" to the tree; new keys are created, list items are addressed by index.
void apply_override(YAML::Node& root, const std::string& text, SourceContext& ctx) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set", 0, text, "expected key=value");
  const std::string path = text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError("--set", 0, path, "cannot parse value: " + e.msg);
  }

  std::vector<std::string> segments;
  std::stringstream ss(path);
  for (std::string seg; std::getline(ss, seg, '.');) segments.push_back(seg);
  if (path.back() == '.') segments.push_back("");

  if (!root.IsDefined() || root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);  // an empty file: overrides build the case
    ctx.add_override_node(root);
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& seg = segments[i];
    const bool last = i + 1 == segments.size();
    if (seg.empty()) throw InputError("--set", 0, path, "empty key segment");
    if (!cur.IsDefined() || cur.IsNull()) {
      cur = YAML::Node(YAML::NodeType::Map);  // assigns into the tree
      ctx.add_override_node(cur);
    }
    YAML::Node next;
    if (cur.IsSequence()) {
      std::size_t index = 0;
      if (!parse_index(seg, index)) {
        throw InputError("--set", 0, path,
                         fmt::format("'{}' is a list; expected an item index, got '{}'",
                                     fmt::join(segments.begin(), segments.begin() + i, "."), seg));
      }
      if (index >= cur.size()) {
        throw InputError("--set", 0, path,
                         fmt::format("index {} out of range ({} items)", index, cur.size()));
      }
      next.reset(cur[index]);
    } else if (cur.IsMap()) {
      next.reset(cur[seg]);
    } else {
      throw InputError("--set", 0, path,
                       fmt::format("'{}' is a single value; cannot set '{}' inside it",
                                   fmt::join(segments.begin(), segments.begin() + i, "."), seg));
    }
    if (last) {
      next = value;  // assigns into the tree
      ctx.add_override_node(next);
    }
    cur.reset(next);
  }
}

Case load_tree(YAML::Node& root, const std::string& file,
               const std::vector<std::string>& overrides) {
  SourceContext ctx(file);
  static const std::vector<std::string> known = known_case_keys();
  ctx.set_known_keys(known);
  try {
    for (const auto& o : overrides) apply_override(root, o, ctx);
    Case c;
    c.source_file = file;
    MapReader reader(ctx, root, "");
    read_case(reader, c, std::filesystem::path(file).stem().string());
    return c;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  } catch (const std::exception& e) {
    throw InputError(file, 0, "", e.what());
  }
}

// ---- emitting --------------------------------------------------------------------------------

void emit_number(YAML::Emitter& out, const char* key, double v) {
  out << YAML::Key << key << YAML::Value << format_number(v);
}

void emit_pair(YAML::Emitter& out, double a, double b) {
  out << YAML::Flow << YAML::BeginSeq << format_number(a) << format_number(b) << YAML::EndSeq;
}

void emit_points(YAML::Emitter& out, const std::vector<Vec2>& points) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const Vec2& p : points) emit_pair(out, p.x, p.z);
  out << YAML::EndSeq;
}

/// Free text is always quoted, so that it reads back as the same string.
void emit_text(YAML::Emitter& out, const char* key, const std::string& v) {
  out << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
}

/// Names from a fixed list (enums) are plain identifiers.
void emit_name(YAML::Emitter& out, const char* key, const std::string& v) {
  out << YAML::Key << key << YAML::Value << v;
}

}  // namespace

Case load_case_from_string(const std::string& yaml_text, const std::string& file_label,
                           const std::vector<std::string>& overrides) {
  YAML::Node root = parse_yaml(yaml_text, file_label);
  return load_tree(root, file_label, overrides);
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "cannot open file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot open file");
  return load_case_from_string(text.str(), path, overrides);
}

std::string resolved_case_yaml(const Case& c) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_text(out, "name", c.name);
  emit_text(out, "description", c.description);
  emit_number(out, "spacing", c.spacing);
  emit_number(out, "gravity", c.gravity);
  out << YAML::Key << "threads" << YAML::Value << c.threads;

  out << YAML::Key << "fluid" << YAML::Value << YAML::BeginMap;
  emit_number(out, "density", c.fluid.density);
  emit_number(out, "kinematic_viscosity", c.fluid.kinematic_viscosity);
  out << YAML::EndMap;

  out << YAML::Key << "mps" << YAML::Value << YAML::BeginMap;
  emit_number(out, "re_number_density", c.mps.re_number_density);
  emit_number(out, "re_laplacian", c.mps.re_laplacian);
  emit_number(out, "surface_threshold", c.mps.surface_threshold);
  emit_name(out, "surface_detection", c.mps.surface_detection);
  emit_number(out, "surface_neighbor_ratio", c.mps.surface_neighbor_ratio);
  emit_number(out, "collision_distance", c.mps.collision_distance);
  emit_number(out, "collision_restitution", c.mps.collision_restitution);
  emit_name(out, "pressure_gradient", c.mps.pressure_gradient);
  emit_name(out, "shifting", c.mps.shifting);
  emit_number(out, "shifting_coefficient", c.mps.shifting_coefficient);
  out << YAML::EndMap;

  out << YAML::Key << "pressure" << YAML::Value << YAML::BeginMap;
  emit_name(out, "solver", c.pressure.solver);
  emit_name(out, "source", c.pressure.source);
  emit_number(out, "tolerance", c.pressure.tolerance);
  out << YAML::Key << "max_iterations" << YAML::Value << c.pressure.max_iterations;
  out << YAML::Key << "amg_min_rows" << YAML::Value << c.pressure.amg_min_rows;
  out << YAML::Key << "amg_reuse" << YAML::Value << c.pressure.amg_reuse;
  emit_number(out, "relaxation", c.pressure.relaxation);
  emit_name(out, "near_surface_density", c.pressure.near_surface_density);
  emit_number(out, "compressibility", c.pressure.compressibility);
  emit_name(out, "negative", c.pressure.negative);
  out << YAML::EndMap;

  out << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
  emit_number(out, "end", c.time.end);
  emit_number(out, "dt", c.time.dt);
  emit_number(out, "dt_max", c.time.dt_max);
  emit_number(out, "cfl", c.time.cfl);
  emit_number(out, "pressure_cfl", c.time.pressure_cfl);
  emit_number(out, "output_interval", c.time.output_interval);
  emit_number(out, "probe_interval", c.time.probe_interval);
  emit_number(out, "gravity_ramp", c.time.gravity_ramp);
  emit_number(out, "settle", c.time.settle);
  emit_number(out, "settle_damping", c.time.settle_damping);
  emit_number(out, "checkpoint_interval", c.time.checkpoint_interval);
  out << YAML::EndMap;

  out << YAML::Key << "geometry" << YAML::Value << YAML::BeginMap;
  if (c.channel.enabled) {
    out << YAML::Key << "channel" << YAML::Value << YAML::BeginMap;
    emit_number(out, "length", c.channel.length);
    emit_number(out, "depth", c.channel.depth);
    emit_number(out, "wall_height", c.channel.wall_height);
    if (c.channel.standing_amplitude > 0.0) {
      out << YAML::Key << "standing_wave" << YAML::Value << YAML::BeginMap;
      emit_number(out, "amplitude", c.channel.standing_amplitude);
      out << YAML::Key << "mode" << YAML::Value << c.channel.standing_mode;
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::Key << "fluid" << YAML::Value << YAML::BeginSeq;
  for (const FluidBlock& b : c.fluid_blocks) {
    out << YAML::BeginMap;
    if (b.shape == "rectangle" && b.polygon.size() == 4) {
      out << YAML::Key << "rectangle" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "x" << YAML::Value;
      emit_pair(out, b.polygon[0].x, b.polygon[2].x);
      out << YAML::Key << "z" << YAML::Value;
      emit_pair(out, b.polygon[0].z, b.polygon[2].z);
      out << YAML::EndMap;
    } else {
      out << YAML::Key << "polygon" << YAML::Value;
      emit_points(out, b.polygon);
    }
    out << YAML::Key << "velocity" << YAML::Value;
    emit_pair(out, b.velocity.x, b.velocity.z);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
  for (const WallSpec& w : c.walls) {
    out << YAML::BeginMap;
    out << YAML::Key << "points" << YAML::Value;
    emit_points(out, w.points);
    out << YAML::Key << "closed" << YAML::Value << w.closed;
    emit_name(out, "solid_side", w.solid_side);
    out << YAML::Key << "layers" << YAML::Value << w.layers;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;

  out << YAML::Key << "probes" << YAML::Value << YAML::BeginSeq;
  for (const ProbeSpec& p : c.probes) {
    out << YAML::BeginMap;
    emit_text(out, "name", p.name);
    emit_name(out, "kind", p.kind);
    if (p.kind != "front") emit_number(out, "x", p.x);
    if (p.kind == "pressure") emit_number(out, "z", p.z);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "hybrid" << YAML::Value << c.hybrid;
  out << YAML::Key << "interface" << YAML::Value << YAML::BeginMap;
  emit_number(out, "depth", c.interface.depth);
  emit_name(out, "smoothing", c.interface.smoothing);
  out << YAML::Key << "smoothing_width" << YAML::Value << c.interface.smoothing_width;
  emit_name(out, "coupling", c.interface.coupling);
  emit_number(out, "relaxation_time", c.interface.relaxation_time);
  emit_name(out, "relaxation", c.interface.relaxation);
  emit_number(out, "relaxation_length", c.interface.relaxation_length);
  emit_name(out, "relaxation_volume", c.interface.relaxation_volume);
  emit_name(out, "dummy_velocity", c.interface.dummy_velocity);
  out << YAML::Key << "short_wave_damping" << YAML::Value << c.interface.short_wave_damping;
  emit_name(out, "bernoulli", c.interface.bernoulli);
  emit_name(out, "kinematics", c.interface.kinematics);
  emit_number(out, "mean_flow_time", c.interface.mean_flow_time);
  emit_name(out, "mean_flow_filter", c.interface.mean_flow_filter);
  out << YAML::EndMap;
  if (c.wavemaker.enabled) {
    out << YAML::Key << "wavemaker" << YAML::Value << YAML::BeginMap;
    const WaveMakerSpec& m = c.wavemaker;
    emit_name(out, "type", m.type);
    emit_number(out, "period", m.period);
    if (m.type == "plunger") {
      emit_number(out, "amplitude", m.amplitude);
      emit_number(out, "ramp_periods", m.ramp_periods);
      emit_number(out, "draft", m.draft);
      emit_number(out, "width", m.width);
      emit_number(out, "top", m.top);
    } else {
      emit_number(out, "ramp_periods", m.ramp_periods);
      emit_number(out, "stroke", m.stroke);
      if (m.height > 0.0)
        out << YAML::Comment(fmt::format("from height {} m (Biesel transfer function)",
                                         format_number(m.height)));
      if (m.type == "flap") emit_number(out, "hinge_depth", m.hinge_depth);
      if (m.type == "piston") {
        out << YAML::Key << "second_order" << YAML::Value << m.second_order;
        if (m.second_order)
          out << YAML::Comment(fmt::format("Madsen (1971): B = {:.6g} m",
                                           m.second_order_amplitude));
      }
    }
    out << YAML::EndMap;
  }
  if (c.absorber.enabled) {
    out << YAML::Key << "absorber" << YAML::Value << YAML::BeginMap;
    emit_number(out, "length", c.absorber.length);
    emit_number(out, "strength", c.absorber.strength);
    out << YAML::EndMap;
  }
  if (!c.bodies.empty()) {
    out << YAML::Key << "bodies" << YAML::Value << YAML::BeginSeq;
    for (const BodySpec& b : c.bodies) {
      out << YAML::BeginMap;
      emit_text(out, "name", b.name);
      out << YAML::Key << "hull" << YAML::Value;
      emit_points(out, b.hull);
      if (b.density > 0.0) emit_number(out, "density", b.density);
      else emit_number(out, "mass", b.mass);
      out << YAML::Key << "center_of_gravity" << YAML::Value;
      emit_pair(out, b.center_of_gravity.x, b.center_of_gravity.z);
      emit_number(out, "inertia", b.inertia);
      const DofMotion* dofs[3] = {&b.sway, &b.heave, &b.roll};
      out << YAML::Key << "motion" << YAML::Value << YAML::BeginMap;
      for (int k = 0; k < 3; ++k) emit_name(out, kDofNames[k], dofs[k]->mode);
      out << YAML::EndMap;
      bool any_forced = false;
      for (const DofMotion* d : dofs) any_forced |= d->mode == "forced";
      if (any_forced) {
        out << YAML::Key << "forced" << YAML::Value << YAML::BeginMap;
        for (int k = 0; k < 3; ++k) {
          if (dofs[k]->mode != "forced") continue;
          out << YAML::Key << kDofNames[k] << YAML::Value << YAML::BeginMap;
          emit_number(out, "amplitude", dofs[k]->amplitude);
          emit_number(out, "period", dofs[k]->period);
          emit_number(out, "phase", dofs[k]->phase);
          emit_number(out, "ramp_periods", dofs[k]->ramp_periods);
          out << YAML::EndMap;
        }
        out << YAML::EndMap;
      }
      out << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "offset" << YAML::Value;
      emit_pair(out, b.initial_offset.x, b.initial_offset.z);
      emit_number(out, "angle", b.initial_angle);
      out << YAML::EndMap;
      out << YAML::Key << "moorings" << YAML::Value << YAML::BeginSeq;
      for (const MooringSpec& m : b.moorings) {
        out << YAML::BeginMap;
        out << YAML::Key << "attachment" << YAML::Value;
        emit_pair(out, m.attachment.x, m.attachment.z);
        out << YAML::Key << "anchor" << YAML::Value;
        emit_pair(out, m.anchor.x, m.anchor.z);
        emit_number(out, "stiffness", m.stiffness);
        emit_number(out, "pretension", m.pretension);
        emit_number(out, "damping", m.damping);
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
      out << YAML::Key << "layers" << YAML::Value << b.layers;
      out << YAML::Key << "added_mass_interval" << YAML::Value << b.added_mass_interval;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (c.gauges.enabled) {
    out << YAML::Key << "gauges" << YAML::Value << YAML::BeginMap;
    emit_number(out, "from", c.gauges.from);
    emit_number(out, "to", c.gauges.to);
    emit_number(out, "step", c.gauges.step);
    out << YAML::EndMap;
  }
  out << YAML::Key << "limits" << YAML::Value << YAML::BeginMap;
  emit_number(out, "max_lost_fraction", c.limits.max_lost_fraction);
  if (c.limits.x_min < c.limits.x_max) {
    out << YAML::Key << "domain" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "x" << YAML::Value;
    emit_pair(out, c.limits.x_min, c.limits.x_max);
    out << YAML::Key << "z" << YAML::Value;
    emit_pair(out, c.limits.z_min, c.limits.z_max);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "fields" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& f : c.output.fields) out << f;
  out << YAML::EndSeq;
  emit_name(out, "compression", c.output.compression);
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> known_case_keys() {
  std::vector<std::string> keys;
  MapReader dry(keys, "");
  Case c;
  read_case(dry, c, "");
  return keys;
}

}  // namespace hywave
