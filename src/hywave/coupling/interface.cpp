#include "hywave/coupling/interface.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "hywave/bem/mesh.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/mps/operators.hpp"

namespace hywave::coupling {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

constexpr double kUnset = 1e300;
/// Row particles closer than this many spacings to an end wall are left out of the interpolation
/// to the nodes (their pressure carries the wall corner's bias).
constexpr double kEndGap = 1.6;
/// Width of the binomial low-pass on the dummies' change of velocity with depth [nodes]
/// (depth_continuation.hpp; 31 is the width measured).
constexpr int kDummyLowpass = 31;

/// The interface meets the end walls, where the flow has no normal velocity: data are continued
/// evenly across them (index -j is index j), so the filters keep their full window at the ends.
double mirrored(std::span<const double> in, int i) {
  double sign = 1.0;
  return in[static_cast<std::size_t>(reflected_index(i, static_cast<int>(in.size()), false, sign))];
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
  // w_j = C(2h, h + j), built incrementally from j = -h, once per call (this filter runs in
  // every product of the implicit coupling: a division per tap and node was most of its cost).
  // The buffer keeps its capacity, so the step loop does not allocate.
  thread_local std::vector<double> weights;
  weights.resize(std::size_t(2 * h + 1));
  double wsum = 0.0, w = 1.0;
  for (int j = -h; j <= h; ++j) {
    weights[std::size_t(j + h)] = w;
    wsum += w;
    w = w * (h - j) / (h + j + 1);
  }
  const double* wc = weights.data() + h;  // wc[j], j = -h..h
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    if (i >= h && i + h < n) {  // the window inside the data: no mirroring needed
      const double* x = in.data() + i;
      for (int j = -h; j <= h; ++j) s += wc[j] * x[j];
    } else {
      for (int j = -h; j <= h; ++j) s += wc[j] * mirrored(in, i + j);
    }
    out[i] = s / wsum;
  }
}

int short_wave_damping_width(double spacing) {
  const double r = kShortWaveReferenceSpacing / spacing;
  const long m = std::max(1L, std::lround(r * r));
  return static_cast<int>(2 * m + 1);
}

// With the 3-point B (spacing 0.01 m and coarser) the response is 1 - sin^4(k l / 2) per
// application: 1 - 1.6e-7 for a wave of 150 nodes per wavelength, 0.99 at 10 nodes, 0.88 at 5.
void damp_short_waves(std::vector<double>& phi, int width, std::vector<double>& work,
                      double strength) {
  const std::size_t n = phi.size();
  work.resize(2 * n);
  const std::span<double> d1(work.data(), n), bd(work.data() + n, n);
  binomial(phi, width, bd);
  for (std::size_t i = 0; i < n; ++i) d1[i] = phi[i] - bd[i];  // (I - B) phi
  binomial(d1, width, bd);
  for (std::size_t i = 0; i < n; ++i) phi[i] -= strength * (d1[i] - bd[i]);  // phi - s (I-B)^2 phi
}

void damp_short_waves_over(std::vector<double>& phi, int width, double dt,
                           std::vector<double>& work) {
  // The tolerance keeps a step a rounding above 1 ms (the stepper lands on output times with
  // such steps) one full application.
  const double steps = dt / kShortWaveReferenceStep;
  const int n = std::max(1, static_cast<int>(std::ceil(steps - 1e-9)));
  const double strength = std::min(1.0, steps / n);
  for (int k = 0; k < n; ++k) damp_short_waves(phi, width, work, strength);
}

void SteadyFlowHighPass::reset(std::size_t nodes, double tau, double window) {
  tau_ = window > 0.0 ? 0.0 : tau;
  window_ = window;
  rate_mean_.assign(nodes, 0.0);
  phi_mean_.assign(nodes, 0.0);
  bin_rate_.assign(window > 0.0 ? nodes : 0, 0.0);
  bin_phi_ = bin_rate_;
  ring_rate_.assign(window > 0.0 ? nodes * kBins : 0, 0.0);
  ring_phi_ = ring_rate_;
  bin_time_ = 0.0;
  head_ = filled_ = 0;
}

void SteadyFlowHighPass::update(std::span<const double> raw_rate, std::span<const double> phi,
                                double dt) {
  if (tau_ > 0.0) {
    const double a = std::min(1.0, dt / tau_);
    for (std::size_t k = 0; k < rate_mean_.size(); ++k) {
      rate_mean_[k] += a * (raw_rate[k] - rate_mean_[k]);
      phi_mean_[k] += a * (phi[k] - phi_mean_[k]);
    }
    return;
  }
  if (window_ <= 0.0) return;
  // The step's values held over its dt, split between bins where it straddles a boundary.
  const double width = window_ / kBins;
  for (double left = dt; left > 0.0;) {
    const double take = std::min(left, width - bin_time_);
    for (std::size_t k = 0; k < bin_rate_.size(); ++k) {
      bin_rate_[k] += take * raw_rate[k];
      bin_phi_[k] += take * phi[k];
    }
    bin_time_ += take;
    left -= take;
    if (bin_time_ >= width * (1.0 - 1e-12)) push_bin();
  }
}

void SteadyFlowHighPass::push_bin() {
  const std::size_t n = bin_rate_.size();
  std::copy(bin_rate_.begin(), bin_rate_.end(), ring_rate_.begin() + head_ * n);
  std::copy(bin_phi_.begin(), bin_phi_.end(), ring_phi_.begin() + head_ * n);
  std::fill(bin_rate_.begin(), bin_rate_.end(), 0.0);
  std::fill(bin_phi_.begin(), bin_phi_.end(), 0.0);
  bin_time_ = 0.0;
  head_ = (head_ + 1) % kBins;
  filled_ = std::min(filled_ + 1, kBins);
  // Means over the complete bins (the whole window once it has filled), summed afresh.
  const double span = filled_ * window_ / kBins;
  for (std::size_t k = 0; k < n; ++k) {
    double sr = 0.0, sp = 0.0;
    for (int b = 0; b < filled_; ++b) sr += ring_rate_[b * n + k], sp += ring_phi_[b * n + k];
    rate_mean_[k] = sr / span;
    phi_mean_[k] = sp / span;
  }
}

bem::BoundaryMesh channel_lower_region(double lx, double h, double d, double l0) {
  const double d_bem = bem_interface_depth(d, l0);
  const int n_interface = std::max(8, static_cast<int>(std::lround(lx / l0)));
  // Vertical walls: elements growing from l0 at the interface towards the bottom.
  const int n_vertical = std::max(4, static_cast<int>(std::ceil((h - d_bem) / l0 / 2.0)));
  bem::MeshGrading grading;
  grading.vertical_ratio = 3.0;
  return bem::rectangular_lower_region(lx, h, d_bem, n_interface, n_vertical, 0, grading);
}

HybridInterface::HybridInterface(const Case& c)
    : implicit_(c.interface.coupling == "implicit"),
      density_(c.fluid.density),
      gravity_(c.gravity),
      width_(c.interface.smoothing_width) {
  const std::string& sm = c.interface.smoothing;
  filter_ = sm == "running_average"  ? running_average
            : sm == "savitzky_golay" ? savitzky_golay
            : sm == "binomial"       ? binomial
                                     : nullptr;  // "none"
  const double l0 = c.spacing;
  z_bem_ = -bem_interface_depth(c.interface.depth, l0);
  bem_ = std::make_unique<bem::LowerRegionSolver>(
      channel_lower_region(c.channel.length, c.channel.depth, c.interface.depth, l0));
  const auto& xi = bem_->interface_x();
  node_x_.assign(xi.data(), xi.data() + xi.size());
  const std::size_t nn = node_x_.size();
  phi_.assign(nn, 0.0);
  nodal_raw_.assign(nn, 0.0);
  nodal_.assign(nn, 0.0);
  phi_eigen_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nn));
  dphi_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nn));
  bem_->solve(phi_eigen_);
  if (implicit_) bem_->interface_flux_operator();  // built once, with the factorization
  q_walls_ = Eigen::VectorXd::Zero(bem_->n_walls());
  left_slots_ = bem_->wall_slots(bem::Tag::LeftWall);
  slot_points_ = bem_->wall_slot_points();
  if (c.absorber.enabled) absorber_.emplace(c);
  l0_ = l0;
  relaxation_time_ = c.interface.relaxation_time;
  relaxation_length_ = c.interface.relaxation == "everywhere" ? 0.0 : c.interface.relaxation_length;
  slow_relaxation_ = c.interface.relaxation == "slow" && relaxation_time_ > 0.0;
  relaxation_conserves_volume_ = c.interface.relaxation_volume == "conserved";
  // The left zone starts past the wave maker's footprint: the plunger's wedge covers
  // 0 <= x <= width, a piston or flap sweeps half its stroke about x = 0.
  relaxation_left_extra_ = 0.0;
  if (c.wavemaker.enabled)
    relaxation_left_extra_ =
        c.wavemaker.type == "plunger" ? c.wavemaker.width : 0.5 * c.wavemaker.stroke;
  damp_ = c.interface.short_wave_damping;
  damp_width_ = short_wave_damping_width(
      nn > 1 ? (node_x_.back() - node_x_.front()) / static_cast<double>(nn - 1) : l0);
  potential_dummies_ = c.interface.dummy_velocity == "potential";
  quadratic_ = c.interface.bernoulli == "quadratic";
  advect_ = c.interface.kinematics == "nonlinear";
  const bool periodic = c.interface.mean_flow_filter == "periodic" ||
                        (c.interface.mean_flow_filter == "auto" && c.wavemaker.enabled);
  high_pass_.reset(node_x_.size(), c.interface.mean_flow_time, periodic ? c.wavemaker.period : 0.0);
  const auto ref = mps::reference_values(c.spacing, c.mps.re_number_density, c.mps.re_laplacian);
  re_lap_ = ref.re_lap;
  lap_coef_ = 2.0 * mps::kDim / (ref.lambda * ref.n0_lap);
}

void HybridInterface::build_layout(const ParticleSet& s, double dt) {
  const std::size_t n = s.size();
  row_particles_.clear();
  group_particles_.clear();
  group_slot_.assign(n, -1);
  body_spans_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] != Kind::Fluid && s.group[i] >= geometry::kBodyGroupBase) {
      const auto b = static_cast<std::size_t>(s.group[i] - geometry::kBodyGroupBase);
      if (body_spans_.size() <= b) body_spans_.resize(b + 1, {1e300, -1e300});
      body_spans_[b].first = std::min(body_spans_[b].first, s.position[i].x);
      body_spans_[b].second = std::max(body_spans_[b].second, s.position[i].x);
    }
    if (s.kind[i] == Kind::Fluid || s.group[i] != geometry::kInterfaceGroup) continue;
    group_slot_[i] = static_cast<std::int32_t>(group_particles_.size());
    group_particles_.push_back(static_cast<std::uint32_t>(i));
    if (s.kind[i] == Kind::Wall) row_particles_.push_back(static_cast<std::uint32_t>(i));
  }
  std::sort(row_particles_.begin(), row_particles_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return s.position[a].x < s.position[b].x || (s.position[a].x == s.position[b].x && a < b);
  });
  row_x_.resize(row_particles_.size());
  row_rate_.resize(row_particles_.size());
  for (std::size_t k = 0; k < row_particles_.size(); ++k)
    row_x_[k] = s.position[row_particles_[k]].x;
  // Samples for the interpolation to the nodes: the row without its two particles next to
  // each end wall (their pressure carries the wall corner's bias, which would feed a steady
  // climb of the row there), continued evenly across the walls (dPhi/dx = 0 at a still wall).
  const double x0 = node_x_.front(), x1 = node_x_.back();
  sample_of_.clear();
  sample_x_.clear();
  samples_.clear();
  for (std::size_t k = 0; k < row_particles_.size(); ++k) {
    const double x = row_x_[k];
    const auto row = static_cast<std::uint32_t>(k);
    if (x < x0 + kEndGap * l0_ || x > x1 - kEndGap * l0_) continue;
    samples_.push_back({x, row});
    if (x < x0 + (kEndGap + 4.0) * l0_) samples_.push_back({2.0 * x0 - x, row});
    if (x > x1 - (kEndGap + 4.0) * l0_) samples_.push_back({2.0 * x1 - x, row});
  }
  std::sort(samples_.begin(), samples_.end());
  for (const auto& [x, k] : samples_) {
    sample_x_.push_back(x);
    sample_of_.push_back(k);
  }
  sample_values_.resize(sample_x_.size());
  const std::size_t nn = node_x_.size();
  node_first_.resize(nn);
  node_w_.resize(nn);
  for (std::size_t m = 0; m < nn; ++m)
    node_first_[m] = bem::lagrange_cubic_weights(sample_x_, node_x_[m], node_w_[m].data());
  const std::size_t ng = group_particles_.size();
  group_first_.resize(ng);
  group_w_.resize(ng);
  group_v_.resize(ng);
  group_v_old_.resize(ng);
  group_rest_.resize(ng);
  group_z_.resize(ng);
  group_pinned_.resize(ng);
  group_relax_.resize(ng);
  group_slow_.assign(ng, 0.0);
  for (std::size_t g = 0; g < ng; ++g) {
    const std::uint32_t i = group_particles_[g];
    const Vec2 p = s.position[i];
    group_first_[g] =
        bem::lagrange_cubic_weights(node_x_, std::clamp(p.x, x0, x1), group_w_[g].data());
    const auto id = static_cast<std::size_t>(s.id[i]);
    if (id >= rest_z_by_id_.size()) rest_z_by_id_.resize(id + 1, kUnset);
    if (rest_z_by_id_[id] == kUnset) rest_z_by_id_[id] = p.z;  // first sight: at rest
    group_rest_[g] = rest_z_by_id_[id];
    group_z_[g] = p.z;
    if (slow_relaxation_) {
      // The displacement's running mean, time constant relaxation_time (exponential; at t + dt).
      if (id >= slow_by_id_.size()) slow_by_id_.resize(id + 1, 0.0);
      double& m = slow_by_id_[id];
      m += std::min(1.0, dt / relaxation_time_) * (p.z - group_rest_[g] - m);
      group_slow_[g] = m;
    }
    group_pinned_[g] = p.x < x0;
    group_relax_[g] = relaxation_weight(p.x);
  }
  // Upwind slopes of the row's displacement (the row's particles stand on fixed columns in x;
  // read by shape_speed only with the nonlinear kinematics).
  if (advect_) {
    slope_back_.assign(ng, 0.0);
    slope_fwd_.assign(ng, 0.0);
    for (std::size_t k = 0; k + 1 < row_particles_.size(); ++k) {
      const auto a = static_cast<std::size_t>(group_slot_[row_particles_[k]]);
      const auto b = static_cast<std::size_t>(group_slot_[row_particles_[k + 1]]);
      const double dx = row_x_[k + 1] - row_x_[k];
      if (group_pinned_[a] || group_pinned_[b] || !(dx > 0.0)) continue;
      const double slope = ((group_z_[b] - group_rest_[b]) - (group_z_[a] - group_rest_[a])) / dx;
      slope_fwd_[a] = slope;
      slope_back_[b] = slope;
    }
  }
  // Columns: the dummies stand in columns under the row's particles; each group particle's
  // column is headed by the row particle within half a spacing of its x (none: its own), and
  // its depth is how far below that row particle it rests (columns move rigidly).
  group_col_.resize(ng);
  group_depth_.resize(ng);
  for (std::size_t g = 0; g < ng; ++g) {
    const double x = s.position[group_particles_[g]].x;
    const auto it = std::lower_bound(row_x_.begin(), row_x_.end(), x);
    std::size_t k = static_cast<std::size_t>(it - row_x_.begin());
    if (k == row_x_.size() || (k > 0 && x - row_x_[k - 1] < row_x_[k] - x)) k = k > 0 ? k - 1 : k;
    auto col = static_cast<std::int32_t>(g);
    if (k < row_x_.size() && std::abs(row_x_[k] - x) < 0.5 * l0_)
      col = group_slot_[row_particles_[k]];
    group_col_[g] = col;
    group_depth_[g] = std::max(0.0, group_rest_[static_cast<std::size_t>(col)] - group_rest_[g]);
  }
  if (potential_dummies_ && deep_.empty()) {
    // Built once (the nodes are fixed). Under the wave maker's footprint (left of its far edge
    // less a spacing, a cosine ramp over the next half spacing) the dummies keep the row's
    // velocity: the configuration measured on the plunger channels.
    const std::size_t nn = node_x_.size();
    std::vector<double> weight(nn, 1.0);
    for (std::size_t k = 0; k < nn; ++k) {
      const double dist = (node_x_[k] - x0 - relaxation_left_extra_) / l0_;
      weight[k] = dist <= -1.0   ? 0.0
                  : dist >= -0.5 ? 1.0
                                 : 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (dist + 1.0)));
    }
    deep_ = DepthContinuation(nn, node_x_[1] - node_x_[0], kDummyLowpass, weight);
  }
  // The relaxation's mean speed over the row's free particles (they stand evenly spaced in x):
  // taken off every group particle's relaxation, it leaves the row's volume flux to the BEM.
  relax_mean_ = 0.0;
  if (relaxation_conserves_volume_ && relaxation_time_ > 0.0) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::uint32_t i : row_particles_) {
      const auto g = static_cast<std::size_t>(group_slot_[i]);
      if (group_pinned_[g]) continue;
      sum += relaxation_offset(g);
      ++count;
    }
    if (count > 0) relax_mean_ = sum / static_cast<double>(count);
  }
}

double HybridInterface::relaxation_weight(double x) const {
  if (relaxation_length_ <= 0.0) return 1.0;
  double dist = std::min(x - node_x_.front() - relaxation_left_extra_, node_x_.back() - x);
  for (const auto& [a, b] : body_spans_) dist = std::min(dist, std::max({a - x, x - b, 0.0}));
  const double half = 0.5 * relaxation_length_;
  if (dist <= half) return 1.0;
  if (dist >= relaxation_length_) return 0.0;
  return 0.5 * (1.0 + std::cos(std::numbers::pi * (dist - half) / half));
}

void HybridInterface::move(ParticleSet& s, double dt) const {
  // A column moves rigidly, with its row particle's velocity.
  for (std::size_t g = 0; g < group_particles_.size(); ++g)
    s.position[group_particles_[g]].z +=
        dt * shape_speed(g, s.velocity[group_particles_[column_of(g)]]);
}

void HybridInterface::to_nodes(std::span<const double> row_values,
                               std::vector<double>& nodal) const {
  const std::size_t nn = node_x_.size();
  for (std::size_t j = 0; j < sample_of_.size(); ++j) sample_values_[j] = row_values[sample_of_[j]];
  const int m = static_cast<int>(std::min<std::size_t>(sample_values_.size(), 4));
  for (std::size_t k = 0; k < nn; ++k) {
    double v = 0.0;
    for (int a = 0; a < m; ++a) v += node_w_[k][a] * sample_values_[node_first_[k] + a];
    nodal_raw_[k] = v;
  }
  if (filter_)
    filter_(nodal_raw_, width_, nodal);
  else
    nodal = nodal_raw_;
}

void HybridInterface::rates(const ParticleSet& s) {
  for (std::size_t k = 0; k < row_particles_.size(); ++k) {
    const std::uint32_t i = row_particles_[k];
    row_rate_[k] = -s.pressure[i] / density_ - gravity_ * s.position[i].z;  // eq. (4)
    // The particle pressure holds the flow's dynamic pressure to all orders; at the (nearly
    // fixed) row the potential's Bernoulli equation then needs its quadratic term too.
    if (quadratic_) row_rate_[k] -= 0.5 * norm2(s.velocity[i]);
  }
}

void HybridInterface::solve_velocities(double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  to_nodes(row_rate_, nodal_);
  for (std::size_t k = 0; k < node_x_.size(); ++k)
    phi_eigen_[static_cast<Eigen::Index>(k)] =
        high_pass_.seen(k, phi_[k] + dt * high_pass_.rate(k, nodal_[k]));
  exchange_s_ += seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  if (wall_flux_)
    bem_->solve(phi_eigen_, q_walls_);  // back-substitution only
  else
    bem_->solve(phi_eigen_);
  solve_s_ += seconds_since(t1);
  group_velocities(bem_->interface_u(), bem_->interface_w(), group_v_);
}

void HybridInterface::commit_potential(double dt) {
  // nodal_ still holds this step's rate (the one phi_eigen_ was solved with).
  const std::size_t nn = node_x_.size();
  for (std::size_t k = 0; k < nn; ++k) phi_[k] += dt * high_pass_.rate(k, nodal_[k]);
  if (damp_) damp_short_waves_over(phi_, damp_width_, dt, damp_work_);
  if (absorber_) absorber_->damp(node_x_, phi_, dt);  // the lower region's part of the beach
  high_pass_.update(nodal_, phi_, dt);
}

void HybridInterface::prescribe_left_wall(const wavemakers::WaveMaker& wm, double t) {
  for (int slot : left_slots_) q_walls_[slot] = -wm.face_velocity(slot_points_[slot].z, t);
  wall_flux_ = true;
}

void HybridInterface::group_velocities(const Eigen::VectorXd& un, const Eigen::VectorXd& wn,
                                       std::vector<Vec2>& out) const {
  const int m = static_cast<int>(std::min<std::size_t>(node_x_.size(), 4));
  if (potential_dummies_) deep_.prepare(un, wn);
  // Every group particle independently (a few thousand; the implicit coupling evaluates this at
  // each iteration of the pressure solve).
  const std::size_t ng = group_particles_.size();
#pragma omp parallel for schedule(static) if (ng >= 2000)
  for (std::size_t g = 0; g < ng; ++g) {
    Vec2 v{0.0, 0.0};
    const double depth = potential_dummies_ && !group_pinned_[g] ? group_depth_[g] : 0.0;
    for (int a = 0; a < m; ++a) {
      const auto k = static_cast<std::size_t>(group_first_[g] + a);
      const auto e = static_cast<Eigen::Index>(k);
      Vec2 vk{un[e], wn[e]};
      if (depth > 0.0) vk += Vec2{deep_.du(k, depth), deep_.dw(k, depth)};
      v += vk * group_w_[g][a];
    }
    if (group_pinned_[g]) v.z = 0.0;
    out[g] = v;
  }
}

void HybridInterface::begin_step(ParticleSet& s, double dt, double gravity) {
  gravity_ = gravity;
  build_layout(s, dt);
  if (implicit_) move(s, dt);  // predictor with the old velocity
  rates(s);
  solve_velocities(dt);
  for (std::size_t g = 0; g < group_particles_.size(); ++g) {
    const std::uint32_t i = group_particles_[g];
    group_v_old_[g] = s.velocity[i];
    if (implicit_) {
      // The row keeps v^n in the source (it moved with it); its acceleration to v_ref enters
      // the dummies' pressure (ppe.hpp), the response to the pressure change the PPE operator.
      s.acceleration[i] = (group_v_[g] - group_v_old_[g]) / dt;
    } else {
      s.acceleration[i] = Vec2{0.0, 0.0};
      s.velocity[i] = group_v_[g];
    }
  }
  if (!implicit_) {  // explicit: the step's potential is final; move with the new velocity
    commit_potential(dt);
    move(s, dt);
  }
}

void HybridInterface::prepare_implicit(const ParticleSet& s, const NeighborList& nl,
                                       const pressure::PpeSystem& sys, double dt) {
  dt_ = dt;
  row_ppe_.resize(row_particles_.size());
  for (std::size_t k = 0; k < row_particles_.size(); ++k)
    row_ppe_[k] = sys.row_of[row_particles_[k]];
  coupled_rows_.clear();
  coupled_start_.assign(1, 0);
  coupled_entries_.clear();
  const auto& pos = s.position;
  // Only rows within re_lap of the group's dummies can have entries; the others (all but a few
  // layers above the interface) are skipped without visiting their neighbours.
  double z_reach = -std::numeric_limits<double>::infinity();
  for (std::uint32_t j : group_particles_)
    if (s.kind[j] == Kind::Dummy) z_reach = std::max(z_reach, pos[j].z);
  z_reach += re_lap_;
  for (std::size_t r = 0; r < sys.particle_of.size(); ++r) {
    const std::uint32_t i = sys.particle_of[r];
    if (pos[i].z >= z_reach) continue;
    const std::size_t before = coupled_entries_.size();
    for (std::uint32_t j : nl.of(i)) {
      if (s.kind[j] != Kind::Dummy || group_slot_[j] < 0) continue;
      const Vec2 d = pos[j] - pos[i];
      const double r2 = norm2(d);
      if (r2 >= re_lap_ * re_lap_) continue;
      const double rr = std::sqrt(r2);
      // Dummy pressure P_j = P_i + rho g (z_i - z_j) - rho a_j.(r_j - r_i) with
      // a_j = (v_j^{n+1} - v_j^n)/dt: row i's source holds -c rho sum_j w a_j.r_ij (ppe.hpp),
      // so d(b_i)/d(v_j) = -c rho w r_ij / dt (c rho = 2d / (lambda n0_lap)).
      coupled_entries_.push_back(
          {group_slot_[j], d * (-lap_coef_ / dt * mps::weight(rr, re_lap_))});
    }
    if (coupled_entries_.size() != before) {
      coupled_rows_.push_back(static_cast<std::uint32_t>(r));
      coupled_start_.push_back(static_cast<std::uint32_t>(coupled_entries_.size()));
    }
  }
  x_rate_.resize(row_particles_.size());
  dv_.resize(group_particles_.size());
}

void HybridInterface::apply_implicit(std::span<const double> x, std::span<double> y) const {
  // R x: the change of the group's velocity for a pressure change x at the row's particles.
  for (std::size_t k = 0; k < row_particles_.size(); ++k)
    x_rate_[k] = row_ppe_[k] >= 0 ? -x[row_ppe_[k]] / density_ : 0.0;
  to_nodes(x_rate_, nodal_);
  for (std::size_t k = 0; k < node_x_.size(); ++k)
    dphi_[static_cast<Eigen::Index>(k)] = dt_ * nodal_[k];
  bem_->interface_velocity_response(dphi_, du_, dw_);
  group_velocities(du_, dw_, dv_);
  // -C x: the PPE equation is A P = b(v_ref) + C (P - P^n). Rows are distinct: any split.
  const std::size_t nc = coupled_rows_.size();
#pragma omp parallel for schedule(static) if (nc >= 2000)
  for (std::size_t c = 0; c < nc; ++c) {
    double sum = 0.0;
    for (std::uint32_t e = coupled_start_[c]; e < coupled_start_[c + 1]; ++e)
      sum += dot(coupled_entries_[e].second, dv_[coupled_entries_[e].first]);
    y[coupled_rows_[c]] -= sum;
  }
}

void HybridInterface::finish_step(ParticleSet& s, double dt, double gravity) {
  if (!implicit_) return;
  gravity_ = gravity;
  rates(s);
  solve_velocities(dt);
  commit_potential(dt);
  for (std::size_t g = 0; g < group_particles_.size(); ++g) {
    const std::uint32_t i = group_particles_[g];
    // z^n + dt w^{n+1} (less the relaxation): the predictor moved it with the old velocity;
    // a column moves with its row particle's.
    const std::size_t col = column_of(g);
    s.position[i].z += dt * (shape_speed(g, group_v_[col]) - shape_speed(g, group_v_old_[col]));
    s.velocity[i] = group_v_[g];
  }
}

}  // namespace hywave::coupling
