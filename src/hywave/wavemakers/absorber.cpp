#include "hywave/wavemakers/absorber.hpp"

#include <algorithm>
#include <cmath>

namespace hywave::wavemakers {

Absorber::Absorber(double x_end, double length, double strength)
    : x0_(x_end - length), length_(length), strength_(strength) {}

Absorber::Absorber(const Case& c)
    : Absorber(c.channel.length, c.absorber.length, c.absorber.strength) {}

double Absorber::coefficient(double x) const {
  if (x <= x0_) return 0.0;
  const double xi = std::min(1.0, (x - x0_) / length_);
  return strength_ * xi * xi;
}

void Absorber::damp(ParticleSet& s, double dt) const {
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid || s.position[i].x <= x0_) continue;
    s.velocity[i] *= std::exp(-coefficient(s.position[i].x) * dt);
  }
}

void Absorber::damp(std::span<const double> x, std::span<double> v, double dt) const {
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] > x0_) v[k] *= std::exp(-coefficient(x[k]) * dt);
}

}  // namespace hywave::wavemakers
