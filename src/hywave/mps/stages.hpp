// The particle stages of one MPS time step (Koshizuka et al. 1998; seed Fig. 2), as free
// functions that state what they read and write. Positions are advanced in place: after
// explicit_step they hold r*, after pressure_correction r^{n+1}.
#pragma once
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::mps {

/// u* = u^n + dt (g + nu lap u^n), r* = r^n + dt u* for fluid particles (seed Fig. 2, first line).
/// Reads position, velocity, kind; writes velocity and position of fluid particles.
/// `lap_scratch` is a reused buffer.
void explicit_step(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                   double kinematic_viscosity, double gravity, double dt,
                   std::vector<Vec2>& lap_scratch);

/// Pairs of particles closer than `distance` that approach each other exchange momentum with
/// restitution e (Lee et al. 2011's collision model for MPS); a wall counts as infinitely heavy.
/// Reads position, velocity, kind; writes velocity and position (r += dt du) of fluid particles.
void collisions(ParticleSet& s, const NeighborList& nl, double distance, double restitution,
                double dt, std::vector<Vec2>& du_scratch);

/// n_i at the current positions for every particle, counting all kinds (K&O 1996, eq. 4).
void update_number_density(ParticleSet& s, const NeighborList& nl, double re_n);

/// u^{n+1} = u* - dt/rho grad P, r^{n+1} = r* + dt (u^{n+1} - u*) for fluid particles, with the
/// stabilised gradient of K&O 1996 eq. (13) (P_j - min_neighbourhood P). Dummies carry no
/// pressure of their own: particle i sees them at its hydrostatic extrapolation, as in the PPE.
/// `gradient_model`: "minimum" (K&O 1996 eq. 13), "corrected_minimum" (eq. 13 multiplied by the
/// corrective matrix of Khayyer & Gotoh 2011) or "symmetric" ((P_i + P_j) pair form).
/// Reads position, pressure, kind; writes velocity and position.
void pressure_correction(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                         double density, double gravity, double dt,
                         const std::string& gradient_model,
                         std::vector<Vec2>& grad_scratch);

/// Particle shifting (Lind et al. 2012, JCP 231, eqs. 9-11; the MPS form used by Khayyer et al.
/// 2017, JCP 332, "optimized particle shifting"): each fluid particle moves by
///   dr_i = -D grad C_i,  grad C_i = d/n0 sum_j (r_j - r_i)/|r_j - r_i|^2 w_ij  (all kinds),
/// D = coefficient l0^2, i.e. away from crowded neighbours, which keeps the lattice even. Near the
/// free surface (the particle or a neighbour within re flagged) the component along the surface
/// normal is removed, dr = (I - n n) dr (Lind et al. 2012, eq. 11), with n the neighbourhood-
/// averaged grad C, so the surface does not diffuse outward. |dr| is capped at `max_shift`.
/// The velocity is carried to the new position by a first-order Taylor expansion,
/// u_i += (dr_i . grad) u_i (MPS gradient, K&O 1996 eq. 12). Reads position, velocity, kind,
/// surface; writes position and velocity of fluid particles. Scratch buffers are reused.
void particle_shifting(ParticleSet& s, const NeighborList& nl, const ReferenceValues& ref,
                       double coefficient, double max_shift, std::vector<Vec2>& grad_c,
                       std::vector<Vec2>& shift, std::vector<Vec2>& du);

}  // namespace hywave::mps
