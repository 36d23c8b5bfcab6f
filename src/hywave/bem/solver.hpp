// Linear potential-flow solver of the lower region of the hybrid MPS-BEM tank.
//
// Sueyoshi, Kihara & Kashiwagi (hybrid MPS-BEM), sec. on the lower region and Fig. 3: the lower
// region is solved by a BEM on a fixed mesh, so the influence matrices (G, H, G_I, H_I of Fig. 3)
// are built and the linear system is factorized once; each time step the particle region gives
// phi on the interface z = -d (Dirichlet) and the BEM returns the interface velocity u_I.
//
// Discretization: constant elements, collocation at element midpoints (Brebbia & Dominguez,
// "Boundary Elements: An Introductory Course", ch. 3). At each midpoint xi_i, with the convention
// of kernels.hpp,
//   (1/2) phi_i + sum_j H_ij phi_j = sum_j G_ij q_j,
//   H_ij = int_{Gamma_j} dG/dn dGamma,  G_ij = int_{Gamma_j} G dGamma   (exact integrals),
// q = dphi/dn with the OUTWARD normal of the lower region. Midpoints are never corners, so
// c = 1/2 always and corners need no special treatment (constant elements have no corner node;
// the flux may jump freely there). Unknowns: q on interface (Dirichlet) elements, phi on wall and
// bottom (Neumann) elements. Reordered, the system is M x = B k with k = [phi_I; q_W] the known
// data and x = [q_I; phi_W]. M is LU-factorized once (partial pivoting); B is kept, so a step is
// one mat-vec B k plus two triangular solves, O(N^2), without allocation.
//
// Accuracy: constant elements interpolate the boundary data to O(h); for the smooth fields of
// the tests the midpoint flux error is observed to converge at O(h^2) (midpoint collocation
// super-convergence; see tests/verification/test_bem_convergence.cpp and tools/bem_convergence).
#pragma once
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "hywave/bem/mesh.hpp"
#include "hywave/geometry/vec2.hpp"

namespace hywave::bem {

class LowerRegionSolver {
 public:
  /// Assembles and factorizes. The interface elements (Tag::Interface) must be horizontal with
  /// outward normal +z (a lower region below the interface); all other elements are Neumann.
  /// Throws std::invalid_argument on such a mesh error, SimulationError if the system is singular.
  explicit LowerRegionSolver(BoundaryMesh mesh);

  const BoundaryMesh& mesh() const { return mesh_; }
  int n_interface() const { return static_cast<int>(interface_elements_.size()); }
  int n_walls() const { return static_cast<int>(wall_elements_.size()); }

  /// Mesh indices of the interface elements, sorted by increasing midpoint x. Entry k of
  /// phi_interface / interface_flux() / interface_u() / interface_w() belongs to element
  /// interface_elements()[k].
  const std::vector<int>& interface_elements() const { return interface_elements_; }
  /// Midpoint x of the interface elements (increasing).
  const Eigen::VectorXd& interface_x() const { return interface_x_; }
  /// Mesh indices of the Neumann elements (walls and bottom, mesh order). Entry k of q_walls /
  /// wall_potential() belongs to element wall_elements()[k].
  const std::vector<int>& wall_elements() const { return wall_elements_; }
  /// Positions k in q_walls of the Neumann elements with tag t (e.g. Tag::LeftWall for a piston:
  /// q = dphi/dn = -U there, the outward normal of the left wall being -x).
  std::vector<int> wall_slots(Tag t) const;

  /// One step: phi at the interface midpoints (size n_interface()) and the prescribed outward
  /// normal velocity q = dphi/dn on the Neumann elements (size n_walls()). Back-substitution
  /// only; no heap allocation. Also updates the interface velocities (interface_u/w).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface,
             const Eigen::Ref<const Eigen::VectorXd>& q_walls);
  /// As above with fixed walls (q_walls = 0).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface);

  /// Results of the last solve().
  const Eigen::VectorXd& interface_flux() const { return q_interface_; }  ///< dphi/dz at z=-d
  const Eigen::VectorXd& wall_potential() const { return phi_walls_; }    ///< phi on Neumann elems
  const Eigen::VectorXd& boundary_potential() const { return phi_all_; }  ///< mesh order
  const Eigen::VectorXd& boundary_flux() const { return q_all_; }         ///< mesh order

  /// Interface velocity at the interface midpoints from the last solve(): u = dphi/dx by
  /// second-order (non-uniform) centred differences of the midpoint phi (one-sided 3-point at
  /// the two ends), w = dphi/dz = q (outward normal of the lower region at the interface is +z).
  const Eigen::VectorXd& interface_u() const { return u_mid_; }
  const Eigen::VectorXd& interface_w() const { return w_mid_; }
  /// (u, w) at an arbitrary x on the interface: cubic Lagrange interpolation of the midpoint
  /// values (4 nearest midpoints; the end stencils extrapolate over the half elements next to
  /// the walls). x outside [0, Lx] is clamped to the interface span.
  Vec2 interface_velocity_at(double x) const;
  /// Same for many points; out.size() must equal x.size(). No allocation.
  void interface_velocity_at(std::span<const double> x, std::span<Vec2> out) const;

  /// phi and grad phi at an interior point p by the representation formula
  /// phi(p) = sum_j [q_j int_j G - phi_j int_j dG/dn] with the last solve()'s boundary data.
  /// Accurate for points farther than about one element length from the boundary.
  double potential_at(Vec2 p) const;
  Vec2 gradient_at(Vec2 p) const;

  double assembly_seconds() const { return assembly_s_; }
  double factorization_seconds() const { return factorization_s_; }
  /// Reciprocal condition number estimate of the factorized system (Eigen's rcond()).
  double rcond() const { return rcond_; }

 private:
  void back_substitute();
  void compute_interface_velocity();

  BoundaryMesh mesh_;
  std::vector<int> interface_elements_;
  std::vector<int> wall_elements_;
  std::vector<int> slot_of_element_;  // mesh index -> slot k in [q_I; phi_W] / [phi_I; q_W]
  Eigen::VectorXd interface_x_;
  double x_min_ = 0.0, x_max_ = 0.0;

  Eigen::MatrixXd rhs_operator_;  // B
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  double assembly_s_ = 0.0, factorization_s_ = 0.0, rcond_ = 0.0;

  // Preallocated per-step buffers.
  Eigen::VectorXd known_, rhs_, unknown_;
  Eigen::VectorXd q_interface_, phi_walls_, phi_all_, q_all_;
  Eigen::VectorXd u_mid_, w_mid_;
  // Second-order first-derivative stencil weights on the interface midpoints (3 per point).
  Eigen::Matrix<double, Eigen::Dynamic, 3> du_weights_;
  Eigen::VectorXi du_first_;  // first index of the 3-point stencil of each midpoint
};

/// Cubic Lagrange interpolation of values f at increasing nodes x (size >= 1; fewer than 4 nodes
/// lower the degree) evaluated at xq, using the 4 nodes around xq (end stencils extrapolate).
double lagrange_cubic(std::span<const double> x, std::span<const double> f, double xq);

}  // namespace hywave::bem
