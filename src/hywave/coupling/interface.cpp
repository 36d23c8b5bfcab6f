#include "hywave/coupling/interface.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hywave/bem/mesh.hpp"
#include "hywave/geometry/lattice.hpp"

namespace hywave::coupling {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

/// The interface meets the end walls, where the flow has no normal velocity: data are continued
/// evenly across them (index -j is index j), so the filters keep their full window at the ends.
double mirrored(std::span<const double> in, int i) {
  const int n = static_cast<int>(in.size());
  if (n == 1) return in[0];
  const int period = 2 * (n - 1);
  i = ((i % period) + period) % period;
  return in[i < n ? i : period - i];
}

void running_average(std::span<const double> in, int width, std::span<double> out) {
  const int n = static_cast<int>(in.size()), m = width / 2;
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = -m; j <= m; ++j) s += mirrored(in, i + j);
    out[i] = s / (2 * m + 1);
  }
}

void savitzky_golay(std::span<const double> in, int width, std::span<double> out) {
  // Least-squares quadratic over 2m+1 points, evaluated at the centre (Savitzky & Golay 1964):
  // c_j = 3 (3m^2 + 3m - 1 - 5 j^2) / ((2m + 1)(4m^2 + 4m - 3)). Exact for quadratics.
  const int n = static_cast<int>(in.size()), h = width / 2;
  for (int i = 0; i < n; ++i) {
    if (h < 2) {
      out[i] = in[i];
      continue;
    }
    const double norm = (2.0 * h + 1.0) * (4.0 * h * h + 4.0 * h - 3.0);
    double s = 0.0;
    for (int j = -h; j <= h; ++j)
      s += 3.0 * (3.0 * h * h + 3.0 * h - 1.0 - 5.0 * j * j) * mirrored(in, i + j);
    out[i] = s / norm;
  }
}

void binomial(std::span<const double> in, int width, std::span<double> out) {
  // Weights C(2m, m + j) / 4^m: a discrete Gaussian whose response cos^(2m)(k l / 2) vanishes
  // at the node-to-node (Nyquist) wavenumber, where the explicit MPS-BEM exchange is least
  // damped, and is 1 - O((k l)^2) for resolved waves.
  const int n = static_cast<int>(in.size()), h = width / 2;
  for (int i = 0; i < n; ++i) {
    double s = 0.0, wsum = 0.0, w = 1.0;  // w = C(2h, h + j), built incrementally from j = -h
    for (int j = -h; j <= h; ++j) {
      s += w * mirrored(in, i + j);
      wsum += w;
      w = w * (h - j) / (h + j + 1);
    }
    out[i] = s / wsum;
  }
}

HybridInterface::HybridInterface(const Case& c)
    : density_(c.fluid.density),
      gravity_(c.gravity),
      smoothing_(c.interface.smoothing),
      width_(c.interface.smoothing_width) {
  const double l0 = c.spacing, lx = c.channel.length, h = c.channel.depth;
  const double d_bem = c.interface.depth + 0.5 * l0;
  z_bem_ = -d_bem;
  const int n_interface = std::max(8, static_cast<int>(std::lround(lx / l0)));
  // Vertical walls: elements growing from l0 at the interface towards the bottom.
  const int n_vertical = std::max(4, static_cast<int>(std::ceil((h - d_bem) / l0 / 2.0)));
  bem::MeshGrading grading;
  grading.vertical_ratio = 3.0;
  bem_ = std::make_unique<bem::LowerRegionSolver>(
      bem::rectangular_lower_region(lx, h, d_bem, n_interface, n_vertical, 0, grading));
  const auto& xi = bem_->interface_x();
  node_x_.assign(xi.data(), xi.data() + xi.size());
  const std::size_t nn = node_x_.size();
  rate_raw_.assign(nn, 0.0);
  rate_.assign(nn, 0.0);
  phi_.assign(nn, 0.0);
  phi_eigen_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nn));
  bem_->solve(phi_eigen_);
}

void HybridInterface::advance_potential(const ParticleSet& s, double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  samples_.clear();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Wall && s.group[i] == geometry::kInterfaceGroup)
      samples_.push_back(
          {s.position[i].x, -s.pressure[i] / density_ - gravity_ * s.position[i].z});  // eq. (4)
  std::sort(samples_.begin(), samples_.end());
  sx_.resize(samples_.size());
  sf_.resize(samples_.size());
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    sx_[k] = samples_[k].first;
    sf_[k] = samples_[k].second;
  }
  for (std::size_t n = 0; n < node_x_.size(); ++n)
    rate_raw_[n] = bem::lagrange_cubic(sx_, sf_, node_x_[n]);
  if (smoothing_ == "running_average") running_average(rate_raw_, width_, rate_);
  else if (smoothing_ == "savitzky_golay") savitzky_golay(rate_raw_, width_, rate_);
  else if (smoothing_ == "binomial") binomial(rate_raw_, width_, rate_);
  else rate_ = rate_raw_;
  for (std::size_t n = 0; n < node_x_.size(); ++n) {
    phi_[n] += dt * rate_[n];
    phi_eigen_[static_cast<Eigen::Index>(n)] = phi_[n];
  }
  exchange_s_ += seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  bem_->solve(phi_eigen_);  // back-substitution only
  solve_s_ += seconds_since(t1);
}

void HybridInterface::set_velocities(ParticleSet& s) const {
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (s.kind[i] != Kind::Fluid && s.group[i] == geometry::kInterfaceGroup)
      s.velocity[i] = bem_->interface_velocity_at(s.position[i].x);
}

}  // namespace hywave::coupling
