#include "hywave/mps/stages.hpp"

#include <algorithm>
#include <cmath>

#include "hywave/mps/operators.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::mps {

void explicit_step(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                   double kinematic_viscosity, double gravity, double dt,
                   std::vector<Vec2>& lap) {
  const std::size_t n = s.size();
  lap.resize(n);
  const auto& vel = s.velocity;
  const bool viscous = kinematic_viscosity > 0.0;
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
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
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    Vec2 acc{0.0, 0.0};
    for (std::uint32_t j : nl.within(i, distance)) {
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
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i)
    s.number_density[i] =
        number_density_at(i, s.position, nl, re_n, [](std::size_t) { return true; });
}

void pressure_correction(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                         double density, double gravity, double dt,
                         const std::string& gradient_model, std::vector<Vec2>& grad) {
  const std::size_t n = s.size();
  grad.resize(n);
  const double re2 = ref.re_n * ref.re_n;
  const auto& p = s.pressure;
  const bool corrected = gradient_model == "corrected_minimum";
  const bool symmetric = gradient_model == "symmetric";
  auto carries_pressure = [&](std::size_t j) { return s.kind[j] != Kind::Dummy; };
  // Neighbourhood minimum P^_i of K&O 1996 eq. (13) over the neighbours that carry pressure,
  // taken for each fluid particle just before its gradient (its neighbours then in cache; the
  // symmetric form does not use it).
  auto neighbourhood_minimum = [&](std::size_t i) {
    double m = p[i];
    for (std::uint32_t j : nl.within(i, ref.re_n))
      if (carries_pressure(j) && norm2(s.position[j] - s.position[i]) < re2) m = std::min(m, p[j]);
    return m;
  };
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    // Dummies take the extrapolation P_j = P_i + rho g (z_i - z_j) - rho a_j.(r_j - r_i), as in
    // the PPE (a_j: acceleration of a moving wall, zero for fixed ones).
    const double rho_g = density * gravity;
    auto pressure_seen = [&](std::size_t j) {
      if (s.kind[j] != Kind::Dummy) return p[j];
      return p[i] + rho_g * (s.position[i].z - s.position[j].z) -
             density * dot(s.acceleration[j], s.position[j] - s.position[i]);
    };
    if (symmetric) {
      // Pairwise antisymmetric form (P_i + P_j): the MPS analogue of the momentum-conserving
      // SPH pressure gradient (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, eq. 3.3, equal
      // densities); equal and opposite pair forces, so noise is not pumped into the lattice.
      grad[i] = gradient_at(i, s.position, nl, [&](std::size_t j) { return pressure_seen(j) + p[i]; },
                            0.0, ref.re_n, ref.n0, [](std::size_t) { return true; });
      continue;
    }
    const double p_ref = neighbourhood_minimum(i);
    if (!corrected) {
      grad[i] = gradient_at(i, s.position, nl, pressure_seen, p_ref, ref.re_n, ref.n0,
                            [](std::size_t) { return true; });
      continue;
    }
    // Corrective matrix of Khayyer & Gotoh 2011 (J. Comput. Phys. 230, eqs. 23-25):
    // grad P_i = C_i d/n0 sum_j (P_j - P_ref) r_ij/r^2 w, C_i = [d/n0 sum_j w r_ij (x) r_ij / r^2]^-1,
    // exact for linear fields on any particle arrangement, including truncated neighbourhoods.
    Vec2 g{0.0, 0.0};
    double mxx = 0.0, mxz = 0.0, mzz = 0.0;
    for_each_within(i, s.position, nl, ref.re_n,
                    [&](std::size_t j, Vec2 d, double r2, double, double w) {
                      if (r2 == 0.0) return;
                      g += d * ((pressure_seen(j) - p_ref) * w / r2);
                      mxx += d.x * d.x * w / r2;
                      mxz += d.x * d.z * w / r2;
                      mzz += d.z * d.z * w / r2;
                    });
    const double k = kDim / ref.n0;
    g = g * k;
    mxx *= k; mxz *= k; mzz *= k;
    const double det = mxx * mzz - mxz * mxz;
    // Only where the neighbourhood is nearly complete (det = 1 on a full lattice): at the free
    // surface the matrix is near-singular and its inverse would amplify the stabilising
    // (P_i - P^_i) part of the sum into spurious forces that feed energy into the flow.
    if (!s.surface[i] && det > 0.5) {
      g = Vec2{(mzz * g.x - mxz * g.z) / det, (mxx * g.z - mxz * g.x) / det};
    }
    grad[i] = g;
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

void particle_shifting(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                       double coefficient, double max_shift, std::vector<Vec2>& grad_c,
                       std::vector<Vec2>& shift, std::vector<Vec2>& du) {
  const std::size_t n = s.size();
  grad_c.resize(n);
  shift.resize(n);
  du.resize(n);
  const double re = ref.re_n, re2 = re * re;
  const auto& pos = s.position;
  // Pass 1: concentration gradient grad C_i (Lind et al. 2012, eq. 9, with the MPS kernel
  // gradient of K&O 1996 eq. 12 applied to C = 1), for every particle that is not a dummy.
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 g{0.0, 0.0};
    if (s.kind[i] != Kind::Dummy)
      for (std::uint32_t j : nl.within(i, re)) {
        const Vec2 d = pos[j] - pos[i];
        const double r2 = norm2(d);
        if (r2 >= re2 || r2 == 0.0) continue;
        g += d * ((re / std::sqrt(r2) - 1.0) / r2);
      }
    grad_c[i] = g * (kDim / ref.n0);
  }
  const double D = coefficient * ref.l0 * ref.l0;
  const double cap2 = max_shift * max_shift;
  // Pass 2: the shift, tangential only near the surface, and the velocity carried along.
#pragma omp parallel for schedule(dynamic, par::kNeighborChunk)
  for (std::size_t i = 0; i < n; ++i) {
    shift[i] = Vec2{0.0, 0.0};
    du[i] = Vec2{0.0, 0.0};
    if (s.kind[i] != Kind::Fluid) continue;
    Vec2 dr = grad_c[i] * (-D);
    bool near_surface = s.surface[i];
    Vec2 normal_sum = grad_c[i];  // smoothed inward direction: grad C points into the fluid
    for (std::uint32_t j : nl.within(i, re)) {
      const double r2 = norm2(pos[j] - pos[i]);
      if (r2 >= re2 || r2 == 0.0) continue;
      if (s.surface[j]) near_surface = true;
      if (s.kind[j] != Kind::Dummy) normal_sum += grad_c[j] * (re / std::sqrt(r2) - 1.0);
    }
    if (near_surface) {
      const double m2 = norm2(normal_sum);
      if (m2 > 0.0) {
        const Vec2 nrm = normal_sum / std::sqrt(m2);
        dr -= nrm * dot(dr, nrm);  // Lind et al. 2012, eq. 11
      }
    }
    const double d2 = norm2(dr);
    if (d2 > cap2) dr = dr * (max_shift / std::sqrt(d2));
    shift[i] = dr;
    Vec2 dv{0.0, 0.0};  // (dr . grad) u over all neighbours (dummies carry the wall velocity)
    for (std::uint32_t j : nl.within(i, re)) {
      const Vec2 d = pos[j] - pos[i];
      const double r2 = norm2(d);
      if (r2 >= re2 || r2 == 0.0) continue;
      dv += (s.velocity[j] - s.velocity[i]) * (dot(dr, d) * (re / std::sqrt(r2) - 1.0) / r2);
    }
    du[i] = dv * (kDim / ref.n0);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    s.position[i] += shift[i];
    s.velocity[i] += du[i];
  }
}

}  // namespace hywave::mps
