// The lower region's velocity a few spacings below the interface row, from its values along the
// row: what the row's dummy particles carry with interface.dummy_velocity = potential
// (interface.hpp says why).
//
// Below the row the flow is potential: irrotational (du/dz = dw/dx) and divergence-free
// (dw/dz = -du/dx). A Taylor series in the depth a below the row, with those two identities
// turning every z-derivative into x-derivatives along the row, gives to second order
//   u(z - a) = u - a dw/dx - a^2/2 d2u/dx2,     w(z - a) = w + a du/dx - a^2/2 d2w/dx2,
// exact for any depth of water (no deep-water assumption); for a wave of wavenumber k the error
// is ~(k a)^3/6 of the velocity (0.03 % for the T = 1 s, h = 0.5 m channel's wave at a = 3 cm).
// The field it gives the dummies has divergence a k^2 w instead of the row-copy's k w.
// The derivatives are central differences on the row's nodes (spacing h).
//
// Only the smooth part of the change with depth is kept: it is low-passed by the binomial filter
// of `lowpass_width` nodes (response cos^(w-1)(k h / 2), 0.985 for 100 nodes per wavelength at
// w = 31), so at the scale of a few nodes a dummy keeps its row particle's velocity. Without a
// low-pass the row roughened and particles passed through it within 2.4-3.6 s in the sloshing
// tank (l0 = 0.01 m): the MPS pressure's node-scale noise reaches the row's velocity, and its
// differences would put a noisy divergence into the PPE source next to the row.
//
// Across the end walls (no normal flow) u is continued oddly and w evenly, the parities of
// dphi/dx and dphi/dz at a still wall; the terms take the parity of the component they change.
// A per-node weight (0 to 1) scales the change: the caller leaves it out under a wave maker's
// footprint.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstddef>
#include <vector>

namespace hywave::coupling {

/// Index i of nodes 0..n-1 continued across the ends by reflection about the end nodes (period
/// 2(n - 1)), as the interface's filters continue data across the end walls; `sign` becomes -1
/// where an odd continuation changes the value's sign.
inline int reflected_index(int i, int n, bool odd, double& sign) {
  sign = 1.0;
  if (n == 1) return 0;
  const int period = 2 * (n - 1);
  i = ((i % period) + period) % period;
  if (i < n) return i;
  if (odd) sign = -1.0;
  return period - i;
}

class DepthContinuation {
 public:
  DepthContinuation() = default;
  /// `nodes` nodes at spacing h [m]; binomial low-pass over `lowpass_width` (odd) nodes;
  /// `weight` per node (empty: all 1).
  DepthContinuation(std::size_t nodes, double h, int lowpass_width,
                    const std::vector<double>& weight = {});

  bool empty() const { return nodes_ == 0; }

  /// The x-derivative terms for the row's nodal (u, w); once per velocity field, then du and dw
  /// give the change at any depth.
  void prepare(const Eigen::VectorXd& u, const Eigen::VectorXd& w);
  /// The change (du, dw) of the velocity from the row to depth a [m] below it at node k
  /// (after prepare).
  double du(std::size_t k, double a) const { return -a * wx_[k] - 0.5 * a * a * uxx_[k]; }
  double dw(std::size_t k, double a) const { return a * ux_[k] - 0.5 * a * a * wxx_[k]; }

 private:
  std::size_t nodes_ = 0;
  // W B D, each with the parity of the component it changes, assembled once (~33 entries a row)
  Eigen::SparseMatrix<double, Eigen::RowMajor> wx_op_, uxx_op_, ux_op_, wxx_op_;
  Eigen::VectorXd wx_, uxx_, ux_, wxx_;
};

}  // namespace hywave::coupling
