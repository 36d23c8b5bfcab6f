// Unit tests of the BEM kernels (hywave/bem/kernels.hpp) and mesh (hywave/bem/mesh.hpp):
// analytic element integrals vs Gauss-Legendre quadrature, singular self terms vs closed form,
// and the jump relation sum_j int_j dG/dn = -c (c = 1 inside, 1/2 on a smooth boundary point,
// 1/4 at a 90-degree corner, 0 outside) for G = -(1/2pi) ln r.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"

namespace hywave::bem {
namespace {

// Composite 8-point Gauss-Legendre rule on [0, 1] with `panels` panels; f(t) with t in [0, 1].
template <class F>
double quad01(F f, int panels = 200) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                              0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                              0.1012285362903763};
  double s = 0.0;
  const double h = 1.0 / panels;
  for (int p = 0; p < panels; ++p) {
    const double c = (p + 0.5) * h;
    for (int i = 0; i < 4; ++i) {
      s += w[i] * (f(c - 0.5 * h * x[i]) + f(c + 0.5 * h * x[i]));
    }
  }
  return 0.5 * h * s;
}

struct Seg {
  Vec2 p0, p1;
};

const std::vector<Seg> kSegments = {
    {{0.0, 0.0}, {1.0, 0.0}}, {{0.3, -0.2}, {0.1, 0.7}}, {{2.0, 1.0}, {1.5, 1.0}}};
const std::vector<Vec2> kPoints = {{0.5, 0.3},  {0.5, -0.3}, {-0.7, 0.2},
                                   {1.9, -1.1}, {0.2, 0.05}, {3.0, 3.0}};

TEST(BemKernels, OffElementIntegralsMatchQuadrature) {
  for (const Seg& sg : kSegments) {
    const Vec2 d = sg.p1 - sg.p0;
    const double len = norm(d);
    const Vec2 t = d / len;
    const Vec2 n(t.z, -t.x);
    for (Vec2 xi : kPoints) {
      auto at = [&](double s) { return sg.p0 + d * s; };
      const double g = len * quad01([&](double s) { return green(xi, at(s)); });
      const double f =
          len * quad01([&](double s) { return green_normal_derivative(xi, at(s), n); });
      const double g0 = len * quad01([&](double s) { return green(xi, at(s)) * (1.0 - s); });
      const double g1 = len * quad01([&](double s) { return green(xi, at(s)) * s; });
      const double f0 =
          len * quad01([&](double s) { return green_normal_derivative(xi, at(s), n) * (1 - s); });
      const double f1 =
          len * quad01([&](double s) { return green_normal_derivative(xi, at(s), n) * s; });
      EXPECT_NEAR(integrate_g(xi, sg.p0, sg.p1), g, 1e-12);
      EXPECT_NEAR(integrate_dgdn(xi, sg.p0, sg.p1), f, 1e-12);
      const LinearElementIntegrals li = integrate_element_linear(xi, sg.p0, sg.p1);
      EXPECT_NEAR(li.g0, g0, 1e-12);
      EXPECT_NEAR(li.g1, g1, 1e-12);
      EXPECT_NEAR(li.dgdn0, f0, 1e-12);
      EXPECT_NEAR(li.dgdn1, f1, 1e-12);
      // Shape functions sum to one.
      EXPECT_NEAR(li.g0 + li.g1, integrate_g(xi, sg.p0, sg.p1), 1e-13);
      EXPECT_NEAR(li.dgdn0 + li.dgdn1, integrate_dgdn(xi, sg.p0, sg.p1), 1e-13);
    }
  }
}

TEST(BemKernels, SelfTermsClosedForm) {
  for (const Seg& sg : kSegments) {
    const double len = norm(sg.p1 - sg.p0);
    const Vec2 mid = (sg.p0 + sg.p1) * 0.5;
    // Constant element, collocation at its midpoint (Brebbia & Dominguez eq. 3.26).
    EXPECT_NEAR(integrate_g(mid, sg.p0, sg.p1), -len / (2 * kPi) * (std::log(len / 2) - 1), 1e-14);
    EXPECT_EQ(integrate_dgdn(mid, sg.p0, sg.p1), 0.0);
    // Linear element, collocation at an end node: int_0^L -(1/2pi) ln s (1 - s/L) ds etc.
    const double a = -len / (2 * kPi) * (std::log(len) / 2 - 0.75);
    const double b = -len / (2 * kPi) * (std::log(len) / 2 - 0.25);
    const LinearElementIntegrals at0 = integrate_element_linear(sg.p0, sg.p0, sg.p1);
    EXPECT_NEAR(at0.g0, a, 1e-14);
    EXPECT_NEAR(at0.g1, b, 1e-14);
    EXPECT_EQ(at0.dgdn0, 0.0);
    EXPECT_EQ(at0.dgdn1, 0.0);
    const LinearElementIntegrals at1 = integrate_element_linear(sg.p1, sg.p0, sg.p1);
    EXPECT_NEAR(at1.g1, a, 1e-14);
    EXPECT_NEAR(at1.g0, b, 1e-14);
    // Off-centre point on the element: weakly singular integral, split at xi by quadrature of
    // the exact antiderivative is not needed: compare with the sum of the two sub-elements.
    const Vec2 xi = sg.p0 + (sg.p1 - sg.p0) * 0.3;
    EXPECT_NEAR(integrate_g(xi, sg.p0, sg.p1),
                integrate_g(xi, sg.p0, xi) + integrate_g(xi, xi, sg.p1), 1e-14);
    EXPECT_EQ(integrate_dgdn(xi, sg.p0, sg.p1), 0.0);
  }
}

TEST(BemKernels, JumpRelationOnClosedBoundary) {
  const BoundaryMesh mesh = rectangular_lower_region(5.0, 0.5, 0.15, 40, 7, 0);
  auto sum_dgdn = [&](Vec2 xi) {
    double s = 0.0;
    for (const Element& e : mesh.elements()) s += integrate_dgdn(xi, e.p0, e.p1);
    return s;
  };
  EXPECT_NEAR(sum_dgdn(Vec2(2.0, -0.3)), -1.0, 1e-13);    // inside
  EXPECT_NEAR(sum_dgdn(Vec2(0.01, -0.49)), -1.0, 1e-12);  // inside, near a corner
  EXPECT_NEAR(sum_dgdn(Vec2(6.0, -0.3)), 0.0, 1e-13);     // outside
  EXPECT_NEAR(sum_dgdn(Vec2(2.0, 0.3)), 0.0, 1e-13);      // outside, above
  for (const Element& e : mesh.elements()) {              // smooth boundary points
    EXPECT_NEAR(sum_dgdn(e.midpoint), -0.5, 1e-13);
  }
  EXPECT_NEAR(sum_dgdn(Vec2(0.0, -0.5)), -0.25, 1e-13);  // 90-degree corner
}

TEST(BemKernels, GradientsMatchFiniteDifferences) {
  const double hs = 1e-6;
  for (const Seg& sg : kSegments) {
    for (Vec2 xi : kPoints) {
      const ElementGradients gr = integrate_element_gradients(xi, sg.p0, sg.p1);
      const Vec2 ex(hs, 0.0), ez(0.0, hs);
      const double gx =
          (integrate_g(xi + ex, sg.p0, sg.p1) - integrate_g(xi - ex, sg.p0, sg.p1)) / (2 * hs);
      const double gz =
          (integrate_g(xi + ez, sg.p0, sg.p1) - integrate_g(xi - ez, sg.p0, sg.p1)) / (2 * hs);
      const double fx =
          (integrate_dgdn(xi + ex, sg.p0, sg.p1) - integrate_dgdn(xi - ex, sg.p0, sg.p1)) /
          (2 * hs);
      const double fz =
          (integrate_dgdn(xi + ez, sg.p0, sg.p1) - integrate_dgdn(xi - ez, sg.p0, sg.p1)) /
          (2 * hs);
      EXPECT_NEAR(gr.g.x, gx, 1e-7);
      EXPECT_NEAR(gr.g.z, gz, 1e-7);
      EXPECT_NEAR(gr.dgdn.x, fx, 1e-6);
      EXPECT_NEAR(gr.dgdn.z, fz, 1e-6);
    }
  }
}

TEST(BemMesh, RectangularLowerRegionIsClosedAndOutward) {
  MeshGrading gr;
  gr.vertical_ratio = 3.0;
  gr.bottom_ratio = 2.0;
  const BoundaryMesh mesh = rectangular_lower_region(5.0, 0.5, 0.15, 50, 10, 0, gr);
  EXPECT_EQ(mesh.count(Tag::Interface), 50);
  EXPECT_EQ(mesh.count(Tag::LeftWall), 10);
  EXPECT_EQ(mesh.count(Tag::RightWall), 10);
  EXPECT_EQ(mesh.count(Tag::Bottom), 25);
  EXPECT_NEAR(mesh.perimeter(), 2 * 5.0 + 2 * 0.35, 1e-12);
  const Vec2 centre(2.5, -0.325);
  for (const Element& e : mesh.elements()) {
    EXPECT_GT(dot(e.midpoint - centre, e.normal), 0.0);  // outward
    const Vec2 expected = e.tag == Tag::Interface  ? Vec2(0, 1)
                          : e.tag == Tag::Bottom   ? Vec2(0, -1)
                          : e.tag == Tag::LeftWall ? Vec2(-1, 0)
                                                   : Vec2(1, 0);
    EXPECT_NEAR(norm(e.normal - expected), 0.0, 1e-15);
  }
  // Interface ordered by increasing x.
  const auto idx = mesh.indices(Tag::Interface);
  for (std::size_t i = 1; i < idx.size(); ++i) {
    EXPECT_LT(mesh[idx[i - 1]].midpoint.x, mesh[idx[i]].midpoint.x);
  }
  // Grading: the vertical element at the bottom is 3x the one at the interface.
  const auto left = mesh.indices(Tag::LeftWall);
  EXPECT_NEAR(mesh[left.back()].length / mesh[left.front()].length, 3.0, 1e-12);
  EXPECT_THROW(rectangular_lower_region(5.0, 0.1, 0.15, 10, 2), std::invalid_argument);
}

TEST(BemInterp, LagrangeCubicIsExactForCubics) {
  const std::vector<double> x = {0.0, 0.1, 0.35, 0.4, 0.9, 1.0};
  std::vector<double> f;
  auto p = [](double t) { return 1.0 - 2.0 * t + 0.5 * t * t - 3.0 * t * t * t; };
  for (double t : x) f.push_back(p(t));
  for (double t : {0.0, 0.05, 0.2, 0.37, 0.66, 0.95, 1.0}) {
    EXPECT_NEAR(lagrange_cubic(x, f, t), p(t), 1e-13);
  }
}

}  // namespace
}  // namespace hywave::bem
