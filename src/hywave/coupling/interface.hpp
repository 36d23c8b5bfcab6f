// The data exchange across the MPS/BEM interface (seed paper, Fig. 3 and eq. 4).
//
// The interface group is the wall row at z = -d (with its dummy layers below), whose particles
// carry the lower region's velocity (dPhi/dx, dPhi/dz). The chain from pressure to velocity is
// linear:
//   rate_i = -P_i/rho - g z_i                at the row's particles         (eq. 4)
//            [- (u_i^2 + w_i^2)/2 with interface.bernoulli = quadratic, the default: the MPS
//            pressure holds the dynamic pressure to all orders, and without its quadratic
//            counterpart the mean rate is biased where the velocity is large, under the wave
//            maker, which drives a steady flow through the interface and carries the row off]
//   -> 3rd-order Lagrange interpolation to the fixed BEM nodes, then a filter (binomial,
//      running average as in the paper, quadratic Savitzky-Golay, or none)
//   -> Phi_nodes += dt * rate                (linearised Bernoulli, integrated in time)
//   -> BEM back-substitution: interface flux w = dPhi/dz, and u = dPhi/dx by differences
//   -> cubic Lagrange interpolation to every particle of the group at its x.
// The row moves VERTICALLY only, with w, and keeps u in its velocity (the fluid above slides
// along it with the right tangential velocity; its dummy columns move rigidly with it, so the
// wall's number density never changes). Letting the row follow u as well strains it along x by
// ~k*xi (a few per cent), which the fluid above sees as a spurious density change: a sloshing
// mode then ran 10% fast. Its height eta(x, t) (from rest, per column) follows the kinematic
// condition of a surface z = eta(x, t) that the fluid slides along with velocity (u, w):
//   d eta/dt = w - u d eta/dx                 (interface.kinematics = nonlinear, the default)
// with the slope taken upwind between neighbouring columns. The seed paper's d eta/dt = w
// (kinematics = linear) drops the second term, which is second order for the waves themselves
// but not for the row's own short bumps (a few mm over 10-15 cm): the fluid then flows over a
// bump that does not move with it, the pressure drop over its crest (-rho u^2 k eta, nothing
// in the linear lower region answers it) raises the potential there, and the bump grows, at
// up to u k per second, fastest where u along the row is largest. In the 5 m T = 1 s channel
// without an absorber the reflected wave's standing part doubles u at its nodes, and there the
// row's bumps grew until fluid slipped between its columns (at t = 16.9 s at l0 = 0.01 m); with
// the advection the bumps stay at their size of the first seconds and the run completes 20 s.
// The term's integral along the row is not zero (the exact kinematics balance it by w's change
// over the displacement, eta dw/dz, which the flat lower region does not give), so the row's mean
// height moves by a second-order amount: 0.3 mm over those 20 s at l0 = 0.01 m, 0.1 mm at
// 0.005 m. Adding eta dw/dz (the flux form d eta/dt = w - d(u eta)/dx), or taking the term's mean
// off, made the row of a steep standing wave fail sooner (tests/verification: its test's case
// lost fluid at t = 1.4 s and 4.3 s, against 10.6 s with the advective form alone).
// Safeguards that keep the row a clean boundary over long runs:
//  * the two row particles next to each end wall are left out of the interpolation to the
//    nodes, which is continued evenly across the walls instead (dPhi/dx = 0 at a still wall):
//    the wall corner biases their pressure and would make the row climb there;
//  * after each step the potential's waves shorter than ~10 cm are damped
//    (interface.short_wave_damping; the same physical scales at every spacing, see
//    short_wave_damping_width): at those scales the interface is a surface inside the
//    water with no restoring force, so a steady bias of the particle pressure (next to the end
//    walls, say) would integrate into a growing local flow through the interface;
//  * the row relaxes towards its height at rest with the time constant
//    interface.relaxation_time (default 2 s), by default only within interface.relaxation_length
//    of the two ends, the left one measured from the wave maker's far edge, and of each rigid
//    body (interface.relaxation = ends): next to the end walls, under the wave maker and under
//    a hull's bilge corners a steady bias of the pressure otherwise makes the row sink or climb
//    locally until particles slip through it. Where it acts, the relaxation is a volume source in
//    phase with the wave pressure (the row moves less than the flux says), which drains a wave's
//    amplitude at sinh(2k(h - d)) / (2 tau sinh(2kh)) per second: acting everywhere, it doubled
//    the height loss along the T = 1 s channel (19.8 % per wavelength against 10.0 % without).
//    With interface.relaxation = slow (the default), outside the end zones the row's
//    running-mean offset (time constant tau) is pulled back instead of its offset: a wave enters
//    that mean reduced by omega tau and in quadrature, so its drain is (omega tau)^2 smaller,
//    while a slow drift of the row's shape (neutral: nothing in the hybrid model restores it) is
//    damped everywhere.
//  * steady flow through the interface is filtered out (interface.mean_flow_time, tau, default
//    10 s): the row is a membrane, and a steady bias of the rate along it (under the wave
//    maker the mean pressure is lower than elsewhere by ~0.5 mm of head, from the mean flow the
//    plunger drives above the row, which a potential lower region cannot carry) would make the
//    potential's spatial variation grow linearly in time, hence a flow through the interface
//    that grows without bound. The rate has its running mean removed and the BEM sees the
//    integrated potential less its running mean: a second-order high-pass (s tau/(1 + s tau))^2,
//    which returns a steady bias to zero flow and passes waves with a phase lead 2/(omega tau).
//    With a wave maker the running means are taken over its last period instead
//    (interface.mean_flow_filter = periodic, the default there): waves at its period and
//    harmonics then pass untouched, and a bias is gone within a period.
// The row's dummy particles stand for the lower region's water just below the row, and the MPS
// operators read their velocity (the velocity divergence of the mixed PPE source above all).
// With interface.dummy_velocity = row every dummy of a column carries the row's (u, w): a field
// with du/dx != 0 but dw/dz = 0, whose spurious divergence (~k w in deep water) puts a pressure
// in phase with w into the PPE source next to the row, i.e. a net power through the interface
// (scripts/interface_diagnostics.py measured it: the fluid just above lags the row's u by ~0.2
// rad). With `potential` (the default) each dummy carries the lower region's flow continued to
// its own depth (depth_continuation.hpp: a second-order series in depth, its smooth part
// only). That leaves the row no damping of a slow drift of its shape, so it wants
// interface.relaxation = slow (above). Either way a column moves rigidly with its row
// particle, so the wall's number density never changes.
// The BEM's upper boundary is the row itself, z = -(d + l0/2); the polyline z = -d is where the
// fluid sees its boundary.
//
// Two ways to step it (case key interface.coupling):
//  * explicit (the paper's): before the pressure solve, Phi advances with the previous step's
//    pressure and the row moves with the resulting velocity, which the PPE source sees. The
//    lower region's inertia is fed back with a lag of one step, an added-mass loop whose gain
//    grows with resolution: fine spacings go unstable.
//  * implicit: the row first moves with its old velocity v^n. Its velocity at t + dt is
//    v(P^{n+1}) = v_ref + R (P^{n+1} - P^n), v_ref being the chain fed with P^n, R = dv/dP its
//    dense linear response (one matrix-vector product with the BEM's flux operator). The
//    interface acceleration (v^{n+1} - v^n)/dt enters the PPE the way any wall's does, through
//    its dummies' pressure P_j = P_i + rho g (z_i - z_j) - rho a_j.(r_j - r_i), so the PPE
//    solves for the pressure and the interface motion together (a Neumann condition
//    dP/dn = rho (g - a).n whose a is the lower region's response: a monolithic
//    Dirichlet-to-Neumann coupling, free of the added-mass instability). The operator's extra
//    term -C x is applied matrix-free (apply_implicit). After the solve Phi is committed with
//    P^{n+1}, the row gets v^{n+1} and its height is corrected to z^n + dt w^{n+1}.
// Node-to-node noise of the MPS pressure is what the filter is for: with the binomial filter
// over 5 nodes the row of a sloshing tank roughened and broke within 2 s; over 15 nodes
// (response cos^14(k l0 / 2): 0.997 for 150 nodes per wavelength) it stays smooth.
#pragma once
#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "hywave/bem/mesh.hpp"
#include "hywave/bem/solver.hpp"
#include "hywave/coupling/depth_continuation.hpp"
#include "hywave/io/case.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/particles/particle_set.hpp"
#include "hywave/pressure/ppe.hpp"
#include "hywave/wavemakers/absorber.hpp"
#include "hywave/wavemakers/wave_maker.hpp"

namespace hywave::coupling {

/// Filters of the interface data (case key interface.smoothing).
void running_average(std::span<const double> in, int width, std::span<double> out);
void savitzky_golay(std::span<const double> in, int width, std::span<double> out);
void binomial(std::span<const double> in, int width, std::span<double> out);

/// Spacing at which the short-wave damping below was designed: its (1, 2, 1)/4 form there [m].
inline constexpr double kShortWaveReferenceSpacing = 0.01;
/// Width (odd, nodes) of the binomial filter B of the short-wave damping at node spacing
/// `spacing`: 2m + 1 with m = max(1, round((kShortWaveReferenceSpacing / spacing)^2)). For resolved
/// waves (I - B)^2 ~ (m (k spacing)^2 / 4)^2, so keeping m spacing^2 fixed damps a given physical
/// wavelength by the same amount per step at every spacing; with the 3-point B at every spacing
/// the damping of a 5 cm feature fell 16-fold from 0.01 to 0.005 m, and at 0.005 m the row of a
/// steep T = 0.6 s wave over d = 0.1 m grew spikes just past the left end zone and leaked.
int short_wave_damping_width(double spacing);
/// One application of the short-wave damping: phi <- phi - s (I - B)^2 phi, B the binomial
/// filter of `width` nodes (mirrored ends), s = `strength` in (0, 1]. At s = 1 the response is
/// 1 - (1 - cos^(width-1)(k l / 2))^2: 0 at the node-to-node wave, 1 - O((k l)^4) for resolved
/// ones.
void damp_short_waves(std::vector<double>& phi, int width, std::vector<double>& work,
                      double strength = 1.0);
/// Time step at which the short-wave damping was designed (the examples' time.dt_max) [s]: one
/// application of strength 1 per kShortWaveReferenceStep is its rate.
inline constexpr double kShortWaveReferenceStep = 1.0e-3;
/// The short-wave damping over a step dt, at the rate of one full application per
/// kShortWaveReferenceStep: n = ceil(dt / kShortWaveReferenceStep) applications of strength
/// dt / (n kShortWaveReferenceStep) (so never above 1, where s (I - B)^2 stays a contraction).
/// At dt = 1 ms it is the single full application the examples were validated with. Applied
/// once a step whatever the step (before), the damping per second fell as 1/dt: at dt 1.5 ms the
/// row of the l0 = 0.005 m T = 1 s channel grew bumps mid-tank (x = 1 m) and leaked from
/// t = 5.1 s; at the rate it ran to 11.4 s (and then failed at the left wall, set off by spurious
/// free-surface particles above the row, which mps.surface_detection = neighbor_count removes).
void damp_short_waves_over(std::vector<double>& phi, int width, double dt,
                           std::vector<double>& work);

/// Depth of the BEM's upper boundary for an interface polyline at depth d: the row's particles,
/// half a spacing below it (see above) [m].
inline double bem_interface_depth(double d, double l0) { return d + 0.5 * l0; }

/// The lower region a hybrid channel solves on (length lx, depth h, interface polyline at depth
/// d, particle spacing l0): interface elements of about l0 at bem_interface_depth(d, l0), the
/// vertical walls graded from l0 at the interface towards the bottom (ratio 3).
bem::BoundaryMesh channel_lower_region(double lx, double h, double d, double l0);

/// The high-pass of interface.mean_flow_time (see above), node by node: the rate has its running
/// mean removed before it is integrated into phi, and the BEM sees phi less its running mean.
/// Two kinds of running mean (interface.mean_flow_filter):
///  * exponential, time constant tau (weight min(1, dt/tau) per step): (s tau / (1 + s tau))^2
///    on the integrated rate, a phase lead 2/(omega tau) on waves;
///  * periodic: the mean over the last `window` seconds (one wave-maker period), kept as kBins
///    bins of window/kBins: a wave at the wave maker's period or any of its harmonics averages
///    to exactly zero over the window, so it passes with neither gain nor phase error, while a
///    steady bias is gone one window after it appears.
/// tau = 0 and window = 0: everything passes unchanged.
class SteadyFlowHighPass {
 public:
  static constexpr int kBins = 32;
  void reset(std::size_t nodes, double tau, double window = 0.0);
  bool enabled() const { return tau_ > 0.0 || window_ > 0.0; }
  /// The rate to integrate at node k for a raw rate r.
  double rate(std::size_t k, double r) const { return enabled() ? r - rate_mean_[k] : r; }
  /// The potential the BEM sees at node k for the integrated potential phi.
  double seen(std::size_t k, double phi) const { return enabled() ? phi - phi_mean_[k] : phi; }
  /// After a step: the running means take the step's raw rate and integrated potential.
  void update(std::span<const double> raw_rate, std::span<const double> phi, double dt);

  /// The running means and bins, for a checkpoint (interface_checkpoint.cpp).
  void save_state(io::CheckpointWriter& w) const;
  void load_state(io::CheckpointReader& r);

 private:
  void push_bin();
  double tau_ = 0.0, window_ = 0.0;
  std::vector<double> rate_mean_, phi_mean_;
  // periodic: integrals over the bin being filled, and the ring of the last kBins complete ones
  std::vector<double> bin_rate_, bin_phi_, ring_rate_, ring_phi_;
  double bin_time_ = 0.0;
  int head_ = 0, filled_ = 0;
};

class HybridInterface {
 public:
  explicit HybridInterface(const Case& c);

  /// Weight of the relaxation at x: 1 everywhere (interface.relaxation = everywhere), or 1 within
  /// half of interface.relaxation_length of an end of the lower region, tapering to 0 (cosine)
  /// at the full length (relaxation = ends); at the left end the zone is measured from the
  /// wave maker's far edge (plunger: its width; piston, flap: half the stroke).
  /// Under a rigid body (its current x-extent, plus the same half length and taper on each
  /// side) the weight is 1 as well: the bilge corners of a moored hull bias the mean pressure on
  /// the row below them, and a free row there climbed until it broke (the hybrid green-water
  /// case failed at t = 7.7 s with the old interface defaults, 8.5 s with the new).
  double relaxation_weight(double x) const;

  bool implicit() const { return implicit_; }

  /// A piston or flap reaches into the lower region: its left wall (outward normal -x) gets the
  /// flux q = dphi/dn = -u(z, t) of the paddle's face velocity at time t [s], in the linear sense
  /// (the mesh stays at x = 0; only the right-hand side changes, the factorization is kept).
  /// Holds for the following solves until called again.
  void prescribe_left_wall(const wavemakers::WaveMaker& wm, double t);

  /// Before the pressure solve; moves the group (the caller must not). Explicit: Phi advances
  /// with the present pressure, the group gets the new velocity and moves with it. Implicit: the
  /// group moves with its old velocity and gets the acceleration to v_ref (see above).
  void begin_step(ParticleSet& s, double dt, double gravity);

  /// Implicit only, after the PPE is assembled: the rows that see dummies of the group and
  /// their coefficients d(b_i)/d(v_j) through the dummies' pressure.
  void prepare_implicit(const ParticleSet& s, const NeighborList& nl,
                        const pressure::PpeSystem& sys, double dt);
  /// y += -C x for a vector x over the PPE rows (the interface term of the PPE operator).
  void apply_implicit(std::span<const double> x, std::span<double> y) const;

  /// After the pressure solve. Implicit: Phi committed with the new pressure, new velocity of the
  /// group, positions corrected. Explicit: nothing.
  void finish_step(ParticleSet& s, double dt, double gravity);

  const std::vector<double>& node_x() const { return node_x_; }
  /// The potential at node k as the BEM sees it (with interface.mean_flow_time, high-passed).
  double node_phi(std::size_t k) const { return high_pass_.seen(k, phi_[k]); }
  Vec2 velocity_at(double x) const { return bem_->interface_velocity_at(x); }
  double z_bem() const { return z_bem_; }
  double assembly_seconds() const { return bem_->assembly_seconds(); }
  double factorization_seconds() const { return bem_->factorization_seconds(); }
  double solve_seconds() const { return solve_s_; }
  double exchange_seconds() const { return exchange_s_; }

  /// Everything the interface carries from one step to the next, for a checkpoint
  /// (interface_checkpoint.cpp; a member added here that outlives a step goes there too).
  /// load_state also repeats the last BEM solve, so that velocity_at() answers as before.
  void save_state(io::CheckpointWriter& w) const;
  void load_state(io::CheckpointReader& r);

 private:
  void build_layout(const ParticleSet& s, double dt);
  /// Lagrange to nodes then filter: per-row-particle values -> filtered nodal values (the row
  /// next to the end walls excluded and continued evenly across them).
  void to_nodes(std::span<const double> row_values, std::vector<double>& nodal) const;
  /// Rate of the row's particles from the present pressure and positions (eq. 4).
  void rates(const ParticleSet& s);
  /// Moves the group with its present velocity: vertically only (see the header).
  void move(ParticleSet& s, double dt) const;
  /// Vertical speed of a group particle carrying velocity v: w, less a slow relaxation towards its
  /// height at rest (interface.relaxation_time; see the header).
  /// With interface.kinematics = nonlinear, also less u d(eta)/dx: the kinematic condition of
  /// the surface z = eta(x, t) that the fluid slides along with velocity (u, w) (the slope
  /// upwind, from the layout; see the header).
  double shape_speed(std::size_t g, Vec2 v) const {
    double speed = v.z;
    if (advect_) {
      const std::size_t col = column_of(g);
      speed -= v.x * (v.x > 0.0 ? slope_back_[col] : slope_fwd_[col]);
    }
    if (relaxation_time_ <= 0.0) return speed;
    const double offset = relaxation_offset(g);
    return speed - (group_pinned_[g] ? offset : offset - relax_mean_) / relaxation_time_;
  }
  /// The displacement the relaxation pulls back: within the end zones the group particle's
  /// offset from its height at rest, weighted by relaxation_weight; with relaxation = slow, plus
  /// elsewhere the offset's running mean (time constant relaxation_time), so that the row's slow
  /// drift is pulled back everywhere while its waves are not (see the header).
  double relaxation_offset(std::size_t g) const {
    const double w = group_relax_[g];
    return w * (group_z_[g] - group_rest_[g]) +
           (slow_relaxation_ ? (1.0 - w) * group_slow_[g] : 0.0);
  }
  /// Velocity of every group particle from nodal (u, w): cubic Lagrange interpolation at its x,
  /// plus, with interface.dummy_velocity = potential, a dummy's change of velocity with depth.
  void group_velocities(const Eigen::VectorXd& un, const Eigen::VectorXd& wn,
                        std::vector<Vec2>& out) const;
  /// Group slot of the row particle heading group slot g's column (the column moves with it).
  std::size_t column_of(std::size_t g) const { return static_cast<std::size_t>(group_col_[g]); }

  /// Phi_nodes = phi_ + dt * rate, BEM solve, velocities of the group into group_v_.
  void solve_velocities(double dt);

  bool implicit_;
  double re_lap_ = 0.0, lap_coef_ = 0.0;
  double density_, gravity_;
  /// The filter of interface.smoothing; null for "none".
  void (*filter_)(std::span<const double>, int, std::span<double>) = nullptr;
  int width_;
  double z_bem_;
  std::unique_ptr<bem::LowerRegionSolver> bem_;
  Eigen::VectorXd q_walls_;        ///< prescribed wall fluxes [m/s] (prescribe_left_wall)
  std::vector<int> left_slots_;    ///< their slots on the left wall
  std::vector<Vec2> slot_points_;  ///< point of each wall slot [m]
  bool wall_flux_ = false;         ///< q_walls_ is not all zero
  std::optional<wavemakers::Absorber> absorber_;  ///< damps phi in the absorbing zone
  std::vector<double> node_x_, phi_;
  Eigen::VectorXd phi_eigen_;
  double solve_s_ = 0.0, exchange_s_ = 0.0;

  // Layout of the present step (rebuilt each step; buffers reused).
  std::vector<std::uint32_t> row_particles_;  // the row's wall particles, by increasing x
  std::vector<double> row_x_, row_rate_;
  std::vector<std::pair<double, std::uint32_t>> samples_;  // (x, row index), built and sorted
  std::vector<std::uint32_t> sample_of_;  // interpolation samples: row index, x (sorted)
  std::vector<double> sample_x_;
  mutable std::vector<double> sample_values_;
  std::vector<std::int32_t> node_first_;  // Lagrange stencils samples -> nodes
  std::vector<std::array<double, 4>> node_w_;
  std::vector<std::uint32_t> group_particles_;  // every particle of the group (wall + dummy)
  std::vector<std::int32_t> group_first_;       // Lagrange stencils nodes -> group particles
  std::vector<std::array<double, 4>> group_w_;
  std::vector<std::int32_t> group_slot_;  // particle -> index in group_particles_ or -1
  std::vector<std::int32_t> group_col_;   // per group slot: slot of its column's row particle
  std::vector<double> group_depth_;       // per group slot: depth below its row particle [m]
  bool potential_dummies_ = false;        ///< interface.dummy_velocity == "potential"
  mutable DepthContinuation deep_;        // the dummies' change of velocity with depth
  std::vector<Vec2> group_v_, group_v_old_;
  double relaxation_time_ = 0.0;
  double relaxation_length_ = 0.0;      ///< 0: the relaxation acts everywhere [m]
  double relaxation_left_extra_ = 0.0;  ///< wave maker's footprint added to the left zone [m]
  /// Current x-extent (min, max) of each rigid body's particles: the row under a body is
  /// relaxed as at the ends (relaxation_weight) [m].
  std::vector<std::pair<double, double>> body_spans_;
  std::vector<double> group_relax_;  // per group particle: relaxation_weight at its x
  bool slow_relaxation_ = false;     ///< interface.relaxation == "slow"
  std::vector<double> slow_by_id_;   // running mean of each group particle's offset, by id [m]
  std::vector<double> group_slow_;   // per group particle: slow_by_id_ at layout time [m]
  bool relaxation_conserves_volume_ = true;  ///< interface.relaxation_volume == "conserved"
  double relax_mean_ = 0.0;                  // mean of relaxation_offset over the free row [m]
  bool damp_ = true;
  int damp_width_ = 3;            ///< short_wave_damping_width of the node spacing
  bool quadratic_ = true;         ///< interface.bernoulli == "quadratic"
  bool advect_ = true;            ///< interface.kinematics == "nonlinear"
  /// Per group slot (set at the row's particles): the slope of the row's displacement from rest
  /// towards the previous and the next row particle in x (0 at an end or a pinned neighbour).
  std::vector<double> slope_back_, slope_fwd_;
  SteadyFlowHighPass high_pass_;  ///< interface.mean_flow_time
  /// Commits the step's potential (phi_eigen_ was solved with the present nodal_ rate): the
  /// short-wave damping, and with mean_flow_time the running means of rate and potential.
  void commit_potential(double dt);
  std::vector<double> damp_work_;
  std::vector<double> rest_z_by_id_;          // height at rest of each group particle, by id
  std::vector<double> group_rest_, group_z_;  // per group particle: at rest, at layout time
  /// Per group particle: behind the left end of the lower region (x < 0, under a piston or flap
  /// whose floor the row reaches behind it, lattice.cpp): held at its height, so that the paddle's
  /// lowest particles always slide on it and no fluid slips under the paddle.
  std::vector<char> group_pinned_;
  mutable std::vector<double> nodal_raw_, nodal_;

  // Implicit term: rows of the PPE coupled to the group, entries (group slot, coefficient).
  double dt_ = 0.0;
  double l0_ = 0.0;
  std::vector<std::int32_t> row_ppe_;  // PPE row of each row particle, or -1
  std::vector<std::uint32_t> coupled_rows_, coupled_start_;
  std::vector<std::pair<std::int32_t, Vec2>> coupled_entries_;
  mutable std::vector<double> x_rate_;
  mutable Eigen::VectorXd dphi_, du_, dw_;
  mutable std::vector<Vec2> dv_;
};

}  // namespace hywave::coupling
