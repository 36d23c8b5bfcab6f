#include "hywave/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hywave::geometry {

double signed_area(std::span<const Vec2> poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

bool contains(std::span<const Vec2> poly, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.z > p.z) != (b.z > p.z)) {
      const double x_cross = a.x + (p.z - a.z) * (b.x - a.x) / (b.z - a.z);
      if (p.x < x_cross) inside = !inside;
    }
  }
  return inside;
}

namespace {
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}
bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return orientation(a, b, c) * orientation(a, b, d) < 0 &&
         orientation(c, d, a) * orientation(c, d, b) < 0;
}
}  // namespace

bool self_intersects(std::span<const Vec2> poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) return true;
    }
  return false;
}

PolylineDistance distance_to_polyline(std::span<const Vec2> pts, bool closed, Vec2 p) {
  const std::size_t n_seg = closed ? pts.size() : pts.size() - 1;
  PolylineDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  double best_d2 = best.distance;
  for (std::size_t s = 0; s < n_seg; ++s) {
    const Vec2 a = pts[s], b = pts[(s + 1) % pts.size()];
    const Vec2 t = b - a;
    const double len2 = norm2(t);
    double u = len2 > 0 ? dot(p - a, t) / len2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const Vec2 q = a + t * u;
    const double d2 = norm2(p - q);
    // Equal distances arise only at a shared vertex, where both segments give the same answer.
    if (d2 < best_d2) {
      best_d2 = d2;
      best.distance = std::sqrt(d2);
      best.beyond_end = false;
      if (u > 0.0 && u < 1.0) {
        best.side = cross(t, p - a) >= 0 ? +1 : -1;
      } else {
        // Nearest point is a vertex: decide the side with the pseudo-normal of the vertex
        // (sum of the unit left normals of the segments meeting there).
        const std::size_t v = (u <= 0.0) ? s : (s + 1) % pts.size();
        const bool is_end = !closed && (v == 0 || v == pts.size() - 1);
        Vec2 nsum{0, 0};
        auto add_normal = [&](Vec2 from, Vec2 to) {
          const Vec2 d = to - from;
          const double l = norm(d);
          if (l > 0) nsum += Vec2{-d.z / l, d.x / l};
        };
        if (closed || v > 0) add_normal(pts[(v + pts.size() - 1) % pts.size()], pts[v]);
        if (closed || v + 1 < pts.size()) add_normal(pts[v], pts[(v + 1) % pts.size()]);
        best.side = dot(nsum, p - pts[v]) >= 0 ? +1 : -1;
        if (is_end) {
          // Beyond an open end when p lies outside the normal strip of the end segment.
          const Vec2 tangent = (v == 0) ? (pts[1] - pts[0]) : (pts[v] - pts[v - 1]);
          const double along = dot(p - pts[v], tangent);
          best.beyond_end = (v == 0) ? along < 0 : along > 0;
        }
      }
    }
  }
  return best;
}

AreaProperties area_properties(std::span<const Vec2> poly) {
  double a2 = 0.0, cx = 0.0, cz = 0.0, ixx = 0.0, izz = 0.0;  // sums of the edge terms
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % n];
    const double c = p.x * q.z - q.x * p.z;
    a2 += c;
    cx += (p.x + q.x) * c;
    cz += (p.z + q.z) * c;
    izz += (p.x * p.x + p.x * q.x + q.x * q.x) * c;  // 12 int x^2 dA
    ixx += (p.z * p.z + p.z * q.z + q.z * q.z) * c;  // 12 int z^2 dA
  }
  AreaProperties r;
  if (a2 == 0.0) return r;
  const double area = 0.5 * a2;  // signed
  r.centroid = {cx / (3.0 * a2), cz / (3.0 * a2)};
  const double j_origin = (ixx + izz) / 12.0;  // signed like the area
  r.area = std::abs(area);
  r.polar_moment = std::abs(j_origin - area * norm2(r.centroid));
  return r;
}

std::vector<Vec2> clip_below(std::span<const Vec2> poly, double level) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % n];
    const bool p_in = p.z <= level, q_in = q.z <= level;
    if (p_in) out.push_back(p);
    if (p_in != q_in) {
      const double s = (level - p.z) / (q.z - p.z);
      out.push_back(p + (q - p) * s);
    }
  }
  return out;
}

}  // namespace hywave::geometry
