// Exact element integrals of the 2D Laplace Green function (formulas and sources in kernels.hpp).
#include "hywave/bem/kernels.hpp"

#include <cmath>

namespace hywave::bem {

namespace {

constexpr double kInv2Pi = 1.0 / (2.0 * kPi);

/// Local geometry of xi relative to the element p0 -> p1.
struct Local {
  Vec2 t, n;        // unit tangent, outward normal
  double len;       // element length
  double a, b;      // s-coordinates of p0, p1 (foot of the perpendicular from xi is s = 0)
  double eta;       // signed distance, > 0 when xi lies on the fluid (inner) side
  double r0, r1;    // |p0 - xi|, |p1 - xi|
  double theta;     // signed angle subtended by the element at xi
  bool on_element;  // xi lies on the closed segment (within round-off)
};

Local local_geometry(Vec2 xi, Vec2 p0, Vec2 p1) {
  Local g;
  const Vec2 d = p1 - p0;
  g.len = norm(d);
  g.t = d / g.len;
  g.n = Vec2(g.t.z, -g.t.x);
  const Vec2 v0 = p0 - xi;
  const Vec2 v1 = p1 - xi;
  g.a = dot(v0, g.t);
  g.b = g.a + g.len;
  // eta > 0 when xi is behind the outward normal, i.e. (p0 - xi).n > 0.
  g.eta = dot(v0, g.n);
  g.r0 = norm(v0);
  g.r1 = norm(v1);
  const double tol = 1e-12 * g.len;
  g.on_element = std::abs(g.eta) <= tol && g.a <= tol && g.b >= -tol;
  g.theta = g.on_element ? 0.0 : std::atan2(cross(v0, v1), dot(v0, v1));
  return g;
}

/// x ln x with the limit 0 at x = 0.
double xlogx_safe(double s, double r) { return r > 0.0 ? s * std::log(r) : 0.0; }

}  // namespace

double green(Vec2 xi, Vec2 x) { return -kInv2Pi * std::log(norm(x - xi)); }

double green_normal_derivative(Vec2 xi, Vec2 x, Vec2 n) {
  const Vec2 r = x - xi;
  return -kInv2Pi * dot(r, n) / norm2(r);
}

ElementIntegrals integrate_element(Vec2 xi, Vec2 p0, Vec2 p1) {
  const Local g = local_geometry(xi, p0, p1);
  // int ln r ds = [s ln r - s + eta atan(s/eta)]_a^b = b ln r1 - a ln r0 - L + eta theta.
  // On the element eta = 0 and the last term vanishes (theta is set to 0 there).
  const double int_ln = xlogx_safe(g.b, g.r1) - xlogx_safe(g.a, g.r0) - g.len + g.eta * g.theta;
  ElementIntegrals out;
  out.g = -kInv2Pi * int_ln;
  out.dgdn = -kInv2Pi * g.theta;
  return out;
}

double integrate_g(Vec2 xi, Vec2 p0, Vec2 p1) { return integrate_element(xi, p0, p1).g; }

double integrate_dgdn(Vec2 xi, Vec2 p0, Vec2 p1) { return integrate_element(xi, p0, p1).dgdn; }

LinearElementIntegrals integrate_element_linear(Vec2 xi, Vec2 p0, Vec2 p1) {
  const Local g = local_geometry(xi, p0, p1);
  const double i0 = xlogx_safe(g.b, g.r1) - xlogx_safe(g.a, g.r0) - g.len + g.eta * g.theta;
  // I1 = [r^2 ln r / 2 - s^2 / 4]_a^b  (r^2 ln r = r * (r ln r) -> 0 as r -> 0).
  const double i1 = 0.5 * (g.r1 * xlogx_safe(g.r1, g.r1) - g.r0 * xlogx_safe(g.r0, g.r0)) -
                    0.25 * (g.b * g.b - g.a * g.a);
  // J1 = eta ln(r1 / r0); zero when eta = 0 (also when xi is an end node).
  const double j1 = g.eta == 0.0 || g.on_element ? 0.0 : g.eta * std::log(g.r1 / g.r0);
  const double c = -kInv2Pi / g.len;
  LinearElementIntegrals out;
  out.g0 = c * (g.b * i0 - i1);
  out.g1 = c * (i1 - g.a * i0);
  out.dgdn0 = c * (g.b * g.theta - j1);
  out.dgdn1 = c * (j1 - g.a * g.theta);
  return out;
}

ElementGradients integrate_element_gradients(Vec2 xi, Vec2 p0, Vec2 p1) {
  const Local g = local_geometry(xi, p0, p1);
  ElementGradients out;
  if (g.on_element) {
    // Singular: the gradient of the single/double layer is discontinuous across the element.
    const double nan = std::nan("");
    out.g = Vec2(nan, nan);
    out.dgdn = Vec2(nan, nan);
    return out;
  }
  out.g = (g.t * std::log(g.r1 / g.r0) + g.n * g.theta) * kInv2Pi;
  const double ir0 = 1.0 / (g.r0 * g.r0);
  const double ir1 = 1.0 / (g.r1 * g.r1);
  out.dgdn = (g.t * (g.eta * (ir0 - ir1)) + g.n * (g.b * ir1 - g.a * ir0)) * (-kInv2Pi);
  return out;
}

}  // namespace hywave::bem
