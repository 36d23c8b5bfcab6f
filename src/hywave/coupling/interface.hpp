// The data exchange across the MPS/BEM interface (seed paper, Fig. 3 and eq. 4).
//
// Each step:
//  1. the Bernoulli rate -P_i/rho - g z_i of the interface particles (the wall row of the
//     interface group) is interpolated to the fixed BEM nodes with 3rd-order Lagrange
//     interpolation and filtered (binomial, running average or quadratic Savitzky-Golay). The
//     explicit exchange has an added-mass loop whose gain approaches 1 for short waves
//     (k d >> 1), so the node-to-node wave must be removed: the binomial filter does that.
//  2. the potential at the nodes is advanced, Phi += dt * rate (linearised Bernoulli, eq. 4,
//     integrated at the fixed nodes of the interface);
//  3. the lower region is solved by back-substitution (bem::LowerRegionSolver);
//  4. every particle of the interface group moves with (dPhi/dx, dPhi/dz) at its x. (Moving
//     them vertically only, as the paper's Fig. 5 suggests, was tried: neighbouring columns then
//     separate and let fluid particles fall through the row.)
// The BEM's upper boundary is the interface particles' row, z = -(d + l0/2): the interface
// polyline z = -d is where the particles above see their boundary, as for any wall.
#pragma once
#include <memory>
#include <vector>

#include "hywave/bem/solver.hpp"
#include "hywave/io/case.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::coupling {

/// Filters of the interface data (case key interface.smoothing).
void running_average(std::span<const double> in, int width, std::span<double> out);
void savitzky_golay(std::span<const double> in, int width, std::span<double> out);
void binomial(std::span<const double> in, int width, std::span<double> out);

class HybridInterface {
 public:
  explicit HybridInterface(const Case& c);

  /// Steps 1-3 from the particles' current pressure and position.
  void advance_potential(const ParticleSet& s, double dt);
  /// Step 4: velocity of every particle of the interface group.
  void set_velocities(ParticleSet& s) const;

  const std::vector<double>& node_x() const { return node_x_; }
  const std::vector<double>& node_phi() const { return phi_; }
  Vec2 velocity_at(double x) const { return bem_->interface_velocity_at(x); }
  double z_bem() const { return z_bem_; }
  double assembly_seconds() const { return bem_->assembly_seconds(); }
  double factorization_seconds() const { return bem_->factorization_seconds(); }
  double solve_seconds() const { return solve_s_; }
  double exchange_seconds() const { return exchange_s_; }

 private:
  double density_, gravity_;
  std::string smoothing_;
  int width_;
  double z_bem_;
  std::unique_ptr<bem::LowerRegionSolver> bem_;
  std::vector<double> node_x_, rate_raw_, rate_, phi_;
  std::vector<std::pair<double, double>> samples_;  // (x, rate) of interface particles
  std::vector<double> sx_, sf_;
  Eigen::VectorXd phi_eigen_;
  double solve_s_ = 0.0, exchange_s_ = 0.0;
};

}  // namespace hywave::coupling
