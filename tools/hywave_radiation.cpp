// Linear-theory references for a 2D floating section (hywave::bem::RadiationSolver): added mass
// and radiation damping per unit width at given periods, and the uncoupled heave and roll
// natural periods with their linear damping ratios. Prints one JSON object on stdout.
//
// Usage:
//   hywave_radiation --hull "x0,z0;x1,z1;..." --depth H [--mass M | --density-ratio S]
//                    [--inertia I] [--cog X,Z] [--periods "T1,T2,..."] [--natural]
//                    [--rho 1000] [--g 9.81] [--elements-per-wavelength N]
//                    [--elements-per-body-length N]
// The hull is a closed polygon at rest, z = 0 the calm water level [m]. Defaults:
//   mass     rho * V (V the submerged area: the hull as given floats at rest) [kg/m];
//            --density-ratio S gives S * rho * (whole polygon area) instead;
//   cog      centroid of the whole polygon (uniform body) [m];
//   inertia  roll inertia about the cog of the uniform polygon of that mass [kg m^2/m];
//   restoring heave C = rho g B_wl; roll C = rho g (I_wp + V (z_B - z_G)), I_wp = B_wl^3 / 12,
//            V, z_B the submerged area and its centroid (all per unit width).
// Roll is about the cog (A, B "roll" entries are about that point). The natural periods are
// uncoupled (sway-roll coupling ignored): T = 2 pi sqrt((M + A(2 pi/T)) / C).
// Errors (bad options, bad geometry) go to stderr with exit code 2.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hywave/bem/kernels.hpp"
#include "hywave/bem/radiation.hpp"
#include "hywave/geometry/polygon.hpp"

namespace {

using hywave::Vec2;
using namespace hywave::bem;

std::vector<double> parse_list(const std::string& s, char sep) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    std::size_t used = 0;
    const double v = std::stod(item, &used);
    if (item.find_first_not_of(" \t", used) != std::string::npos) {
      throw std::invalid_argument("not a number: '" + item + "'");
    }
    out.push_back(v);
  }
  return out;
}

Vec2 parse_point(const std::string& s) {
  const std::vector<double> v = parse_list(s, ',');
  if (v.size() != 2) throw std::invalid_argument("expected x,z, got '" + s + "'");
  return {v[0], v[1]};
}

std::vector<Vec2> parse_hull(const std::string& s) {
  std::vector<Vec2> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.find_first_not_of(" \t") != std::string::npos) out.push_back(parse_point(item));
  }
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string matrix(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) {
    s += i ? ", [" : "[";
    for (int j = 0; j < 3; ++j) s += (j ? ", " : "") + num(m(i, j));
    s += "]";
  }
  return s + "]";
}

std::string waves(const std::array<std::complex<double>, 3>& a) {
  std::string s = "[";
  for (int k = 0; k < 3; ++k) s += (k ? ", " : "") + num(std::abs(a[k]));
  return s + "]";
}

std::string natural_json(const NaturalPeriod& n, double restoring, double inertia) {
  return "{\"period\": " + num(n.period) + ", \"omega\": " + num(n.omega) +
         ", \"inertia\": " + num(inertia) + ", \"restoring\": " + num(restoring) +
         ", \"added_mass\": " + num(n.added_mass) + ", \"damping\": " + num(n.damping) +
         ", \"damping_ratio\": " + num(n.damping_ratio) + ", \"solves\": " +
         std::to_string(n.iterations) + "}";
}

int run(int argc, char** argv) {
  std::string hull_s, periods_s, cog_s;
  double depth = 0.0, mass = -1.0, density_ratio = -1.0, inertia = -1.0;
  bool natural = false;
  RadiationOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--hull") hull_s = value();
    else if (a == "--depth") depth = std::stod(value());
    else if (a == "--mass") mass = std::stod(value());
    else if (a == "--density-ratio") density_ratio = std::stod(value());
    else if (a == "--inertia") inertia = std::stod(value());
    else if (a == "--cog") cog_s = value();
    else if (a == "--periods") periods_s = value();
    else if (a == "--natural") natural = true;
    else if (a == "--rho") opt.density = std::stod(value());
    else if (a == "--g") opt.gravity = std::stod(value());
    else if (a == "--elements-per-wavelength") opt.elements_per_wavelength = std::stod(value());
    else if (a == "--elements-per-body-length") opt.elements_per_body_length = std::stod(value());
    else if (a == "--help" || a == "-h") {
      std::printf("usage: hywave_radiation --hull \"x0,z0;x1,z1;...\" --depth H [--mass M | "
                  "--density-ratio S] [--inertia I] [--cog X,Z] [--periods \"T1,T2\"] "
                  "[--natural] [--rho R] [--g G] [--elements-per-wavelength N] "
                  "[--elements-per-body-length N]\n");
      return 0;
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  if (hull_s.empty()) throw std::invalid_argument("--hull is required");
  if (!(depth > 0.0)) throw std::invalid_argument("--depth must be > 0");
  if (mass > 0.0 && density_ratio > 0.0) {
    throw std::invalid_argument("give --mass or --density-ratio, not both");
  }
  const std::vector<double> periods = parse_list(periods_s, ',');
  for (double t : periods) {
    if (!(t > 0.0)) throw std::invalid_argument("--periods must be > 0");
  }
  if (periods.empty() && !natural) throw std::invalid_argument("give --periods and/or --natural");

  const std::vector<Vec2> hull = parse_hull(hull_s);
  const WettedSection ws = hydrostatics(hull);  // validates the polygon
  std::vector<Vec2> poly = hull;
  if (poly.size() >= 2 && poly.front() == poly.back()) poly.pop_back();
  const hywave::geometry::AreaProperties pm = hywave::geometry::area_properties(poly);
  const double rho = opt.density, g = opt.gravity;
  if (density_ratio > 0.0) mass = density_ratio * rho * pm.area;
  if (!(mass > 0.0)) mass = rho * ws.area;
  const Vec2 cog = cog_s.empty() ? pm.centroid : parse_point(cog_s);
  if (!(inertia > 0.0)) {
    // Uniform polygon: I_cog = (M / area) J_centroid + M |cog - c|^2.
    inertia = mass / pm.area * pm.polar_moment + mass * norm2(cog - pm.centroid);
  }
  const double c_heave = heave_restoring(ws, rho, g);
  const double c_roll = roll_restoring(ws, cog.z, rho, g);
  const RadiationSolver solver(hull, depth, cog, opt);

  std::string out = "{\n";
  out += "  \"depth\": " + num(depth) + ",\n  \"rho\": " + num(rho) + ",\n  \"g\": " + num(g) + ",\n";
  out += "  \"hydrostatics\": {\"beam\": " + num(ws.beam) + ", \"draft\": " + num(ws.draft) +
         ", \"submerged_area\": " + num(ws.area) + ", \"x_B\": " + num(ws.centroid.x) +
         ", \"z_B\": " + num(ws.centroid.z) + ", \"I_waterplane\": " + num(ws.waterplane_inertia) +
         ", \"GM\": " + num(c_roll / (rho * g * ws.area)) + ", \"hull_area\": " + num(pm.area) +
         "},\n";
  out += "  \"mass\": " + num(mass) + ",\n  \"equilibrium_mass\": " + num(rho * ws.area) + ",\n";
  out += "  \"inertia\": " + num(inertia) + ",\n  \"cog\": [" + num(cog.x) + ", " + num(cog.z) +
         "],\n";
  out += "  \"restoring\": {\"heave\": " + num(c_heave) + ", \"roll\": " + num(c_roll) + "},\n";
  out += "  \"modes\": [\"sway\", \"heave\", \"roll\"],\n  \"results\": [";
  for (std::size_t i = 0; i < periods.size(); ++i) {
    const RadiationResult r = solver.solve(2.0 * kPi / periods[i]);
    out += (i ? ",\n    " : "\n    ");
    out += "{\"period\": " + num(periods[i]) + ", \"omega\": " + num(r.omega) +
           ", \"wavenumber\": " + num(r.wavenumber) + ", \"wavelength\": " + num(r.wavelength) +
           ", \"A\": " + matrix(r.added_mass) + ", \"B\": " + matrix(r.damping) +
           ", \"wave_amplitude_right\": " + waves(r.wave_right) +
           ", \"wave_amplitude_left\": " + waves(r.wave_left) +
           ", \"elements\": " + std::to_string(r.n_elements) + "}";
  }
  out += periods.empty() ? "]" : "\n  ]";
  if (natural) {
    const NaturalPeriod nh = natural_period(solver, Mode::Heave, mass, c_heave);
    out += ",\n  \"natural\": {\n    \"heave\": " + natural_json(nh, c_heave, mass);
    if (c_roll > 0.0) {
      const NaturalPeriod nr = natural_period(solver, Mode::Roll, inertia, c_roll);
      out += ",\n    \"roll\": " + natural_json(nr, c_roll, inertia);
    } else {
      out += ",\n    \"roll\": null";  // GM <= 0: unstable in roll
    }
    out += "\n  }";
  }
  out += "\n}\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hywave_radiation: %s\n", e.what());
    return 2;
  }
}
