// Lower-region BEM solver of the hybrid MPS-BEM tank (see solver.hpp for the formulation).
#include "hywave/bem/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hywave/bem/kernels.hpp"
#include "hywave/errors.hpp"
#include "hywave/util/parallel.hpp"

namespace hywave::bem {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// y = A x with the rows of A split over the OpenMP threads (Eigen threads only matrix-matrix
/// products). Each row's sum is Eigen's, whatever the split, so the result does not depend on
/// the scheduling; small products stay on one thread.
void threaded_product(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) {
  const Eigen::Index rows = a.rows();
  const int nt = a.size() >= 100000 ? omp_get_max_threads() : 1;
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), T = omp_get_num_threads();
    const auto lo = Eigen::Index(par::block_begin(std::size_t(rows), t, T)),
               hi = Eigen::Index(par::block_begin(std::size_t(rows), t + 1, T));
    if (hi > lo) y.segment(lo, hi - lo).noalias() = a.middleRows(lo, hi - lo) * x;
  }
}

/// y = A x for a single-precision A, sums in double, rows split over the threads as in the
/// product above. Each row's sum runs in a fixed order, so the result does not depend on the
/// scheduling.
void threaded_product_single(const RowMajorMatrixF& a, const Eigen::VectorXd& x,
                             Eigen::VectorXd& y) {
  const Eigen::Index rows = a.rows(), cols = a.cols();
  const int nt = a.size() >= 100000 ? omp_get_max_threads() : 1;
  const double* xv = x.data();
#pragma omp parallel for schedule(static) num_threads(nt)
  for (Eigen::Index i = 0; i < rows; ++i) {
    const float* row = a.data() + i * cols;
    double s = 0.0;
#pragma omp simd reduction(+ : s)
    for (Eigen::Index j = 0; j < cols; ++j) s += double(row[j]) * xv[j];
    y(i) = s;
  }
}

}  // namespace

int lagrange_cubic_weights(std::span<const double> x, double xq, double w[4]) {
  const int n = static_cast<int>(x.size());
  if (n <= 1) {
    w[0] = 1.0;
    return 0;
  }
  // Interval j with x[j] <= xq < x[j+1] (clamped), stencil j-1 .. j+2 shifted inside [0, n).
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  int j = static_cast<int>(it - x.begin()) - 1;
  j = std::clamp(j, 0, n - 2);
  const int m = std::min(n, 4);
  const int first = std::clamp(j - 1, 0, n - m);
  for (int a = 0; a < 4; ++a) w[a] = 0.0;
  for (int a = first; a < first + m; ++a) {
    double v = 1.0;
    for (int b = first; b < first + m; ++b) {
      if (b != a) v *= (xq - x[b]) / (x[a] - x[b]);
    }
    w[a - first] = v;
  }
  return first;
}

double lagrange_cubic(std::span<const double> x, std::span<const double> f, double xq) {
  const int n = static_cast<int>(x.size());
  if (n == 0) return 0.0;
  double w[4];
  const int first = lagrange_cubic_weights(x, xq, w);
  const int m = std::min(n, 4);
  double result = 0.0;
  for (int a = 0; a < m; ++a) result += w[a] * f[first + a];
  return result;
}

void LowerRegionSolver::build_nodes() {
  const int ne = static_cast<int>(mesh_.size());
  double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (const auto& e : mesh_.elements()) {
    for (Vec2 p : {e.p0, e.p1}) {
      xmin = std::min(xmin, p.x);
      xmax = std::max(xmax, p.x);
      zmin = std::min(zmin, p.z);
      zmax = std::max(zmax, p.z);
    }
  }
  region_size_ = std::max(xmax - xmin, zmax - zmin);
  const double tol = 1e-9 * region_size_;
  // Merge coincident end points into nodes (O(E * nodes), done once).
  auto find_or_add = [&](Vec2 p) {
    for (std::size_t i = 0; i < node_pos_.size(); ++i) {
      if (norm(node_pos_[i] - p) <= tol) return static_cast<int>(i);
    }
    node_pos_.push_back(p);
    return static_cast<int>(node_pos_.size()) - 1;
  };
  elem_nodes_.resize(ne);
  std::vector<int> starts, ends;
  for (int e = 0; e < ne; ++e) {
    elem_nodes_[e] = {find_or_add(mesh_[e].p0), find_or_add(mesh_[e].p1)};
    if (elem_nodes_[e][0] == elem_nodes_[e][1]) {
      throw std::invalid_argument("bem::LowerRegionSolver: element shorter than the tolerance");
    }
  }
  starts.assign(node_pos_.size(), 0);
  ends.assign(node_pos_.size(), 0);
  for (const auto& en : elem_nodes_) {
    ++starts[en[0]];
    ++ends[en[1]];
  }
  for (std::size_t i = 0; i < node_pos_.size(); ++i) {
    if (starts[i] != 1 || ends[i] != 1) {
      throw std::invalid_argument(
          "bem::LowerRegionSolver: the mesh is not a single closed, consistently oriented polygon");
    }
  }
}

LowerRegionSolver::LowerRegionSolver(BoundaryMesh mesh) : mesh_(std::move(mesh)) {
  const auto t_assembly = std::chrono::steady_clock::now();
  const int ne = static_cast<int>(mesh_.size());
  if (ne < 3) throw std::invalid_argument("bem::LowerRegionSolver: fewer than 3 elements");
  build_nodes();
  const int n = n_nodes();

  // Classify: a node touched by an interface element is a Dirichlet (interface) node.
  std::vector<char> is_interface(n, 0);
  bool any_interface = false;
  wall_element_slot_.assign(ne, -1);
  for (int e = 0; e < ne; ++e) {
    const Element& el = mesh_[e];
    if (el.tag == Tag::Interface) {
      if (std::abs(el.normal.x) > 1e-12 || el.normal.z < 0.0) {
        throw std::invalid_argument(
            "bem::LowerRegionSolver: interface elements must be horizontal with outward normal +z");
      }
      is_interface[elem_nodes_[e][0]] = is_interface[elem_nodes_[e][1]] = 1;
      any_interface = true;
    } else {
      wall_element_slot_[e] = static_cast<int>(wall_elements_.size());
      wall_elements_.push_back(e);
    }
  }
  if (!any_interface) {
    throw std::invalid_argument("bem::LowerRegionSolver: mesh has no interface element");
  }
  for (int i = 0; i < n; ++i) (is_interface[i] ? interface_nodes_ : wall_nodes_).push_back(i);
  std::stable_sort(interface_nodes_.begin(), interface_nodes_.end(),
                   [this](int a, int b) { return node_pos_[a].x < node_pos_[b].x; });
  const int ni = n_interface();
  const int nq = n_walls();
  slot_of_node_.assign(n, -1);
  for (int k = 0; k < ni; ++k) slot_of_node_[interface_nodes_[k]] = k;
  for (int k = 0; k < n_wall_nodes(); ++k) slot_of_node_[wall_nodes_[k]] = ni + k;
  interface_x_.resize(ni);
  for (int k = 0; k < ni; ++k) interface_x_(k) = node_pos_[interface_nodes_[k]].x;
  x_min_ = interface_x_(0);
  x_max_ = interface_x_(ni - 1);

  // Assembly. Row i = collocation at node i. H is dense (node x node); the G terms go straight
  // into M (interface q unknown) or B (prescribed wall q).
  Eigen::MatrixXd h_mat = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs_operator = Eigen::MatrixXd::Zero(n, ni + nq);  // B
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const Vec2 xi = node_pos_[i];
    for (int e = 0; e < ne; ++e) {
      const Element& el = mesh_[e];
      const auto [n0, n1] = elem_nodes_[e];
      const LinearElementIntegrals in = integrate_element_linear(xi, el.p0, el.p1);
      h_mat(i, n0) += in.dgdn0;
      h_mat(i, n1) += in.dgdn1;
      const int k = wall_element_slot_[e];
      if (k < 0) {  // interface element: q unknown at its two (interface) nodes
        system(i, slot_of_node_[n0]) -= in.g0;
        system(i, slot_of_node_[n1]) -= in.g1;
      } else {
        rhs_operator(i, ni + 2 * k) += in.g0;
        rhs_operator(i, ni + 2 * k + 1) += in.g1;
      }
    }
    // c_i + H_ii from the constant-potential identity: c_i + sum_j H_ij = 0.
    h_mat(i, i) = 0.0;
    h_mat(i, i) = -h_mat.row(i).sum();
    for (int j = 0; j < n; ++j) {
      const int s = slot_of_node_[j];
      if (s < ni) {
        rhs_operator(i, s) -= h_mat(i, j);
      } else {
        system(i, s) += h_mat(i, j);
      }
    }
  }

  // Differentiation weights for u = dphi/dx on the (possibly non-uniform) interface nodes:
  // derivative of the 3-point Lagrange interpolant at x_c (second order).
  du_weights_.setZero(ni, 3);
  du_first_.setZero(ni);
  if (ni == 2) {
    const double hx = interface_x_(1) - interface_x_(0);
    for (int c = 0; c < 2; ++c) {
      du_weights_(c, 0) = -1.0 / hx;
      du_weights_(c, 1) = 1.0 / hx;
    }
  }
  for (int c = 0; ni >= 3 && c < ni; ++c) {
    const int f = std::clamp(c - 1, 0, ni - 3);
    du_first_(c) = f;
    const double xc = interface_x_(c);
    for (int a = 0; a < 3; ++a) {
      const double xa = interface_x_(f + a);
      double denom = 1.0;
      for (int b = 0; b < 3; ++b) {
        if (b != a) denom *= xa - interface_x_(f + b);
      }
      double numer = 0.0;
      for (int b = 0; b < 3; ++b) {
        if (b == a) continue;
        double prod = 1.0;
        for (int e = 0; e < 3; ++e) {
          if (e != a && e != b) prod *= xc - interface_x_(f + e);
        }
        numer += prod;
      }
      du_weights_(c, a) = numer / denom;
    }
  }
  // Corner nodes where the interface meets a vertical wall: there u is the wall's normal
  // velocity (its prescribed flux), not a one-sided difference of phi.
  for (int end = 0; end < 2; ++end) {
    corner_slot_[end] = -1;
    const int node = interface_nodes_[end == 0 ? 0 : ni - 1];
    for (std::size_t k = 0; k < wall_elements_.size(); ++k) {
      const Element& el = mesh_[wall_elements_[k]];
      if (std::abs(el.normal.x) < 0.99) continue;
      for (int a = 0; a < 2; ++a)
        if (elem_nodes_[wall_elements_[k]][a] == node) {
          corner_slot_[end] = ni + 2 * static_cast<int>(k) + a;
          corner_nx_[end] = el.normal.x;
        }
    }
  }
  assembly_s_ = seconds_since(t_assembly);

  const auto t_factor = std::chrono::steady_clock::now();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(system);
  rcond_ = lu.rcond();
  if (!(rcond_ > 1e-14)) {
    throw SimulationError(
        "bem::LowerRegionSolver: singular BEM system (rcond = " + std::to_string(rcond_) + ")");
  }
  // S = M^-1 B, once: each step is then one dense product unknowns = S known, which threads,
  // instead of B's product and two triangular solves, which do not.
  solution_operator_ = lu.solve(rhs_operator);
  factorization_s_ = seconds_since(t_factor);

  known_.setZero(ni + nq);
  q_interface_.setZero(ni);
  phi_walls_.setZero(n_wall_nodes());
  phi_nodes_.setZero(n);
  q_ends_.setZero(2 * ne);
  u_nodes_.setZero(ni);
  w_nodes_.setZero(ni);
}

std::vector<int> LowerRegionSolver::wall_slots(Tag t) const {
  std::vector<int> out;
  for (std::size_t k = 0; k < wall_elements_.size(); ++k) {
    if (mesh_[wall_elements_[k]].tag == t) {
      out.push_back(static_cast<int>(2 * k));
      out.push_back(static_cast<int>(2 * k + 1));
    }
  }
  return out;
}

std::vector<Vec2> LowerRegionSolver::wall_slot_points() const {
  std::vector<Vec2> out;
  out.reserve(n_walls());
  for (int e : wall_elements_) {
    out.push_back(mesh_[e].p0);
    out.push_back(mesh_[e].p1);
  }
  return out;
}

void LowerRegionSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface) {
  if (phi_interface.size() != n_interface()) {
    throw std::invalid_argument("bem::LowerRegionSolver::solve: phi_interface has wrong size");
  }
  known_.head(n_interface()) = phi_interface;
  known_.tail(n_walls()).setZero();
  back_substitute();
}

void LowerRegionSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& phi_interface,
                              const Eigen::Ref<const Eigen::VectorXd>& q_walls) {
  if (phi_interface.size() != n_interface() || q_walls.size() != n_walls()) {
    throw std::invalid_argument("bem::LowerRegionSolver::solve: input of wrong size");
  }
  known_.head(n_interface()) = phi_interface;
  known_.tail(n_walls()) = q_walls;
  back_substitute();
}

void LowerRegionSolver::back_substitute() {
  const int ni = n_interface();
  // M x = B k  =>  x = S k. All buffers are preallocated. A step needs only the interface flux,
  // S's first ni rows; the wall potentials are formed when asked for (complete_walls), which
  // halves the bytes of the per-step product (S is 34 MB at l0 = 0.005 m in the 5 m channel,
  // streamed from memory every step). Each row's sum is the one the whole product made (all
  // columns, Eigen's order), so the results are the same to the bit; dropping the wall columns
  // while the walls are still would halve it again but changes the rounding of the sums.
  threaded_product(solution_operator_.topRows(ni), known_, q_interface_);
  walls_stale_ = true;
  for (int k = 0; k < ni; ++k) phi_nodes_(interface_nodes_[k]) = known_(k);
  for (int e = 0; e < static_cast<int>(mesh_.size()); ++e) {
    const int k = wall_element_slot_[e];
    for (int a = 0; a < 2; ++a) {
      q_ends_(2 * e + a) =
          k < 0 ? q_interface_(slot_of_node_[elem_nodes_[e][a]]) : known_(ni + 2 * k + a);
    }
  }
  compute_interface_velocity();
}

const Eigen::MatrixXd& LowerRegionSolver::interface_flux_operator() {
  if (flux_operator_.size() == 0) {
    // Columns of M^-1 B for the interface data, restricted to the interface-flux unknowns.
    const int ni = n_interface();
    flux_operator_ = solution_operator_.topLeftCorner(ni, ni);
    flux_operator_f_ = flux_operator_.cast<float>();
  }
  return flux_operator_;
}

void LowerRegionSolver::interface_velocity_response(const Eigen::VectorXd& dphi,
                                                    Eigen::VectorXd& du, Eigen::VectorXd& dw) {
  interface_flux_operator();  // builds Q and its single-precision copy on first use
  dw.resize(n_interface());
  threaded_product_single(flux_operator_f_, dphi, dw);
  interface_velocity_from(dphi, nullptr, du, dw);
}

void LowerRegionSolver::compute_interface_velocity() {
  w_nodes_ = q_interface_;  // outward normal of the lower region on the interface is +z
  interface_velocity_from(known_.head(n_interface()), &known_, u_nodes_, w_nodes_);
}

void LowerRegionSolver::interface_velocity_from(const Eigen::Ref<const Eigen::VectorXd>& phi,
                                                const Eigen::VectorXd* known, Eigen::VectorXd& u,
                                                Eigen::VectorXd& w) const {
  const int ni = n_interface();
  const int m = std::min(ni, 3);
  u.resize(ni);
  for (int c = 0; c < ni; ++c) {
    const int f = du_first_(c);
    double v = 0.0;
    for (int a = 0; a < m; ++a) v += du_weights_(c, a) * phi(f + a);
    u(c) = v;
  }
  for (int end = 0; end < 2; ++end) {
    if (corner_slot_[end] < 0 || ni < 3) continue;
    const int c = end == 0 ? 0 : ni - 1, c1 = end == 0 ? 1 : ni - 2, c2 = end == 0 ? 2 : ni - 3;
    u(c) = known ? (*known)(corner_slot_[end]) * corner_nx_[end] : 0.0;
    // The flux at a Dirichlet/Neumann corner is the BEM's least accurate value (the field is
    // singular there for general data). Along a vertical wall u = U(z) is uniform, so
    // dw/dx = du/dz = 0 at the corner: take w from the parabola with zero slope through the
    // next two nodes (uniform spacing), w_c = (4 w_1 - w_2) / 3.
    w(c) = (4.0 * w(c1) - w(c2)) / 3.0;
  }
}

Vec2 LowerRegionSolver::interface_velocity_at(double x) const {
  const double xq = std::clamp(x, x_min_, x_max_);
  const auto n = static_cast<std::size_t>(n_interface());
  const std::span<const double> xs(interface_x_.data(), n);
  return Vec2(lagrange_cubic(xs, std::span<const double>(u_nodes_.data(), n), xq),
              lagrange_cubic(xs, std::span<const double>(w_nodes_.data(), n), xq));
}

void LowerRegionSolver::interface_velocity_at(std::span<const double> x,
                                              std::span<Vec2> out) const {
  if (x.size() != out.size()) {
    throw std::invalid_argument("bem::LowerRegionSolver::interface_velocity_at: size mismatch");
  }
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = interface_velocity_at(x[i]);
}

void LowerRegionSolver::complete_walls() const {
  if (!walls_stale_) return;
  const int nwn = n_wall_nodes();
  threaded_product(solution_operator_.bottomRows(nwn), known_, phi_walls_);
  for (int k = 0; k < nwn; ++k) phi_nodes_(wall_nodes_[k]) = phi_walls_(k);
  walls_stale_ = false;
}

double LowerRegionSolver::potential_at(Vec2 p) const {
  complete_walls();
  double phi = 0.0;
  for (std::size_t e = 0; e < mesh_.size(); ++e) {
    const Element& el = mesh_[e];
    const LinearElementIntegrals in = integrate_element_linear(p, el.p0, el.p1);
    phi += q_ends_(2 * e) * in.g0 + q_ends_(2 * e + 1) * in.g1 -
           phi_nodes_(elem_nodes_[e][0]) * in.dgdn0 - phi_nodes_(elem_nodes_[e][1]) * in.dgdn1;
  }
  return phi;
}

Vec2 LowerRegionSolver::gradient_at(Vec2 p) const {
  const double hstep = 1e-6 * region_size_;
  return Vec2(
      (potential_at(p + Vec2(hstep, 0.0)) - potential_at(p - Vec2(hstep, 0.0))) / (2.0 * hstep),
      (potential_at(p + Vec2(0.0, hstep)) - potential_at(p - Vec2(0.0, hstep))) / (2.0 * hstep));
}

}  // namespace hywave::bem
