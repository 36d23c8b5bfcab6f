// 2D vector in the vertical (x, z) plane of the wave tank. x along the tank, z upward.
#pragma once
#include <cmath>

namespace hywave {

struct Vec2 {
  double x = 0.0;  ///< horizontal component [m] or [m/s]
  double z = 0.0;  ///< vertical component, positive up [m] or [m/s]

  constexpr Vec2() = default;
  constexpr Vec2(double x_, double z_) : x(x_), z(z_) {}

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, z + o.z}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, z - o.z}; }
  constexpr Vec2 operator-() const { return {-x, -z}; }
  constexpr Vec2 operator*(double s) const { return {x * s, z * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, z / s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; z += o.z; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; z -= o.z; return *this; }
  constexpr Vec2& operator*=(double s) { x *= s; z *= s; return *this; }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double s, Vec2 v) { return {s * v.x, s * v.z}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.z * b.z; }
/// z-component of the 3D cross product (a.x, a.z) x (b.x, b.z), sign: counter-clockwise positive.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.z - a.z * b.x; }
constexpr double norm2(Vec2 a) { return dot(a, a); }
inline double norm(Vec2 a) { return std::sqrt(norm2(a)); }
inline bool is_finite(Vec2 a) { return std::isfinite(a.x) && std::isfinite(a.z); }

}  // namespace hywave
