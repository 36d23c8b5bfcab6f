// Fixed boundary mesh of the lower region of the hybrid MPS-BEM tank (see mesh.hpp).
#include "hywave/bem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hywave::bem {

const char* tag_name(Tag t) {
  switch (t) {
    case Tag::Interface:
      return "interface";
    case Tag::LeftWall:
      return "left_wall";
    case Tag::RightWall:
      return "right_wall";
    case Tag::Bottom:
      return "bottom";
  }
  return "?";
}

void BoundaryMesh::add_element(Vec2 p0, Vec2 p1, Tag tag) {
  const Vec2 d = p1 - p0;
  const double len = norm(d);
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw std::invalid_argument("bem::BoundaryMesh: degenerate element");
  }
  Element e;
  e.p0 = p0;
  e.p1 = p1;
  e.midpoint = (p0 + p1) * 0.5;
  e.tangent = d / len;
  e.normal = Vec2(e.tangent.z, -e.tangent.x);
  e.length = len;
  e.tag = tag;
  elements_.push_back(e);
}

std::vector<int> BoundaryMesh::indices(Tag t) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (elements_[i].tag == t) out.push_back(static_cast<int>(i));
  }
  return out;
}

int BoundaryMesh::count(Tag t) const {
  return static_cast<int>(std::count_if(elements_.begin(), elements_.end(),
                                        [t](const Element& e) { return e.tag == t; }));
}

double BoundaryMesh::perimeter() const {
  double s = 0.0;
  for (const auto& e : elements_) s += e.length;
  return s;
}

double BoundaryMesh::max_length() const {
  double m = 0.0;
  for (const auto& e : elements_) m = std::max(m, e.length);
  return m;
}

namespace {
/// Points a = p_0 < ... < p_n = b whose spacings are proportional to the weights w (sum w = sum).
std::vector<double> points_from_weights(double a, double b, const std::vector<double>& w,
                                        double sum) {
  const std::size_t n = w.size();
  std::vector<double> p(n + 1);
  p[0] = a;
  double acc = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    acc += w[i];
    p[i + 1] = a + (b - a) * (acc / sum);
  }
  p[n] = b;
  return p;
}
}  // namespace

std::vector<double> geometric_points(double a, double b, int n, double ratio) {
  if (n < 1) throw std::invalid_argument("bem::geometric_points: n < 1");
  if (!(ratio > 0.0)) throw std::invalid_argument("bem::geometric_points: ratio <= 0");
  // spacing_i = s0 * g^i, g = ratio^(1/(n-1)).
  const double g = n > 1 ? std::pow(ratio, 1.0 / (n - 1)) : 1.0;
  std::vector<double> w(n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    w[i] = std::pow(g, i);
    sum += w[i];
  }
  return points_from_weights(a, b, w, sum);
}

std::vector<double> symmetric_graded_points(double a, double b, int n, double ratio) {
  if (n < 1) throw std::invalid_argument("bem::symmetric_graded_points: n < 1");
  if (!(ratio > 0.0)) throw std::invalid_argument("bem::symmetric_graded_points: ratio <= 0");
  // Weight of spacing i: g^min(i, n-1-i), with g chosen so the middle weight is ~ratio.
  const int half = (n - 1) / 2;
  const double g = half > 0 ? std::pow(ratio, 1.0 / half) : 1.0;
  std::vector<double> w(n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    w[i] = std::pow(g, std::min(i, n - 1 - i));
    sum += w[i];
  }
  return points_from_weights(a, b, w, sum);
}

BoundaryMesh rectangular_lower_region(double lx, double h, double d, int n_interface,
                                      int n_vertical, int n_bottom, const MeshGrading& grading) {
  if (!(lx > 0.0)) throw std::invalid_argument("bem::rectangular_lower_region: lx <= 0");
  if (!(d >= 0.0)) throw std::invalid_argument("bem::rectangular_lower_region: d < 0");
  if (!(h > d)) throw std::invalid_argument("bem::rectangular_lower_region: h <= d");
  if (n_interface < 1 || n_vertical < 1) {
    throw std::invalid_argument("bem::rectangular_lower_region: element count < 1");
  }
  if (n_bottom <= 0) n_bottom = (n_interface + 1) / 2;

  BoundaryMesh mesh;
  const double zi = -d;
  const double zb = -h;

  // 1. Interface, ascending x; each element oriented right -> left (counter-clockwise).
  const double dx = lx / n_interface;
  for (int i = 0; i < n_interface; ++i) {
    const double xa = (i == n_interface - 1) ? lx : (i + 1) * dx;
    const double xb = i * dx;
    mesh.add_element(Vec2(xa, zi), Vec2(xb, zi), Tag::Interface);
  }
  // Vertical point distribution measured downwards from the interface.
  const std::vector<double> s = geometric_points(0.0, h - d, n_vertical, grading.vertical_ratio);
  // 2. Left wall, z from -d down to -h.
  for (int i = 0; i < n_vertical; ++i) {
    mesh.add_element(Vec2(0.0, zi - s[i]), Vec2(0.0, zi - s[i + 1]), Tag::LeftWall);
  }
  // 3. Bottom, x from 0 to lx.
  const std::vector<double> xb = symmetric_graded_points(0.0, lx, n_bottom, grading.bottom_ratio);
  for (int i = 0; i < n_bottom; ++i) {
    mesh.add_element(Vec2(xb[i], zb), Vec2(xb[i + 1], zb), Tag::Bottom);
  }
  // 4. Right wall, z from -h up to -d.
  for (int i = n_vertical; i > 0; --i) {
    mesh.add_element(Vec2(lx, zi - s[i]), Vec2(lx, zi - s[i - 1]), Tag::RightWall);
  }
  return mesh;
}

}  // namespace hywave::bem
