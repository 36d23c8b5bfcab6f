// Linear radiation solver of a 2D floating section (equations and sources in radiation.hpp).
#include "hywave/bem/radiation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hywave/bem/kernels.hpp"
#include "hywave/geometry/polygon.hpp"
#include "hywave/wavemakers/linear_theory.hpp"

namespace hywave::bem {

namespace {

using cd = std::complex<double>;

/// Hull elements next to a vertex, and the first free-surface element, are this fraction of
/// the hull element size; they grow away from the vertex by kHullGrowth per element.
constexpr double kCornerFraction = 0.25;
constexpr double kHullGrowth = 1.2;

/// Which boundary condition an element carries.
enum class Part { Bottom, TruncationRight, FreeSurface, Hull, TruncationLeft };

struct Panel {
  Vec2 p0, p1;    // counter-clockwise around the fluid domain (fluid on the left)
  Vec2 mid;       // collocation point
  Vec2 nu;        // unit normal outward from the fluid domain, (t.z, -t.x)
  double length;  // [m]
  Part part;
};

void add_panel(std::vector<Panel>& out, Vec2 p0, Vec2 p1, Part part) {
  const Vec2 d = p1 - p0;
  const double len = norm(d);
  const Vec2 t = d / len;
  out.push_back({p0, p1, (p0 + p1) * 0.5, Vec2(t.z, -t.x), len, part});
}

/// n uniform elements from p0 to p1.
void add_uniform(std::vector<Panel>& out, Vec2 p0, Vec2 p1, double size, Part part) {
  const int n = std::max(1, static_cast<int>(std::ceil(norm(p1 - p0) / size - 1e-9)));
  for (int i = 0; i < n; ++i) {
    add_panel(out, p0 + (p1 - p0) * (static_cast<double>(i) / n),
              p0 + (p1 - p0) * (static_cast<double>(i + 1) / n), part);
  }
}

/// Break points 0 = s_0 < ... < s_n = length whose spacing starts near `first` and grows by
/// `ratio` up to `cap`; the spacings are scaled at the end so that they sum to `length`.
std::vector<double> graded_breaks(double length, double first, double cap, double ratio) {
  std::vector<double> sizes;
  double total = 0.0, s = std::min(first, cap);
  while (total + 0.5 * s < length) {
    sizes.push_back(s);
    total += s;
    s = std::min(s * ratio, cap);
  }
  if (sizes.empty()) sizes.push_back(length), total = length;
  std::vector<double> breaks{0.0};
  double acc = 0.0;
  for (double si : sizes) breaks.push_back(acc += si * length / total);
  breaks.back() = length;
  return breaks;
}

/// Elements from p0 to p1 of size `cap`, refined geometrically towards both ends (where hull
/// corners and the waterline make the potential singular) from `first`.
void add_graded(std::vector<Panel>& out, Vec2 p0, Vec2 p1, double first, double cap,
                double ratio, Part part) {
  const double len = norm(p1 - p0);
  if (len <= cap) {
    add_panel(out, p0, p1, part);
    return;
  }
  const std::vector<double> half = graded_breaks(0.5 * len, first, cap, ratio);
  std::vector<double> br(half);
  for (std::size_t i = half.size() - 1; i-- > 0;) br.push_back(len - half[i]);
  for (std::size_t i = 0; i + 1 < br.size(); ++i) {
    add_panel(out, p0 + (p1 - p0) * (br[i] / len), p0 + (p1 - p0) * (br[i + 1] / len), part);
  }
}

/// Generalized normal components (n_x, n_z, (x - xr) n_z - (z - zr) n_x) for n = -nu (out of
/// the body into the fluid) at point x.
std::array<double, 3> body_normal(const Panel& e, Vec2 ref) {
  const Vec2 n = -e.nu;
  const Vec2 r = e.mid - ref;
  return {n.x, n.z, r.x * n.z - r.z * n.x};
}

}  // namespace

WettedSection hydrostatics(std::span<const Vec2> hull_in) {
  std::vector<Vec2> hull(hull_in.begin(), hull_in.end());
  if (hull.size() >= 2 && hull.front() == hull.back()) hull.pop_back();
  if (hull.size() < 3) throw std::invalid_argument("hull: fewer than three distinct vertices");
  for (const Vec2& p : hull) {
    if (!is_finite(p)) throw std::invalid_argument("hull: non-finite vertex");
  }
  const double area = geometry::signed_area(hull);
  if (!(std::abs(area) > 0.0)) throw std::invalid_argument("hull: polygon has no area");
  if (geometry::self_intersects(hull)) throw std::invalid_argument("hull: polygon crosses itself");
  if (area < 0.0) std::reverse(hull.begin(), hull.end());  // counter-clockwise from here on

  // Counter-clockwise around the body, the wetted arc runs from the left waterline point (the
  // edge that goes down through z = 0) under the body to the right one (the edge going up).
  const std::size_t n = hull.size();
  auto below = [](Vec2 p) { return p.z < 0.0; };
  int down_edge = -1, up_edge = -1, n_down = 0, n_up = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool b0 = below(hull[i]), b1 = below(hull[(i + 1) % n]);
    if (!b0 && b1) down_edge = static_cast<int>(i), ++n_down;
    if (b0 && !b1) up_edge = static_cast<int>(i), ++n_up;
  }
  if (n_down == 0) {
    throw std::invalid_argument("hull: polygon does not cross z = 0 (not floating at rest)");
  }
  if (n_down != 1 || n_up != 1) {
    throw std::invalid_argument("hull: polygon crosses z = 0 more than twice (only one wetted arc "
                                "with one waterline point on each side is supported)");
  }
  auto crossing = [&](int i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % n];
    const double t = a.z / (a.z - b.z);
    return Vec2(a.x + t * (b.x - a.x), 0.0);
  };
  std::vector<Vec2> arc{crossing(down_edge)};  // left waterline point
  for (std::size_t k = 1; k <= n; ++k) {
    const std::size_t i = (down_edge + k) % n;
    if (!below(hull[i])) break;
    arc.push_back(hull[i]);
  }
  arc.push_back(crossing(up_edge));  // right waterline point
  if (!(arc.back().x > arc.front().x)) {
    throw std::invalid_argument("hull: the waterline points are not ordered left-right (is the "
                                "body inside out or the wetted part overhanging?)");
  }
  WettedSection s;
  s.x_left = arc.front().x;
  s.x_right = arc.back().x;
  s.beam = s.x_right - s.x_left;
  for (const Vec2& p : arc) s.draft = std::max(s.draft, -p.z);
  // Closed by the waterline segment back to the start; counter-clockwise, so its signed area is
  // positive unless the wetted part is degenerate.
  const geometry::AreaProperties wet = geometry::area_properties(arc);
  s.area = geometry::signed_area(arc) > 0.0 ? wet.area : 0.0;
  s.centroid = wet.centroid;
  if (!(s.area > 0.0)) throw std::invalid_argument("hull: submerged part has no area");
  s.waterplane_inertia = s.beam * s.beam * s.beam / 12.0;
  std::reverse(arc.begin(), arc.end());  // right -> left: counter-clockwise around the fluid
  s.contour = std::move(arc);
  return s;
}

double heave_restoring(const WettedSection& s, double density, double gravity) {
  return density * gravity * s.beam;
}

double roll_restoring(const WettedSection& s, double z_cog, double density, double gravity) {
  return density * gravity * (s.waterplane_inertia + s.area * (s.centroid.z - z_cog));
}

RadiationSolver::RadiationSolver(std::span<const Vec2> hull, double depth, Vec2 reference,
                                 RadiationOptions options)
    : section_(hydrostatics(hull)), depth_(depth), reference_(reference), options_(options) {
  if (!(depth > 0.0)) throw std::invalid_argument("radiation: depth must be > 0");
  if (!(section_.draft < depth)) {
    throw std::invalid_argument("radiation: the hull reaches the bottom (draft " +
                                std::to_string(section_.draft) + " m >= depth " +
                                std::to_string(depth) + " m)");
  }
  if (!is_finite(reference)) throw std::invalid_argument("radiation: non-finite reference point");
  const RadiationOptions& o = options_;
  if (!(o.gravity > 0.0) || !(o.density > 0.0) || !(o.elements_per_wavelength >= 4.0) ||
      !(o.elements_per_body_length >= 2.0) || !(o.truncation_length >= 0.0) ||
      !(o.growth_ratio >= 1.0 && o.growth_ratio <= 2.0) || !(o.beach_wavelengths >= 0.5) ||
      !(o.beach_strength > 0.0)) {
    throw std::invalid_argument("radiation: bad options (gravity, density > 0; elements per "
                                "wavelength >= 4, per body length >= 2; truncation >= 0; "
                                "1 <= growth ratio <= 2; beach >= 0.5 wavelengths, "
                                "strength > 0)");
  }
}

RadiationResult RadiationSolver::solve(double omega) const {
  if (!(omega > 0.0)) throw std::invalid_argument("radiation: omega must be > 0 (or +infinity)");
  const RadiationOptions& o = options_;
  const double h = depth_, g = o.gravity, rho = o.density;
  const bool infinite = std::isinf(omega);
  const WettedSection& s = section_;

  RadiationResult res;
  res.omega = omega;
  double k0 = 0.0, big_k = 0.0, lambda = 0.0;
  if (!infinite) {
    big_k = omega * omega / g;
    k0 = wavemakers::wavenumber(omega, h, g);
    lambda = 2.0 * kPi / k0;
    res.wavenumber = k0;
    res.wavelength = lambda;
    const double kh2 = 2.0 * k0 * h;
    res.group_velocity = 0.5 * omega / k0 * (1.0 + (kh2 < 700.0 ? kh2 / std::sinh(kh2) : 0.0));
  } else {
    res.wavenumber = std::numeric_limits<double>::infinity();
  }

  // Layout of each side, measured from the waterline point: near field, the measurement window
  // [reach - lambda, reach] (one wavelength, so that a small reflected wave averages out of the
  // projection), the absorbing beach (reach, reach + beach], the truncation vertical.
  const double reach = o.truncation_length > 0.0 ? o.truncation_length
                       : infinite                ? 3.0 * h
                                                 : std::max(3.0 * h, 0.5 * lambda) + lambda;
  const double beach = infinite ? 0.0 : o.beach_wavelengths * lambda;
  const double side = reach + beach;
  const double x_l = s.x_left - side, x_r = s.x_right + side;
  res.x_truncation_left = x_l;
  res.x_truncation_right = x_r;

  // Element sizes (see the header).
  const double body_size = std::max(s.beam, s.draft) / o.elements_per_body_length;
  const double corner_size = kCornerFraction * body_size;
  const double fs_size = infinite ? 0.25 * h : lambda / o.elements_per_wavelength;
  const double vertical_size = std::min(3.0 * fs_size, h / 8.0);
  const double bottom_size =
      std::min({3.0 * fs_size, 0.25 * h, std::max(0.5 * (h - s.draft), body_size)});

  // Boundary, counter-clockwise around the fluid: bottom, right truncation, right free surface
  // (towards the body), hull (right waterline -> left), left free surface, left truncation.
  std::vector<Panel> mesh;
  add_uniform(mesh, Vec2(x_l, -h), Vec2(x_r, -h), bottom_size, Part::Bottom);
  add_uniform(mesh, Vec2(x_r, -h), Vec2(x_r, 0.0), vertical_size, Part::TruncationRight);
  const std::vector<double> fs_breaks = graded_breaks(side, corner_size, fs_size, o.growth_ratio);
  for (std::size_t i = fs_breaks.size() - 1; i > 0; --i) {
    add_panel(mesh, Vec2(s.x_right + fs_breaks[i], 0.0), Vec2(s.x_right + fs_breaks[i - 1], 0.0),
              Part::FreeSurface);
  }
  for (std::size_t i = 0; i + 1 < s.contour.size(); ++i) {
    add_graded(mesh, s.contour[i], s.contour[i + 1], corner_size, body_size, kHullGrowth,
               Part::Hull);
  }
  for (std::size_t i = 0; i + 1 < fs_breaks.size(); ++i) {
    add_panel(mesh, Vec2(s.x_left - fs_breaks[i], 0.0), Vec2(s.x_left - fs_breaks[i + 1], 0.0),
              Part::FreeSurface);
  }
  add_uniform(mesh, Vec2(x_l, 0.0), Vec2(x_l, -h), vertical_size, Part::TruncationLeft);
  const int n = static_cast<int>(mesh.size());
  res.n_elements = n;

  // Distance of a free-surface panel from its waterline point [m].
  auto fs_distance = [&](const Panel& e) {
    return e.mid.x > s.x_right ? e.mid.x - s.x_right : s.x_left - e.mid.x;
  };

  // Per element: q = alpha phi + beta_k (Robin/Neumann), or phi = 0 (free surface at omega =
  // infinity; the unknown is then q).
  std::vector<cd> alpha(n, 0.0);
  std::vector<char> dirichlet(n, 0);
  Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(n, 3);
  Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(n, 3);
  for (int j = 0; j < n; ++j) {
    switch (mesh[j].part) {
      case Part::FreeSurface:
        if (infinite) {
          dirichlet[j] = 1;
        } else {
          // dphi/dz = K phi (outward normal +z); in the beach K (1 - i mu / omega) with the
          // Rayleigh damping mu = mu_max ((d - reach) / beach)^4 (Phi_tt + mu Phi_t + g Phi_z = 0):
          // a smooth (C^3) onset over three wavelengths reflects < 1e-3 of the wave (measured
          // by the truncation test: a quadratic ramp over two wavelengths left 2.5 % in A_11 at
          // kh = 0.8, where damping also changes Re k).
          const double xi = std::max(0.0, (fs_distance(mesh[j]) - reach) / beach);
          const double xi2 = xi * xi;
          alpha[j] = big_k * cd(1.0, -o.beach_strength * xi2 * xi2);
        }
        break;
      case Part::TruncationLeft:
      case Part::TruncationRight:
        // Outgoing for e^{i omega t}: phi ~ e^{-/+ i k0 x}, so dphi/dnu = -i k0 phi on both.
        if (!infinite) alpha[j] = cd(0.0, -k0);
        break;
      case Part::Hull: {
        const auto nk = body_normal(mesh[j], reference_);
        for (int k = 0; k < 3; ++k) beta(j, k) = -nk[k];  // dphi/dnu = -dphi/dn = -n_k
        break;
      }
      case Part::Bottom:
        break;
    }
  }
  Eigen::MatrixXcd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const ElementIntegrals ij = integrate_element(mesh[i].mid, mesh[j].p0, mesh[j].p1);
      if (dirichlet[j]) {
        m(i, j) = -ij.g;
      } else {
        m(i, j) = (i == j ? 0.5 : 0.0) + ij.dgdn - alpha[j] * ij.g;
        for (int k = 0; k < 3; ++k) rhs(i, k) += ij.g * beta(j, k);
      }
    }
  }
  const Eigen::MatrixXcd u = Eigen::PartialPivLU<Eigen::MatrixXcd>(m).solve(rhs);

  // Forces: A_jk - i B_jk / omega = -rho int phi_k n_j ds.
  Eigen::Matrix3cd force = Eigen::Matrix3cd::Zero();
  for (int e = 0; e < n; ++e) {
    if (mesh[e].part != Part::Hull) continue;
    const auto nj = body_normal(mesh[e], reference_);
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) force(j, k) += u(e, k) * nj[j] * mesh[e].length;
    }
  }
  res.added_mass = -rho * force.real();
  res.damping = infinite ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(rho * omega * force.imag());

  // Far field: project the free-surface phi of the measurement window on the outgoing wave
  // e^{-/+ i k0 (x - x_c)}; a reflected wave e^{+/- i k0 x} integrates to zero over the
  // window's whole wavelength.
  if (!infinite) {
    const double xc = s.x_centre();
    const double w0 = std::max(0.0, reach - lambda);
    std::array<cd, 3> pr{}, pl{};
    double lr = 0.0, ll = 0.0;
    for (int e = 0; e < n; ++e) {
      if (mesh[e].part != Part::FreeSurface) continue;
      const double d = fs_distance(mesh[e]);
      if (d < w0 || d > reach) continue;
      const double x = mesh[e].mid.x, len = mesh[e].length;
      const bool right = x > xc;
      const cd back = std::exp(cd(0.0, right ? k0 * (x - xc) : k0 * (xc - x)));
      for (int k = 0; k < 3; ++k) (right ? pr : pl)[k] += u(e, k) * back * len;
      (right ? lr : ll) += len;
    }
    const cd eta_factor(0.0, -omega / g);  // eta = -(1/g) dPhi/dt = -(i omega / g) phi
    for (int k = 0; k < 3; ++k) {
      res.wave_right[k] = eta_factor * pr[k] / lr;
      res.wave_left[k] = eta_factor * pl[k] / ll;
    }
  }
  return res;
}

NaturalPeriod natural_period(const RadiationSolver& solver, Mode mode, double inertia,
                             double restoring, double tolerance) {
  if (mode == Mode::Sway) throw std::invalid_argument("natural_period: sway has no restoring");
  if (!(inertia > 0.0) || !(restoring > 0.0)) {
    throw std::invalid_argument("natural_period: mass/inertia and restoring must be > 0");
  }
  const int k = static_cast<int>(mode);
  NaturalPeriod out;
  // residual f(T) = T - 2 pi sqrt((M + A(2 pi / T)) / C); records the solution at T.
  auto residual = [&](double t) {
    const RadiationResult r = solver.solve(2.0 * kPi / t);
    ++out.iterations;
    const double a = r.added_mass(k, k), b = r.damping(k, k);
    if (!(inertia + a > 0.0)) throw std::runtime_error("natural_period: M + A <= 0");
    out.period = t;
    out.omega = 2.0 * kPi / t;
    out.added_mass = a;
    out.damping = b;
    out.damping_ratio = b / (2.0 * out.omega * (inertia + a));
    return t - 2.0 * kPi * std::sqrt((inertia + a) / restoring);
  };
  // Fixed-point step from the dry period, then secant steps on f (falls back to the fixed
  // point step if the secant leaves T > 0 or stalls).
  double t0 = 2.0 * kPi * std::sqrt(inertia / restoring);
  double f0 = residual(t0);
  double t1 = t0 - f0;
  for (int it = 0; it < 40; ++it) {
    const double f1 = residual(t1);
    if (std::abs(f1) <= tolerance * t1) return out;
    double t2 = (f1 != f0) ? t1 - f1 * (t1 - t0) / (f1 - f0) : t1 - f1;
    if (!(t2 > 0.0) || !std::isfinite(t2)) t2 = t1 - f1;
    t0 = t1, f0 = f1, t1 = t2;
  }
  throw std::runtime_error("natural_period: no convergence in 40 iterations");
}

}  // namespace hywave::bem
