// Linear potential-flow solver of the lower region of the hybrid MPS-BEM tank.
//
// Sueyoshi, Kihara & Kashiwagi (hybrid MPS-BEM), sec. on the lower region and Fig. 3: the lower
// region is solved by a BEM on a fixed mesh, so the influence matrices (G, H, G_I, H_I of Fig. 3)
// are built and the linear system is factorized once; each time step the particle region gives
// phi on the interface z = -d (Dirichlet) and the BEM returns the interface velocity u_I.
//
// Discretization: continuous LINEAR elements, collocation at the nodes (element end points;
// Brebbia & Dominguez, "Boundary Elements: An Introductory Course", ch. 3.3). At each node xi_i,
// with the convention of kernels.hpp,
//   c_i phi_i + sum_j H_ij phi_j = sum_e sum_{a=0,1} G_iea q_ea,
//   H_ij = sum over elements of int dG/dn N_a,  G_iea = int_e G N_a   (exact integrals),
// q = dphi/dn with the OUTWARD normal of the lower region. phi is continuous (one value per
// node); q is stored per element end, so it may jump at corners. Corners: c_i + H_ii is taken
// from the constant-potential (rigid-body) identity c_i + sum_j H_ij = 0 (Brebbia & Dominguez
// sec. 3.5), which gives c = 1/4 at the 90-degree corners without computing angles. A corner
// between the interface and a wall is a Dirichlet node: its phi is known, the unknown is the
// interface-side flux; the wall-side flux there is prescribed. A wall/bottom corner has phi
// unknown and both fluxes prescribed. So unknowns = nodes, no double nodes are needed.
// Unknowns: q at interface (Dirichlet) nodes, phi at wall and bottom (Neumann) nodes. Reordered,
// the system is M x = B k with k = [phi_I; q_W] the known data and x = [q_I; phi_W]. M is
// LU-factorized once (partial pivoting) and the solution operator S = M^-1 B formed from it once
// (O(N^3), like the factorization), so a step is one mat-vec x = S k, O(N^2), threaded over rows,
// without allocation.
//
// Accuracy: linear elements interpolate phi and q to O(h^2); the interface flux converges at
// O(h^2) in the max norm for smooth fields (see tests/verification/test_bem_convergence.cpp
// and tools/bem_convergence). Constant elements were tried first and dropped: they leave an
// O(1) flux error on the elements next to the corners, where the piecewise-constant potential
// of the adjacent wall has unbalanced jumps (see git history).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <span>
#include <vector>

#include "hywave/bem/mesh.hpp"
#include "hywave/geometry/vec2.hpp"

namespace hywave::bem {

/// Single-precision row-major dense matrix (the flux operator's copy for the implicit coupling).
using RowMajorMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class LowerRegionSolver {
 public:
  /// Assembles and factorizes. The mesh must be a closed polygon (element end points shared);
  /// the interface elements (Tag::Interface) must be horizontal with outward normal +z; all other
  /// elements are Neumann. Throws std::invalid_argument on such a mesh error, SimulationError if
  /// the system is singular.
  explicit LowerRegionSolver(BoundaryMesh mesh);

  const BoundaryMesh& mesh() const { return mesh_; }
  int n_nodes() const { return static_cast<int>(node_pos_.size()); }
  /// Number of interface nodes (interface elements + 1, corner nodes included).
  int n_interface() const { return static_cast<int>(interface_nodes_.size()); }
  /// Number of Neumann nodes (wall and bottom nodes that are not interface nodes).
  int n_wall_nodes() const { return static_cast<int>(wall_nodes_.size()); }
  /// Number of prescribed wall fluxes: 2 per Neumann element (at p0 and at p1).
  int n_walls() const { return 2 * static_cast<int>(wall_elements_.size()); }

  /// Node positions; node i is the collocation point of row i.
  const std::vector<Vec2>& node_positions() const { return node_pos_; }
  /// Node indices (n0, n1) of element e (its p0 and p1).
  std::array<int, 2> element_nodes(int e) const { return elem_nodes_[e]; }
  /// Node indices of the interface nodes, sorted by increasing x; entry k of phi_interface /
  /// interface_flux() / interface_u() / interface_w() belongs to node interface_nodes()[k].
  const std::vector<int>& interface_nodes() const { return interface_nodes_; }
  /// x of the interface nodes (increasing; first 0, last Lx for the rectangular tank).
  const Eigen::VectorXd& interface_x() const { return interface_x_; }
  /// Node indices of the Neumann nodes; entry k of wall_potential() belongs to wall_nodes()[k].
  const std::vector<int>& wall_nodes() const { return wall_nodes_; }
  /// Mesh indices of the Neumann elements. q_walls(2k) is the prescribed outward flux
  /// q = dphi/dn at p0 of element wall_elements()[k], q_walls(2k + 1) the one at its p1.
  const std::vector<int>& wall_elements() const { return wall_elements_; }
  /// Positions in q_walls of the fluxes of the Neumann elements with tag t (e.g. Tag::LeftWall
  /// for a piston: q = dphi/dn = -U there, the outward normal of the left wall being -x).
  std::vector<int> wall_slots(Tag t) const;
  /// Point of each q_walls slot (the element end it belongs to); size n_walls().
  std::vector<Vec2> wall_slot_points() const;

  /// One step: phi at the interface nodes (size n_interface()) and the prescribed outward normal
  /// velocity q = dphi/dn at the Neumann element ends (size n_walls()). Back-substitution only;
  /// no heap allocation. Also updates the interface velocities (interface_u/w).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface,
             const Eigen::Ref<const Eigen::VectorXd>& q_walls);
  /// As above with fixed walls (q_walls = 0).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface);

  /// Results of the last solve().
  const Eigen::VectorXd& interface_flux() const { return q_interface_; }  ///< dphi/dz at z=-d
  const Eigen::VectorXd& wall_potential() const {  ///< at wall_nodes()
    complete_walls();
    return phi_walls_;
  }
  const Eigen::VectorXd& node_potential() const {  ///< at all nodes
    complete_walls();
    return phi_nodes_;
  }
  /// Flux at element ends: entry 2e (p0) and 2e + 1 (p1) of element e, mesh order.
  const Eigen::VectorXd& element_flux() const { return q_ends_; }

  /// Interface velocity at the interface nodes from the last solve(): u = dphi/dx by
  /// second-order (non-uniform) 3-point differences of the nodal phi (at a corner with a
  /// vertical wall: the wall's prescribed normal velocity, and w from the parabola with zero
  /// slope through the next two nodes), w = dphi/dz = q elsewhere (outward normal of the lower
  /// region at the interface is +z).
  const Eigen::VectorXd& interface_u() const { return u_nodes_; }
  const Eigen::VectorXd& interface_w() const { return w_nodes_; }
  /// The interface flux as a linear map of the interface potential with the walls still
  /// (q_I = Q phi_I; ni x ni), built on first use from the factorization and kept.
  const Eigen::MatrixXd& interface_flux_operator();
  /// Change of the nodal interface velocity (du = d(dphi)/dx, dw = Q dphi) for a change dphi of
  /// the interface potential, walls still; does not touch the state of the last solve(). Q is
  /// applied from a single-precision copy (sums in double): the implicit coupling applies it at
  /// every iteration of the pressure solve, and 4-byte entries halve the bytes that
  /// memory-bound product streams; the response is then exact to a relative 1e-7 or so, far below
  /// the solve's tolerance, and the step's own BEM solve stays in double.
  void interface_velocity_response(const Eigen::VectorXd& dphi, Eigen::VectorXd& du,
                                   Eigen::VectorXd& dw);
  /// (u, w) at an arbitrary x on the interface: cubic Lagrange interpolation of the nodal values
  /// (4 nearest nodes). x outside the interface span is clamped to it.
  Vec2 interface_velocity_at(double x) const;
  /// Same for many points; out.size() must equal x.size(). No allocation.
  void interface_velocity_at(std::span<const double> x, std::span<Vec2> out) const;

  /// phi at an interior point p by the representation formula
  /// phi(p) = sum_e sum_a [q_ea int_e G N_a - phi_ea int_e dG/dn N_a] with the last solve()'s data.
  /// Accurate for points farther than about one element length from the boundary.
  double potential_at(Vec2 p) const;
  /// grad phi at an interior point: central differences of potential_at (step 1e-6 of the
  /// region size; the representation is analytic inside, so this is accurate to ~1e-9).
  Vec2 gradient_at(Vec2 p) const;

  double assembly_seconds() const { return assembly_s_; }
  /// The LU factorization and the solution operator S formed from it.
  double factorization_seconds() const { return factorization_s_; }
  /// Reciprocal condition number estimate of the factorized system (Eigen's rcond()).
  double rcond() const { return rcond_; }

 private:
  void build_nodes();
  void back_substitute();
  /// The wall potentials of the last solve(), formed on first request after it (a step itself
  /// needs only the interface flux).
  void complete_walls() const;
  void compute_interface_velocity();
  /// u from the interface potential phi by the difference stencil, and the corner values of u
  /// and w (w holds the flux on entry): u at a corner is the wall's prescribed velocity taken
  /// from `known` ([phi_I; q_W]), or 0 (walls still) when `known` is null.
  void interface_velocity_from(const Eigen::Ref<const Eigen::VectorXd>& phi,
                               const Eigen::VectorXd* known, Eigen::VectorXd& u,
                               Eigen::VectorXd& w) const;

  BoundaryMesh mesh_;
  std::vector<Vec2> node_pos_;
  std::vector<std::array<int, 2>> elem_nodes_;
  std::vector<int> interface_nodes_;
  std::vector<int> wall_nodes_;
  std::vector<int> wall_elements_;
  std::vector<int> wall_element_slot_;  // mesh element -> k in wall_elements_ (-1: interface)
  std::vector<int> slot_of_node_;       // node -> slot in [q_I; phi_W] and [phi_I; ...]
  Eigen::VectorXd interface_x_;
  double x_min_ = 0.0, x_max_ = 0.0, region_size_ = 1.0;

  Eigen::MatrixXd solution_operator_;  // S = M^-1 B: unknowns = S known
  Eigen::MatrixXd flux_operator_;      // Q, lazily
  RowMajorMatrixF flux_operator_f_;    // Q in single precision
  double assembly_s_ = 0.0, factorization_s_ = 0.0, rcond_ = 0.0;

  // Preallocated per-step buffers.
  Eigen::VectorXd known_;
  Eigen::VectorXd q_interface_, q_ends_;
  mutable Eigen::VectorXd phi_walls_, phi_nodes_;  // wall part formed by complete_walls()
  mutable bool walls_stale_ = false;
  Eigen::VectorXd u_nodes_, w_nodes_;
  // Second-order first-derivative stencil weights on the interface nodes (3 per node).
  Eigen::Matrix<double, Eigen::Dynamic, 3> du_weights_;
  Eigen::VectorXi du_first_;                // first index of the 3-point stencil of each node
  std::array<int, 2> corner_slot_{-1, -1};  // slot in known_ of the wall flux at each end node
  std::array<double, 2> corner_nx_{0.0, 0.0};
};

/// Cubic Lagrange interpolation of values f at increasing nodes x (size >= 1; fewer than 4 nodes
/// lower the degree) evaluated at xq, using the 4 nodes around xq (end stencils extrapolate).
double lagrange_cubic(std::span<const double> x, std::span<const double> f, double xq);
/// The weights of that interpolation: value = sum_a w[a] f[first + a] for a < min(n, 4); returns
/// first (w[a] = 0 beyond the stencil).
int lagrange_cubic_weights(std::span<const double> x, double xq, double w[4]);

}  // namespace hywave::bem
