// Exact integrals of the 2D Laplace Green function and its derivatives over a straight element.
//
// Convention (as in Brebbia & Dominguez, "Boundary Elements: An Introductory Course", 2nd ed.,
// ch. 2-3, and Katsikadelis, "Boundary Elements: Theory and Applications", ch. 3):
//   G(xi, x)  = -(1 / 2 pi) ln r,        r = |x - xi|,   laplace G = -delta(x - xi),
//   F(xi, x)  = dG/dn_x = -(1 / 2 pi) (r_vec . n) / r^2,  r_vec = x - xi, n = outward normal at x.
// Green's second identity then gives the boundary integral equation
//   c(xi) phi(xi) + int_Gamma phi F dGamma = int_Gamma q G dGamma,  q = dphi/dn (outward),
// with c = 1 inside, 1/2 on a smooth boundary point, 0 outside. Hence for phi = 1:
//   int_Gamma F dGamma = -c(xi)   (-1 inside, -1/2 on a smooth boundary point, 0 outside).
//
// Integrals over the element p0 -> p1 (length L, unit tangent t, outward normal n) are done in
// local coordinates: x(s) = xi + s t + eta n, s in [a, b], with a = (p0 - xi).t, b = a + L and
// eta = (p0 - xi).n the signed distance of xi behind the element (eta > 0: xi on the fluid
// side). Elementary antiderivatives (e.g. Gradshteyn & Ryzhik 2.733.1, 2.103):
//   int ln(s^2 + eta^2)^(1/2) ds = s ln r - s + eta atan(s / eta),
//   int eta / (s^2 + eta^2) ds   = atan(s / eta)            (-> subtended angle theta),
//   int s / (s^2 + eta^2) ds     = ln r,
//   int (eta^2 - s^2) / (s^2 + eta^2)^2 ds = s / (s^2 + eta^2).
// The subtended angle is evaluated robustly as theta = atan2(cross(r0, r1), dot(r0, r1)),
// r0 = p0 - xi, r1 = p1 - xi, which equals atan(b/eta) - atan(a/eta) with its sign.
// Self element (xi strictly inside the segment, eta = 0): int F = 0 (r_vec . n = 0 on the
// element, the Cauchy principal value vanishes) and
//   int G = -(1 / 2 pi) [b ln|b| - b - a ln|a| + a]  -> -(L / 2 pi) (ln(L / 2) - 1) at the midpoint
// (Brebbia & Dominguez eq. 3.26 for the constant element).
//
// Linear elements (Brebbia & Dominguez ch. 3.3; Katsikadelis ch. 4): shape functions
// N0 = (b - s) / L, N1 = (s - a) / L need in addition the first moments
//   I1 = int s ln r ds = [r^2 ln r / 2 - s^2 / 4]_a^b,   J1 = int s eta / r^2 ds = eta ln(r1 / r0),
// so that int G N0 = -(1/2pi)(b I0 - I1)/L, int G N1 = -(1/2pi)(I1 - a I0)/L with I0 = int ln r,
// and int F N0 = -(1/2pi)(b theta - J1)/L, int F N1 = -(1/2pi)(J1 - a theta)/L. When xi is an
// end node of the element (r0 or r1 = 0) the limits r^2 ln r -> 0, s ln r -> 0 are taken, and
// eta = 0 makes the F integrals vanish: both singular cases are exact, no quadrature.
#pragma once
#include "hywave/geometry/vec2.hpp"

namespace hywave::bem {

inline constexpr double kPi = 3.14159265358979323846;

/// Green function G(xi, x) = -(1/2pi) ln |x - xi|.
double green(Vec2 xi, Vec2 x);
/// Normal derivative dG/dn_x for the unit normal n at x.
double green_normal_derivative(Vec2 xi, Vec2 x, Vec2 n);

/// int_{p0}^{p1} G(xi, x) dGamma_x, exact, for any xi (on the element: weakly singular, exact).
double integrate_g(Vec2 xi, Vec2 p0, Vec2 p1);

/// int_{p0}^{p1} dG/dn_x(xi, x) dGamma_x with n the outward normal (t.z, -t.x) of p0 -> p1.
/// Exact; returns 0 for xi on the element (principal value).  = -theta / (2 pi).
double integrate_dgdn(Vec2 xi, Vec2 p0, Vec2 p1);

/// Both integrals at once (shares the geometry).
struct ElementIntegrals {
  double g = 0.0;     ///< int G dGamma
  double dgdn = 0.0;  ///< int dG/dn dGamma
};
ElementIntegrals integrate_element(Vec2 xi, Vec2 p0, Vec2 p1);

/// Integrals of G and dG/dn weighted by the linear shape functions N0 (1 at p0) and N1 (1 at p1).
struct LinearElementIntegrals {
  double g0 = 0.0, g1 = 0.0;        ///< int G N0, int G N1
  double dgdn0 = 0.0, dgdn1 = 0.0;  ///< int dG/dn N0, int dG/dn N1
};
LinearElementIntegrals integrate_element_linear(Vec2 xi, Vec2 p0, Vec2 p1);

/// Gradients with respect to the collocation point xi of the two element integrals, for the
/// representation formula grad phi(xi) = sum_j [q_j grad(int G) - phi_j grad(int F)]. Valid for
/// xi off the element line segment (singular on it).
struct ElementGradients {
  Vec2 g;     ///< grad_xi int G dGamma   = (1/2pi) [ln(r1/r0) t + theta n]
  Vec2 dgdn;  ///< grad_xi int F dGamma   = -(1/2pi) [eta (1/r0^2 - 1/r1^2) t + (b/r1^2 - a/r0^2) n]
};
ElementGradients integrate_element_gradients(Vec2 xi, Vec2 p0, Vec2 p1);

}  // namespace hywave::bem
