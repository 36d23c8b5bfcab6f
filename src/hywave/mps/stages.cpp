#include "hywave/mps/stages.hpp"

#include <algorithm>
#include <cmath>

#include "hywave/mps/operators.hpp"

namespace hywave::mps {

void explicit_step(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                   double kinematic_viscosity, double gravity, double dt,
                   std::vector<Vec2>& lap) {
  const std::size_t n = s.size();
  lap.resize(n);
  const auto& vel = s.velocity;
  const bool viscous = kinematic_viscosity > 0.0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid || !viscous) continue;
    lap[i] = laplacian_at<Vec2>(
        i, s.position, nl, [&](std::size_t j) { return vel[j]; }, ref.re_lap, ref.n0_lap,
        ref.lambda, [](std::size_t) { return true; });
  }
  const Vec2 g{0.0, -gravity};
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    Vec2 a = g;
    if (viscous) a += lap[i] * kinematic_viscosity;
    s.velocity[i] += a * dt;
    s.position[i] += s.velocity[i] * dt;
  }
}

void collisions(ParticleSet& s, const NeighborList& nl, double distance, double restitution,
                double dt, std::vector<Vec2>& du) {
  const std::size_t n = s.size();
  du.assign(n, Vec2{0.0, 0.0});
  if (distance <= 0.0) return;
  const double d2 = distance * distance;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    Vec2 acc{0.0, 0.0};
    for (std::uint32_t j : nl.of(i)) {
      const Vec2 d = s.position[j] - s.position[i];
      const double r2 = norm2(d);
      if (r2 >= d2 || r2 == 0.0) continue;
      const Vec2 e = d / std::sqrt(r2);
      const double approach = dot(s.velocity[i] - s.velocity[j], e);
      if (approach <= 0.0) continue;
      // Equal masses share the impulse; a wall or dummy particle does not move.
      const double share = s.kind[j] == Kind::Fluid ? 0.5 : 1.0;
      acc -= e * ((1.0 + restitution) * share * approach);
    }
    du[i] = acc;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    s.velocity[i] += du[i];
    s.position[i] += du[i] * dt;
  }
}

void update_number_density(ParticleSet& s, const NeighborList& nl, double re_n) {
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    s.number_density[i] =
        number_density_at(i, s.position, nl, re_n, [](std::size_t) { return true; });
}

void pressure_correction(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                         double density, double gravity, double dt, std::vector<Vec2>& grad,
                         std::vector<double>& min_scratch) {
  const std::size_t n = s.size();
  grad.resize(n);
  const double re2 = ref.re_n * ref.re_n;
  const auto& p = s.pressure;
  auto carries_pressure = [&](std::size_t j) { return s.kind[j] != Kind::Dummy; };
  // Neighbourhood minimum P^_i of K&O 1996 eq. (13), for every particle that carries pressure.
  auto& p_min = min_scratch;
  p_min.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double m = p[i];
    for (std::uint32_t j : nl.of(i))
      if (carries_pressure(j) && norm2(s.position[j] - s.position[i]) < re2) m = std::min(m, p[j]);
    p_min[i] = m;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    // Dummies take the hydrostatic extrapolation P_j = P_i + rho g (z_i - z_j), as in the PPE.
    const double rho_g = density * gravity;
    auto pressure_seen = [&](std::size_t j) {
      return s.kind[j] == Kind::Dummy ? p[i] + rho_g * (s.position[i].z - s.position[j].z) : p[j];
    };
    grad[i] = gradient_at(i, s.position, nl, pressure_seen, p_min[i], ref.re_n, ref.n0,
                          [](std::size_t) { return true; });
  }
  const double f = dt / density;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    const Vec2 du = grad[i] * (-f);
    s.velocity[i] += du;
    s.position[i] += du * dt;
  }
}

}  // namespace hywave::mps
