// Lower-region BEM solver of the hybrid MPS-BEM tank (see solver.hpp for the formulation).
#include "hywave/bem/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hywave/bem/kernels.hpp"
#include "hywave/errors.hpp"

namespace hywave::bem {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double lagrange_cubic(std::span<const double> x, std::span<const double> f, double xq) {
  const int n = static_cast<int>(x.size());
  if (n == 0) return 0.0;
  if (n == 1) return f[0];
  // Interval j with x[j] <= xq < x[j+1] (clamped), stencil j-1 .. j+2 shifted inside [0, n).
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  int j = static_cast<int>(it - x.begin()) - 1;
  j = std::clamp(j, 0, n - 2);
  const int m = std::min(n, 4);
  int first = std::clamp(j - 1, 0, n - m);
  double result = 0.0;
  for (int a = first; a < first + m; ++a) {
    double w = 1.0;
    for (int b = first; b < first + m; ++b) {
      if (b != a) w *= (xq - x[b]) / (x[a] - x[b]);
    }
    result += w * f[a];
  }
  return result;
}

LowerRegionSolver::LowerRegionSolver(BoundaryMesh mesh) : mesh_(std::move(mesh)) {
  const auto t_assembly = std::chrono::steady_clock::now();
  const int n = static_cast<int>(mesh_.size());

  // Interface elements sorted by midpoint x; all other elements are Neumann.
  interface_elements_ = mesh_.indices(Tag::Interface);
  if (interface_elements_.empty()) {
    throw std::invalid_argument("bem::LowerRegionSolver: mesh has no interface element");
  }
  for (int i : interface_elements_) {
    const Element& e = mesh_[i];
    if (std::abs(e.normal.x) > 1e-12 || e.normal.z < 0.0) {
      throw std::invalid_argument(
          "bem::LowerRegionSolver: interface elements must be horizontal with outward normal +z");
    }
  }
  std::stable_sort(interface_elements_.begin(), interface_elements_.end(),
                   [this](int a, int b) { return mesh_[a].midpoint.x < mesh_[b].midpoint.x; });
  for (int i = 0; i < n; ++i) {
    if (mesh_[i].tag != Tag::Interface) wall_elements_.push_back(i);
  }
  const int ni = n_interface();
  slot_of_element_.assign(n, -1);
  for (int k = 0; k < ni; ++k) slot_of_element_[interface_elements_[k]] = k;
  for (int k = 0; k < n_walls(); ++k) slot_of_element_[wall_elements_[k]] = ni + k;

  interface_x_.resize(ni);
  x_min_ = mesh_[interface_elements_.front()].midpoint.x;
  x_max_ = x_min_;
  for (int k = 0; k < ni; ++k) {
    const Element& e = mesh_[interface_elements_[k]];
    interface_x_(k) = e.midpoint.x;
    x_min_ = std::min({x_min_, e.p0.x, e.p1.x});
    x_max_ = std::max({x_max_, e.p0.x, e.p1.x});
  }

  // Assembly, column by column (element j), directly into M and B:
  //   Dirichlet j (slot k): M(:,k) = -G(:,j),  B(:,k) = -(H(:,j) + c I(:,j))
  //   Neumann j (slot k):   M(:,k) = H(:,j) + c I(:,j),  B(:,k) = G(:,j)
  Eigen::MatrixXd system(n, n);
  rhs_operator_.resize(n, n);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < n; ++j) {
    const Element& ej = mesh_[j];
    const int k = slot_of_element_[j];
    const bool dirichlet = ej.tag == Tag::Interface;
    for (int i = 0; i < n; ++i) {
      const ElementIntegrals in = integrate_element(mesh_[i].midpoint, ej.p0, ej.p1);
      const double a = in.dgdn + (i == j ? 0.5 : 0.0);
      if (dirichlet) {
        system(i, k) = -in.g;
        rhs_operator_(i, k) = -a;
      } else {
        system(i, k) = a;
        rhs_operator_(i, k) = in.g;
      }
    }
  }

  // Differentiation weights for u = dphi/dx on the (possibly non-uniform) midpoints:
  // Lagrange 3-point derivative at x_c with stencil x_f, x_f+1, x_f+2 (second order).
  du_weights_.resize(ni, 3);
  du_first_.resize(ni);
  for (int c = 0; c < ni; ++c) {
    if (ni < 3) {
      du_first_(c) = 0;
      du_weights_.row(c).setZero();
      if (ni == 2) {
        const double h = interface_x_(1) - interface_x_(0);
        du_weights_(c, 0) = -1.0 / h;
        du_weights_(c, 1) = 1.0 / h;
      }
      continue;
    }
    const int f = std::clamp(c - 1, 0, ni - 3);
    du_first_(c) = f;
    const double xc = interface_x_(c);
    for (int a = 0; a < 3; ++a) {
      // d/dx of the Lagrange basis l_a at xc.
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
  assembly_s_ = seconds_since(t_assembly);

  const auto t_factor = std::chrono::steady_clock::now();
  lu_.compute(system);
  rcond_ = lu_.rcond();
  factorization_s_ = seconds_since(t_factor);
  if (!(rcond_ > 1e-14)) {
    throw SimulationError("bem::LowerRegionSolver: singular BEM system (rcond = " +
                          std::to_string(rcond_) + ")");
  }

  known_.setZero(n);
  rhs_.setZero(n);
  unknown_.setZero(n);
  q_interface_.setZero(ni);
  phi_walls_.setZero(n_walls());
  phi_all_.setZero(n);
  q_all_.setZero(n);
  u_mid_.setZero(ni);
  w_mid_.setZero(ni);
}

std::vector<int> LowerRegionSolver::wall_slots(Tag t) const {
  std::vector<int> out;
  for (int k = 0; k < n_walls(); ++k) {
    if (mesh_[wall_elements_[k]].tag == t) out.push_back(k);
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
  const int nw = n_walls();
  // rhs = B k;  P M = L U  =>  x = U^-1 L^-1 P rhs. All buffers are preallocated.
  rhs_.noalias() = rhs_operator_ * known_;
  const auto& perm = lu_.permutationP().indices();
  for (Eigen::Index i = 0; i < rhs_.size(); ++i) unknown_(perm(i)) = rhs_(i);
  lu_.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(unknown_);
  lu_.matrixLU().triangularView<Eigen::Upper>().solveInPlace(unknown_);
  q_interface_ = unknown_.head(ni);
  phi_walls_ = unknown_.tail(nw);
  for (int k = 0; k < ni; ++k) {
    phi_all_(interface_elements_[k]) = known_(k);
    q_all_(interface_elements_[k]) = q_interface_(k);
  }
  for (int k = 0; k < nw; ++k) {
    phi_all_(wall_elements_[k]) = phi_walls_(k);
    q_all_(wall_elements_[k]) = known_(ni + k);
  }
  compute_interface_velocity();
}

void LowerRegionSolver::compute_interface_velocity() {
  const int ni = n_interface();
  for (int c = 0; c < ni; ++c) {
    const int f = du_first_(c);
    double u = 0.0;
    const int m = std::min(ni, 3);
    for (int a = 0; a < m; ++a) u += du_weights_(c, a) * phi_all_(interface_elements_[f + a]);
    u_mid_(c) = u;
    w_mid_(c) = q_interface_(c);  // outward normal of the lower region on the interface is +z
  }
}

Vec2 LowerRegionSolver::interface_velocity_at(double x) const {
  const double xq = std::clamp(x, x_min_, x_max_);
  const auto n = static_cast<std::size_t>(n_interface());
  const std::span<const double> xs(interface_x_.data(), n);
  return Vec2(lagrange_cubic(xs, std::span<const double>(u_mid_.data(), n), xq),
              lagrange_cubic(xs, std::span<const double>(w_mid_.data(), n), xq));
}

void LowerRegionSolver::interface_velocity_at(std::span<const double> x,
                                              std::span<Vec2> out) const {
  if (x.size() != out.size()) {
    throw std::invalid_argument("bem::LowerRegionSolver::interface_velocity_at: size mismatch");
  }
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = interface_velocity_at(x[i]);
}

double LowerRegionSolver::potential_at(Vec2 p) const {
  double phi = 0.0;
  for (std::size_t j = 0; j < mesh_.size(); ++j) {
    const Element& e = mesh_[j];
    const ElementIntegrals in = integrate_element(p, e.p0, e.p1);
    phi += q_all_(j) * in.g - phi_all_(j) * in.dgdn;
  }
  return phi;
}

Vec2 LowerRegionSolver::gradient_at(Vec2 p) const {
  Vec2 grad;
  for (std::size_t j = 0; j < mesh_.size(); ++j) {
    const Element& e = mesh_[j];
    const ElementGradients gr = integrate_element_gradients(p, e.p0, e.p1);
    grad += gr.g * q_all_(j) - gr.dgdn * phi_all_(j);
  }
  return grad;
}

}  // namespace hywave::bem
