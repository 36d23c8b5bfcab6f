// The data exchange across the MPS/BEM interface (seed paper, Fig. 3 and eq. 4).
//
// The interface group is the wall row at z = -d (with its dummy layers below), whose particles
// move with the lower region's velocity (dPhi/dx, dPhi/dz). The chain from pressure to that
// velocity is linear:
//   rate_i = -P_i/rho - g z_i                at the row's particles         (eq. 4)
//   -> 3rd-order Lagrange interpolation to the fixed BEM nodes, then a filter (binomial,
//      running average as in the paper, quadratic Savitzky-Golay, or none)
//   -> Phi_nodes += dt * rate                (linearised Bernoulli, integrated in time)
//   -> BEM back-substitution: interface flux w = dPhi/dz, and u = dPhi/dx by differences
//   -> cubic Lagrange interpolation to every particle of the group at its x.
// (Moving the row vertically only, as the paper's Fig. 5 suggests, was tried: neighbouring
// columns then separate and let fluid particles fall through the row.) The BEM's upper boundary
// is the row itself, z = -(d + l0/2); the polyline z = -d is where the fluid sees its boundary.
//
// Two ways to step it (case key interface.coupling):
//  * explicit (the paper's): before the pressure solve, Phi advances with the previous step's
//    pressure and the row moves with the resulting velocity. The interface then lags the
//    pressure by a step; the lower region's inertia is fed back explicitly, an added-mass loop
//    whose gain grows with resolution: waves come out too long and fine spacings go unstable.
//  * implicit: the row first moves with its old velocity; its velocity in the pressure
//    equation's source is v(P^{n+1}) = v_ref + R (P^{n+1} - P^n), with v_ref the chain above fed
//    with P^n, and R = dv/dP the (dense) linear response of the chain: so the PPE solves for the
//    pressure and the interface motion together (a monolithic, Dirichlet-to-Neumann coupled
//    projection). The PPE term is -C x, C x = d(source)/dv . R x, applied matrix-free
//    (apply_implicit). After the solve Phi is committed with P^{n+1}, the row gets
//    v^{n+1} = v(P^{n+1}) and its positions are corrected to r^n + dt v^{n+1}.
#pragma once
#include <memory>
#include <vector>

#include "hywave/bem/solver.hpp"
#include "hywave/io/case.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/particles/particle_set.hpp"
#include "hywave/pressure/ppe.hpp"

namespace hywave::coupling {

/// Filters of the interface data (case key interface.smoothing).
void running_average(std::span<const double> in, int width, std::span<double> out);
void savitzky_golay(std::span<const double> in, int width, std::span<double> out);
void binomial(std::span<const double> in, int width, std::span<double> out);

class HybridInterface {
 public:
  explicit HybridInterface(const Case& c);

  bool implicit() const { return implicit_; }

  /// Before the pressure solve. Explicit: Phi advances with the present pressure and the group
  /// gets the new velocity (the caller then moves it). Implicit: the caller has already moved the
  /// group with its old velocity; the group gets v_ref (see above).
  void begin_step(ParticleSet& s, double dt);

  /// Implicit only, after the PPE is assembled: the rows whose source depends on the group's
  /// velocity and their coefficients d(source)/dv. div_coef multiplies sum_j w/r^2 (v_j - v_i).r_ij
  /// (the divergence part of the source) and nd_coef multiplies n*_i - n0 (number-density part);
  /// both as in pressure::assemble_ppe.
  void prepare_implicit(const ParticleSet& s, const NeighborList& nl, const pressure::PpeSystem& sys,
                        double re_n, double div_coef, double nd_coef, double dt);
  /// y += -C x for a vector x over the PPE rows (the interface term of the PPE operator).
  void apply_implicit(std::span<const double> x, std::span<double> y) const;

  /// After the pressure solve. Implicit: Phi committed with the new pressure, new velocity of the
  /// group, positions corrected. Explicit: nothing.
  void finish_step(ParticleSet& s, double dt);

  const std::vector<double>& node_x() const { return node_x_; }
  const std::vector<double>& node_phi() const { return phi_; }
  Vec2 velocity_at(double x) const { return bem_->interface_velocity_at(x); }
  double z_bem() const { return z_bem_; }
  double assembly_seconds() const { return bem_->assembly_seconds(); }
  double factorization_seconds() const { return bem_->factorization_seconds(); }
  double solve_seconds() const { return solve_s_; }
  double exchange_seconds() const { return exchange_s_; }

 private:
  void build_layout(const ParticleSet& s);
  /// Lagrange to nodes then filter: per-particle values (row order) -> filtered nodal values.
  void to_nodes(std::span<const double> row_values, std::vector<double>& nodal) const;
  /// Rate of the row's particles from the present pressure and positions (eq. 4).
  void rates(const ParticleSet& s);
  /// Phi_nodes = phi_ + dt * rate, BEM solve, velocities of the group into group_v_.
  void solve_velocities(double dt);

  bool implicit_;
  double density_, gravity_;
  std::string smoothing_;
  int width_;
  double z_bem_;
  std::unique_ptr<bem::LowerRegionSolver> bem_;
  std::vector<double> node_x_, phi_;
  Eigen::VectorXd phi_eigen_;
  double solve_s_ = 0.0, exchange_s_ = 0.0;

  // Layout of the present step (rebuilt each step; buffers reused).
  std::vector<std::uint32_t> row_particles_;  // the row's wall particles, by increasing x
  std::vector<double> row_x_, row_rate_;
  std::vector<std::int32_t> node_first_;      // Lagrange stencils particles -> nodes
  std::vector<std::array<double, 4>> node_w_;
  std::vector<std::uint32_t> group_particles_;  // every particle of the group (wall + dummy)
  std::vector<std::int32_t> group_first_;       // Lagrange stencils nodes -> group particles
  std::vector<std::array<double, 4>> group_w_;
  std::vector<std::int32_t> group_slot_;        // particle -> index in group_particles_ or -1
  std::vector<Vec2> group_v_, group_v_old_;
  mutable std::vector<double> nodal_raw_, nodal_;

  // Implicit term: rows of the PPE coupled to the group, entries (group slot, coefficient).
  double dt_ = 0.0;
  std::vector<std::int32_t> row_ppe_of_row_particle_;  // PPE row of each row particle, or -1
  std::vector<std::uint32_t> coupled_rows_, coupled_start_;
  std::vector<std::pair<std::int32_t, Vec2>> coupled_entries_;
  mutable std::vector<double> x_rate_;
  mutable Eigen::VectorXd dphi_, du_, dw_;
  mutable std::vector<Vec2> dv_;
};

}  // namespace hywave::coupling
