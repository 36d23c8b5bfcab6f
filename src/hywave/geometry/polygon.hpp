// Polygons and polylines: area, point containment, distance to a polyline with the side it lies on.
#pragma once
#include <span>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave::geometry {

/// Signed area, positive when the vertices run counter-clockwise [m^2].
double signed_area(std::span<const Vec2> poly);

/// Area, centroid and polar second moment of area about the centroid of a simple polygon of
/// either orientation (shoelace formulas, Green's theorem on each edge).
struct AreaProperties {
  double area = 0.0;          ///< [m^2], positive
  Vec2 centroid{0.0, 0.0};    ///< [m]
  double polar_moment = 0.0;  ///< int |r - centroid|^2 dA [m^4]
};
AreaProperties area_properties(std::span<const Vec2> poly);

/// The part of a simple polygon below the horizontal line z = level (Sutherland-Hodgman clip
/// against one half-plane); empty when nothing lies below.
std::vector<Vec2> clip_below(std::span<const Vec2> poly, double level);

/// Even-odd rule; points exactly on an edge may fall either way.
bool contains(std::span<const Vec2> poly, Vec2 p);

/// True when two non-adjacent edges of the closed polygon cross.
bool self_intersects(std::span<const Vec2> poly);

/// Nearest point of a polyline to p and on which side of it p lies.
struct PolylineDistance {
  double distance = 0.0;  ///< Euclidean distance to the polyline [m]
  /// +1 when p lies to the left of the polyline (walking from first to last point), -1 right.
  int side = 0;
  /// True when the nearest point is an end point of an open polyline and p lies beyond it
  /// (outside the strip swept by the normals), so that the side is not meaningful.
  bool beyond_end = false;
};

PolylineDistance distance_to_polyline(std::span<const Vec2> pts, bool closed, Vec2 p);

}  // namespace hywave::geometry
