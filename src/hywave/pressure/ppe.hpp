// Free-surface detection and assembly of the pressure Poisson equation.
//
// Koshizuka et al. 1998, eq. (11) / seed eq. (3) and Fig. 2, with two common stabilising terms
// (Ikeda et al. 2001; Tanaka & Masunaga 2010 use the same form): a relaxation factor gamma on the
// source and an artificial compressibility alpha. Divided by -rho, for every particle i that
// carries an unknown pressure (fluid or wall, not on the free surface):
//
//   (c / rho) sum_j w_ij (P_i - P_j) + (alpha / dt^2) P_i = gamma / dt^2 (n*_i - n0) / n0,
//   c = 2d / (lambda n0_lap),
//
// For source = "mixed" (Tanaka & Masunaga 2010, eq. 17) the right-hand side becomes
//
//   -(1 - gamma) / dt  div u*_i  +  gamma / dt^2 (n*_i - n0) / n0,
//
// with the MPS divergence model div u_i = d/n0 sum_j (u_j - u_i).(r_j - r_i)/|r_j - r_i|^2 w
// (K&O 1996, eq. 12 applied to a vector), which keeps the pressure of a still or slowly
// deforming fluid free of the noise the number-density term alone produces.
//
// with P_j = 0 on free-surface particles (Dirichlet) and, for dummy particles behind a wall, the
// extrapolation P_j = P_i + rho g (z_i - z_j) - rho a_j.(r_j - r_i) (a Neumann condition
// dP/dn = rho (g - a).n on a wall accelerating with a; the hydrostatic part as in Amaro Junior
// et al.'s PolyMPS), whose terms move to the right-hand side. The matrix is
// symmetric positive definite (w_ij = w_ji), so conjugate gradients apply.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/particles/particle_set.hpp"
#include "hywave/pressure/csr_matrix.hpp"

namespace hywave::pressure {

/// Flags fluid and wall particles with n* < beta n0 as free surface (K&O 1996, eq. 15).
void detect_free_surface(ParticleSet& s, double n0, double beta);

/// The auxiliary test of mps.surface_detection = neighbor_count: a particle that
/// detect_free_surface flagged stays an unknown of the PPE when it has at least `min_count`
/// neighbours within `re` (all kinds, as in its number density): its neighbourhood is full, its
/// deficit of number density comes from spread particles, not from missing ones. Neighbour counts
/// as an auxiliary surface test are used in the MPS literature (e.g. Lee et al. 2011, Comput.
/// Methods Appl. Mech. Engrg. 200); the threshold here is our own. On a still lattice at
/// re = 3.1 l0 (28 neighbours) the top row has 17 and the second 22, the third 27 or more: with
/// min_count = ceil(0.85 x 28) = 24 the calm surface keeps its two flagged rows. The case that
/// asked for it: in the l0 = 0.005 m hybrid channel the fluid layer just above the interface row
/// sits at n* = 0.969 n0 with 28-32 neighbours (0.3-0.7 mm further from the row than l0), so
/// single particles there flicker to P = 0 at 15 cm depth; at dt 1.5 ms a cluster of them next to
/// the left wall (t = 11.1 s) set off the row's runaway that lost fluid.
void keep_full_neighbourhoods_interior(ParticleSet& s, const NeighborList& nl, double re,
                                       int min_count);
/// min_count of keep_full_neighbourhoods_interior for mps.surface_neighbor_ratio `ratio`:
/// ceil(ratio x ref.count0) (24 at 0.85 and re_n = 3.1 l0).
int full_neighbourhood_count(const mps::ReferenceValues& ref, double ratio);

struct PpeSystem {
  CsrMatrix a;
  std::vector<double> b;                   ///< right-hand side [1/s^2]
  std::vector<double> x;                   ///< solution / initial guess [Pa]
  std::vector<std::int32_t> row_of;        ///< particle -> row, -1 if no unknown
  std::vector<std::uint32_t> particle_of;  ///< row -> particle
  std::vector<std::int64_t> row_id;        ///< row -> the particle's stable id (ParticleSet::id)
};

/// Assemble the system into `sys`, reusing its buffers; x is seeded with the particles' current
/// pressure (warm start).
void assemble_ppe(const ParticleSet& s, const NeighborList& nl, const mps::ReferenceValues& ref,
                  const PressureParameters& p, double density, double gravity, double dt,
                  PpeSystem& sys);

/// Right-hand side, for the rows of `sys` (as assembled), of the pressure that answers an
/// acceleration of the solid particles alone: solid particle j accelerating with acceleration[j]
/// (zero for the others) and hence moving dt * acceleration[j] faster, the fluid at rest, n* = n0,
/// no gravity. With the matrix of `sys` this gives the fluid's instantaneous (added-mass)
/// reaction to a solid's acceleration (bodies/rigid_body.hpp); the terms are those of
/// assemble_ppe that depend on the solids' motion.
void solid_response_rhs(const ParticleSet& s, const NeighborList& nl,
                        const mps::ReferenceValues& ref, const PressureParameters& p,
                        double density, double dt, std::span<const Vec2> acceleration,
                        const PpeSystem& sys, std::vector<double>& b);

/// Write the solution back: unknowns from x, surface particles 0, dummies 0; negative pressure
/// clamped to zero when p.negative == "clamp".
void scatter_pressure(const PpeSystem& sys, const PressureParameters& p, ParticleSet& s);

}  // namespace hywave::pressure
