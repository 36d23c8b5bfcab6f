#include "hywave/geometry/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>

#include "hywave/errors.hpp"
#include "hywave/geometry/polygon.hpp"

namespace hywave::geometry {

int default_wall_layers(double re_number_density, double re_laplacian) {
  // The wall row must see dummies out to re_n; the first fluid row (one spacing in front of the
  // wall row) must see solid particles out to re_lap.
  const double reach = std::max(re_number_density + 1.0, re_laplacian);
  return static_cast<int>(std::ceil(reach - 1e-9));
}

namespace {

/// Lowest point of the end walls (and of a flap's fixed part below its hinge) in a hybrid
/// channel. The interface row moves with the lower region's flow, and its dummies with it; where
/// it meets an end wall it must slide along the wall, or the fluid above escapes round the
/// wall's lower end and out of the domain. The row's excursion is the wave's vertical motion at
/// depth d plus the slow drift the relaxation pulls back, which on a steep standing wave (mode 2,
/// a = 30 mm, 1 m tank, d = 0.15 m) took the row at the walls 40 mm and more below its rest
/// level, past walls that ended band = 5 l0 below it (0.05 m at l0 = 0.01, and only 0.025 m at
/// 0.005). The walls therefore reach half the interface depth further down, whatever the
/// spacing: a few hundred wall particles away from the fluid.
double hybrid_end_wall_low(const Case& c, double band) {
  return -c.interface.depth - band - 0.5 * c.interface.depth;
}

struct LatticeIndex {
  long i, j;
  bool operator<(const LatticeIndex& o) const { return j != o.j ? j < o.j : i < o.i; }
};

Vec2 lattice_point(LatticeIndex k, double l0) { return {(k.i + 0.5) * l0, (k.j + 0.5) * l0}; }

template <class F>
void for_each_lattice_point_in_box(Vec2 lo, Vec2 hi, double l0, F f) {
  const long i0 = static_cast<long>(std::floor(lo.x / l0 - 0.5)) - 1;
  const long i1 = static_cast<long>(std::ceil(hi.x / l0 - 0.5)) + 1;
  const long j0 = static_cast<long>(std::floor(lo.z / l0 - 0.5)) - 1;
  const long j1 = static_cast<long>(std::ceil(hi.z / l0 - 0.5)) + 1;
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) f(LatticeIndex{i, j});
}

void bounding_box(std::span<const Vec2> pts, Vec2& lo, Vec2& hi) {
  lo = hi = pts[0];
  for (Vec2 p : pts) {
    lo = {std::min(lo.x, p.x), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.z, p.z)};
  }
}

}  // namespace

std::vector<Vec2> placed_hull(const BodySpec& b) {
  std::vector<Vec2> h = b.hull;
  const double cs = std::cos(b.initial_angle), sn = std::sin(b.initial_angle);
  for (Vec2& p : h) {
    const Vec2 d = p - b.center_of_gravity;
    p = b.center_of_gravity + b.initial_offset + Vec2{cs * d.x - sn * d.z, sn * d.x + cs * d.z};
  }
  return h;
}

std::vector<std::string> hull_edges_on_lattice(const BodySpec& b, double l0) {
  std::vector<std::string> out;
  const std::vector<Vec2> h = placed_hull(b);
  auto on_row = [&](double v) {  // v = (j + 1/2) l0 for an integer j
    const double f = v / l0 - 0.5;
    return std::abs(f - std::round(f)) < 1e-6;
  };
  for (std::size_t e = 0; e < h.size(); ++e) {
    const Vec2 p = h[e], q = h[(e + 1) % h.size()];
    if (std::abs(p.z - q.z) < 1e-12 * l0 && on_row(p.z))
      out.push_back("z = " + std::to_string(p.z) + " m");
    if (std::abs(p.x - q.x) < 1e-12 * l0 && on_row(p.x))
      out.push_back("x = " + std::to_string(p.x) + " m");
  }
  return out;
}

std::vector<FluidBlock> fluid_blocks(const Case& c) {
  if (!c.channel.enabled) return c.fluid_blocks;
  const double lx = c.channel.length;
  const double bottom = c.hybrid ? -c.interface.depth : -c.channel.depth;
  FluidBlock b;
  b.polygon = {{0.0, bottom}, {lx, bottom}};
  const double a = c.channel.standing_amplitude;
  if (a > 0.0) {
    // Surface z = a cos(m pi x / Lx), sampled finely enough that the lattice sees the curve.
    const double k = c.channel.standing_mode * M_PI / lx;
    const int n = std::max(8, static_cast<int>(std::ceil(4.0 * lx / c.spacing)));
    for (int i = n; i >= 0; --i) {
      const double x = lx * i / n;
      b.polygon.push_back({x, a * std::cos(k * x)});
    }
  } else {
    b.polygon.push_back({lx, 0.0});
    b.polygon.push_back({0.0, 0.0});
  }
  return {b};
}

std::vector<SolidOutline> solid_outlines(const Case& c) {
  std::vector<SolidOutline> out;
  for (const WallSpec& w : c.walls) out.push_back({w, kFixed});
  const WaveMakerSpec& m = c.wavemaker;
  const bool paddle = c.channel.enabled && m.enabled && m.type != "plunger";
  if (c.channel.enabled && !paddle) {
    const double lx = c.channel.length, top = c.channel.wall_height;
    const int layers = default_wall_layers(c.mps.re_number_density, c.mps.re_laplacian);
    const double band = layers * c.spacing;
    WallSpec w;
    if (c.hybrid) {
      // End walls reach below the interface row and its dummies; the interface row is a wall
      // of its own group with its solid side below z = -d.
      const double low = hybrid_end_wall_low(c, band);
      w.solid_side = "right";  // walking down the left wall, the solid (x < 0) is on the right
      w.points = {{0.0, top}, {0.0, low}};
      out.push_back({w, kFixed});
      w.solid_side = "left";
      w.points = {{lx, top}, {lx, low}};
      out.push_back({w, kFixed});
      w.solid_side = "right";  // walking in +x, below is on the right
      w.points = {{0.0, -c.interface.depth}, {lx, -c.interface.depth}};
      out.push_back({w, kInterfaceGroup});
    } else {
      w.solid_side = "right";
      w.points = {{0.0, top}, {0.0, -c.channel.depth}, {lx, -c.channel.depth}, {lx, top}};
      out.push_back({w, kFixed});
    }
  }
  if (paddle) {
    // A piston or flap: the left wall down to its hinge (the bottom for a piston) is the paddle;
    // below a flap's hinge it stays fixed. The floor under the paddle (the bottom, or in a hybrid
    // run the interface row) reaches behind it by its travel there plus the wall layers, so that
    // the fluid it uncovers always has a floor and the paddle's lowest particles slide on one.
    const double lx = c.channel.length, top = c.channel.wall_height;
    const int layers = default_wall_layers(c.mps.re_number_density, c.mps.re_laplacian);
    const double band = layers * c.spacing;
    const double l = m.hinge_depth;
    const double floor = c.hybrid ? c.interface.depth : c.channel.depth;
    const double paddle_low = std::min(l, floor);
    WallSpec w;
    w.solid_side = "right";
    w.points = {{0.0, top}, {0.0, -paddle_low}};
    out.push_back({w, kWaveMakerGroup});
    const double travel = m.type == "piston" ? 0.5 * m.stroke
                          : l > floor        ? 0.5 * m.stroke * (l - floor) / l
                                             : 0.0;
    const double behind = -(travel + band + c.spacing);
    if (c.hybrid) {
      const double low = hybrid_end_wall_low(c, band);
      if (l < floor) {
        w.points = {{0.0, -l}, {0.0, low}};
        out.push_back({w, kFixed});
      }
      w.solid_side = "left";
      w.points = {{lx, top}, {lx, low}};
      out.push_back({w, kFixed});
      w.solid_side = "right";
      w.points = {{l < floor ? 0.0 : behind, -c.interface.depth}, {lx, -c.interface.depth}};
      out.push_back({w, kInterfaceGroup});
    } else {
      const double h = c.channel.depth;
      if (l < h)
        w.points = {{0.0, -l}, {0.0, -h}, {lx, -h}, {lx, top}};
      else
        w.points = {{behind, -h}, {lx, -h}, {lx, top}};
      out.push_back({w, kFixed});
    }
  }
  if (m.enabled && m.type == "plunger") {
    WallSpec w;
    w.closed = true;
    w.solid_side = "right";  // clockwise triangle: the wedge's inside is on the right
    w.points = {{0.0, m.top}, {m.width, m.top}, {0.0, -m.draft}};
    out.push_back({w, kWaveMakerGroup});
  }
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    WallSpec w;
    w.closed = true;
    w.points = placed_hull(c.bodies[b]);
    w.solid_side = signed_area(w.points) > 0 ? "left" : "right";  // the hull's inside
    w.layers = c.bodies[b].layers;
    w.line = c.bodies[b].line;
    out.push_back({w, kBodyGroupBase + static_cast<std::int32_t>(b)});
  }
  return out;
}

namespace {

/// Lattice points for_each_lattice_point_in_box visits for the box [lo, hi]; +inf when the box
/// is not finite or lies beyond kMaxLatticeIndex spacings.
double points_in_box(Vec2 lo, Vec2 hi, double l0) {
  const double reach = std::max({std::abs(lo.x), std::abs(lo.z), std::abs(hi.x), std::abs(hi.z)});
  if (!(l0 > 0.0) || !std::isfinite(reach) || !(reach / l0 <= kMaxLatticeIndex))
    return std::numeric_limits<double>::infinity();
  // The index range of for_each_lattice_point_in_box: floor/ceil plus one point either side.
  const double ni = std::ceil(hi.x / l0 - 0.5) - std::floor(lo.x / l0 - 0.5) + 3.0;
  const double nj = std::ceil(hi.z / l0 - 0.5) - std::floor(lo.z / l0 - 0.5) + 3.0;
  return std::max(ni, 0.0) * std::max(nj, 0.0);
}

}  // namespace

double lattice_points_scanned(const Case& c) {
  const double l0 = c.spacing;
  double total = 0.0;
  if (c.channel.enabled) {
    // The channel's water (fluid_blocks): from the bottom (or interface) to the crest.
    const double bottom = c.hybrid ? -c.interface.depth : -c.channel.depth;
    total += points_in_box({0.0, bottom},
                           {c.channel.length, std::max(0.0, c.channel.standing_amplitude)}, l0);
  } else {
    for (const FluidBlock& b : c.fluid_blocks) {
      if (b.polygon.empty()) continue;
      Vec2 lo, hi;
      bounding_box(b.polygon, lo, hi);
      total += points_in_box(lo, hi, l0);
    }
  }
  if (!std::isfinite(total)) return total;
  const int default_layers = default_wall_layers(c.mps.re_number_density, c.mps.re_laplacian);
  for (const SolidOutline& o : solid_outlines(c)) {
    if (o.wall.points.empty()) continue;
    const double band = (o.wall.layers > 0 ? o.wall.layers : default_layers) * l0;
    Vec2 lo, hi;
    bounding_box(o.wall.points, lo, hi);
    total += points_in_box(lo - Vec2{band, band}, hi + Vec2{band, band}, l0);
  }
  return total;
}

ParticleSet generate_particles(const Case& c) {
  const double l0 = c.spacing;
  const double scanned = lattice_points_scanned(c);
  if (!(scanned <= kMaxLatticePoints))
    throw InputError(c.source_file, 0, "spacing",
                     fmt::format("the initial lattice would span {:.3g} points at spacing {} m "
                                 "(at most {:.0e}); use a larger spacing or a smaller domain",
                                 scanned, l0, kMaxLatticePoints));
  // A point on the block's boundary belongs to it when its centre is inside by a hair; this keeps
  // blocks whose edges fall on lattice lines from depending on rounding.
  std::map<LatticeIndex, Kind> points;
  std::vector<std::pair<LatticeIndex, Vec2>> fluid;  // lattice index and initial velocity

  const std::vector<FluidBlock> blocks = fluid_blocks(c);
  for (const FluidBlock& b : blocks) {
    Vec2 lo, hi;
    bounding_box(b.polygon, lo, hi);
    std::size_t before = fluid.size();
    for_each_lattice_point_in_box(lo, hi, l0, [&](LatticeIndex k) {
      if (contains(b.polygon, lattice_point(k, l0)) && !points.count(k)) {
        points[k] = Kind::Fluid;
        fluid.push_back({k, b.velocity});
      }
    });
    if (fluid.size() == before)
      throw InputError(c.source_file, b.line, "geometry.fluid",
                       "block holds no lattice point at spacing " + std::to_string(l0) +
                           " m; make it larger than the spacing");
  }

  const int default_layers = default_wall_layers(c.mps.re_number_density, c.mps.re_laplacian);
  const std::vector<SolidOutline> outlines = solid_outlines(c);
  std::map<LatticeIndex, std::int32_t> group_of;
  for (std::size_t w = 0; w < outlines.size(); ++w) {
    const WallSpec& wall = outlines[w].wall;
    const std::int32_t group = outlines[w].group;
    const int layers = wall.layers > 0 ? wall.layers : default_layers;
    const double band = layers * l0;

    int solid_side = 0;
    if (wall.solid_side == "left") solid_side = +1;
    if (wall.solid_side == "right") solid_side = -1;
    if (solid_side == 0) {
      // Automatic: the solid is on the side away from the fluid next to the wall.
      long left = 0, right = 0;
      for (const auto& [k, v] : fluid) {
        const auto d = distance_to_polyline(wall.points, wall.closed, lattice_point(k, l0));
        if (d.beyond_end || d.distance > band + 4.0 * l0) continue;
        (d.side > 0 ? left : right)++;
      }
      if (left == right)
        throw InputError(c.source_file, wall.line, "geometry.walls[" + std::to_string(w) + "]",
                         "cannot tell the solid side of this wall from the fluid next to it; "
                         "set solid_side: left or right");
      solid_side = left > right ? -1 : +1;
    }

    Vec2 lo, hi;
    bounding_box(wall.points, lo, hi);
    lo -= Vec2{band, band};
    hi += Vec2{band, band};
    // A body's hull edge may run through a row of lattice points (an edge at an odd multiple
    // of l0/2): those points then belong to the hull's wall row, and the row one spacing inside
    // to its dummies, decided with a tolerance so that rounding cannot drop the wall row.
    const bool body = group >= kBodyGroupBase;
    const double on_line = body ? 1e-6 * l0 : 1e-9 * l0;
    for_each_lattice_point_in_box(lo, hi, l0, [&](LatticeIndex k) {
      const auto d = distance_to_polyline(wall.points, wall.closed, lattice_point(k, l0));
      if (d.beyond_end) return;
      const bool on = d.distance <= on_line;
      if (on ? !body : d.side != solid_side) return;
      if (d.distance >= band - 1e-9 * l0) return;
      const Kind kind = d.distance < l0 - (body ? on_line : 0.0) ? Kind::Wall : Kind::Dummy;
      auto it = points.find(k);
      if (it == points.end() || it->second == Kind::Fluid ||
          (kind == Kind::Wall && it->second == Kind::Dummy)) {
        points[k] = kind;
        group_of[k] = group;
      }
    });
    if (wall.closed) {
      // A closed outline is a body: no fluid inside it, beyond its particle layers either.
      for (auto it = points.begin(); it != points.end();) {
        const bool inside = it->second == Kind::Fluid &&
                            contains(wall.points, lattice_point(it->first, l0)) ==
                                (signed_area(wall.points) > 0 ? solid_side > 0 : solid_side < 0);
        it = inside ? points.erase(it) : std::next(it);
      }
    }
  }

  if (c.hybrid) {
    // Below the interface the end walls border the lower region, not fluid particles: their
    // particles there are dummies (no pressure unknown of their own, which would float free of
    // any fluid next to the moving interface row and bias the row's corner pressure).
    for (auto& [k, kind] : points) {
      const auto g = group_of.find(k);
      if (kind == Kind::Wall && (g == group_of.end() || g->second == kFixed) &&
          lattice_point(k, l0).z < -c.interface.depth)
        kind = Kind::Dummy;
    }
  }

  ParticleSet s;
  std::map<LatticeIndex, Vec2> fluid_velocity(fluid.begin(), fluid.end());
  for (const auto& [k, kind] : points) {
    const auto g = group_of.find(k);
    s.push_back(kind, lattice_point(k, l0), g == group_of.end() ? kFixed : g->second);
    if (kind == Kind::Fluid) s.velocity.back() = fluid_velocity[k];
  }
  if (s.count(Kind::Fluid) == 0)
    throw InputError(c.source_file, 0, "geometry", "no fluid particle is left outside the walls");
  return s;
}

}  // namespace hywave::geometry
