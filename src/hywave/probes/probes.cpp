#include "hywave/probes/probes.hpp"

#include <cmath>
#include <limits>

#include "hywave/io/json.hpp"

namespace hywave::probes {

double pressure_at(const ParticleSet& s, const mps::ReferenceValues& ref, Vec2 p) {
  const double re2 = ref.re_n * ref.re_n;
  double wsum = 0.0, psum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] == Kind::Dummy) continue;
    const double r2 = norm2(s.position[i] - p);
    if (r2 >= re2) continue;
    // Clip r at l0/4 so that a probe sitting on a particle does not see an infinite weight.
    const double w = mps::weight(std::max(std::sqrt(r2), 0.25 * ref.l0), ref.re_n);
    wsum += w;
    psum += w * s.pressure[i];
  }
  return wsum > 0.0 ? psum / wsum : 0.0;
}

double elevation_at(const ParticleSet& s, double l0, double x) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid && std::abs(s.position[i].x - x) <= l0)
      top = std::max(top, s.position[i].z);
  return std::isfinite(top) ? top + 0.5 * l0 : std::numeric_limits<double>::quiet_NaN();
}

double front(const ParticleSet& s, double l0) {
  double xmax = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid) xmax = std::max(xmax, s.position[i].x);
  return xmax + 0.5 * l0;
}

std::vector<ProbeSpec> case_probes(const Case& c) {
  std::vector<ProbeSpec> out = c.probes;
  if (!c.gauges.enabled) return out;
  const double step = c.gauges.step;
  const long n = static_cast<long>(std::floor((c.gauges.to - c.gauges.from) / step + 1e-9));
  for (long k = 0; k <= n; ++k) {
    ProbeSpec p;
    p.kind = "elevation";
    p.x = c.gauges.from + static_cast<double>(k) * step;
    p.name = "eta_" + std::to_string(std::lround(p.x * 1000.0));
    out.push_back(p);
  }
  return out;
}

ProbeSet::ProbeSet(std::vector<ProbeSpec> specs, const mps::ReferenceValues& ref)
    : specs_(std::move(specs)), ref_(ref) {}

std::vector<std::string> ProbeSet::names() const {
  std::vector<std::string> n;
  for (const auto& p : specs_) n.push_back(p.name);
  return n;
}

void ProbeSet::sample(const ParticleSet& s, std::vector<double>& values) const {
  values.resize(specs_.size());
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const ProbeSpec& p = specs_[k];
    if (p.kind == "pressure") values[k] = pressure_at(s, ref_, {p.x, p.z});
    else if (p.kind == "elevation") values[k] = elevation_at(s, ref_.l0, p.x);
    else values[k] = front(s, ref_.l0);
  }
}

std::string ProbeSet::definitions_json() const {
  // A JSON array of objects; JsonObject holds objects only, so join them here.
  std::string out = "[";
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const ProbeSpec& p = specs_[k];
    io::JsonObject o;
    o.add("name", p.name).add("kind", p.kind);
    if (p.kind != "front") o.add("x", p.x);
    if (p.kind == "pressure") o.add("z", p.z);
    out += (k ? ",\n  " : "\n  ") + o.str(0);
  }
  return out + "\n]\n";
}

}  // namespace hywave::probes
