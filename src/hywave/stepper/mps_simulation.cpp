#include "hywave/stepper/mps_simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hywave/errors.hpp"
#include "hywave/geometry/lattice.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/mps/stages.hpp"

namespace hywave {

namespace {
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace

MpsSimulation::MpsSimulation(const Case& c)
    : case_(c),
      ref_(mps::reference_values(c.spacing, c.mps.re_number_density, c.mps.re_laplacian)),
      particles_(geometry::generate_particles(c)),
      solver_(pressure::make_pressure_solver(c.pressure.solver,
                                             {.tolerance = c.pressure.tolerance,
                                              .max_iterations = c.pressure.max_iterations,
                                              .amg_min_rows = c.pressure.amg_min_rows,
                                              .amg_reuse = c.pressure.amg_reuse})) {
  n_fluid_initial_ = particles_.count(Kind::Fluid);
  if (c.wavemaker.enabled) wave_maker_ = wavemakers::make_wave_maker(c.wavemaker);
  if (c.absorber.enabled) absorber_ = std::make_unique<wavemakers::Absorber>(c);
  if (c.hybrid) interface_ = std::make_unique<coupling::HybridInterface>(c);
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    bodies_.emplace_back(c.bodies[b], geometry::kBodyGroupBase + static_cast<std::int32_t>(b),
                         c.fluid.density, c.spacing);
    bodies_.back().attach(particles_);
  }
  if (c.mps.surface_detection == "neighbor_count")
    surface_min_neighbours_ =
        pressure::full_neighbourhood_count(ref_, c.mps.surface_neighbor_ratio);
  skin_ = 0.5 * c.spacing;
  cutoff_ = std::max(ref_.re_n, ref_.re_lap) + skin_;
  near_cutoff_ = std::min(ref_.re_n, ref_.re_lap) + skin_;  // the short-range operators' list
  domain_ = c.limits;
  if (!(domain_.x_min < domain_.x_max && domain_.z_min < domain_.z_max)) {
    Vec2 lo = particles_.position[0], hi = lo;
    for (Vec2 p : particles_.position) {
      lo = {std::min(lo.x, p.x), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.z, p.z)};
    }
    const double margin = 2.0 * c.spacing;
    domain_.x_min = lo.x - margin;
    domain_.x_max = hi.x + margin;
    domain_.z_min = lo.z - margin;
    domain_.z_max = hi.z + (hi.z - lo.z);  // room for splashes above the walls
  }
  refresh_neighbors();
  mps::update_number_density(particles_, neighbors_, ref_.re_n);
}

double MpsSimulation::next_dt() const {
  if (case_.time.dt > 0.0) return case_.time.dt;
  const auto& v = particles_.velocity;
  const auto& p = particles_.pressure;
  const std::size_t n = particles_.size();
  double u2 = 0.0, p_max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : u2, p_max)
  for (std::size_t i = 0; i < n; ++i) {
    u2 = std::max(u2, norm2(v[i]));
    p_max = std::max(p_max, p[i]);
  }
  const double l0 = case_.spacing;
  double dt = case_.time.dt_max;
  if (u2 > 0.0) dt = std::min(dt, case_.time.cfl * l0 / std::sqrt(u2));
  // The pair forces of the pressure gradient grow stiffer with the pressure: the 2 m dam-break
  // column of examples/bench_dambreak.yaml at l0 = 1.77 mm (640k particles) blew up at its
  // bottom once dt sqrt(p_max / rho) / l0 passed about 0.8 (dt = 0.5 ms, p = 8 kPa) and ran at
  // 0.63 (dt = 0.25 ms, 80 steps).
  if (case_.time.pressure_cfl > 0.0 && p_max > 0.0)
    dt = std::min(dt, case_.time.pressure_cfl * l0 / std::sqrt(p_max / case_.fluid.density));
  const double nu = case_.fluid.kinematic_viscosity;
  if (nu > 0.0) dt = std::min(dt, 0.2 * l0 * l0 / nu);
  if (last_dt_ > 0.0) dt = std::min(dt, 1.05 * last_dt_);
  return dt;
}

void MpsSimulation::refresh_neighbors() {
  if (!rebuild_) {
    double max_d2 = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      max_d2 = std::max(max_d2, norm2(particles_.position[i] - built_at_[i]));
    // Two particles may each move by half the skin before a pair can slip in unseen.
    if (4.0 * max_d2 < skin_ * skin_) return;
  }
  ScopedTimer t(times_.neighbors);
  neighbors_.compute_cell_order(particles_.position, cutoff_);
  particles_.permute(neighbors_.order());
  neighbors_.build(particles_.position, cutoff_, near_cutoff_, skin_);
  built_at_ = particles_.position;
  rebuild_ = false;
}

void MpsSimulation::move_solids(double dt) {
  ParticleSet& s = particles_;
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.kind[i] == Kind::Fluid || s.group[i] == geometry::kFixed ||
        s.group[i] == geometry::kInterfaceGroup || s.group[i] >= geometry::kBodyGroupBase)
      continue;
    const Vec2 old = s.velocity[i];
    if (s.group[i] == geometry::kWaveMakerGroup)
      s.velocity[i] = wave_maker_->step_velocity(s.position[i], time_, dt);
    // A prescribed wall's acceleration enters the pressure its dummies show to the fluid
    // (ppe.hpp).
    s.acceleration[i] = (s.velocity[i] - old) / dt;
    s.position[i] += s.velocity[i] * dt;
  }
  if (!settling_)
    for (bodies::RigidBody& b : bodies_) b.move(time_ + dt, dt, s);  // rigid, with its velocity
  // The interface row moves with the lower region (seed eq. 4, Fig. 3; coupling/interface.hpp).
  if (interface_ && !settling_) {
    // A paddle's face below the interface: the lower region's left-wall flux at t + dt.
    if (wave_maker_ && wave_maker_->has_face())
      interface_->prescribe_left_wall(*wave_maker_, time_ + dt);
    interface_->begin_step(s, dt, gravity_);
  }
}

namespace {
/// The PPE matrix plus the implicit interface term (unsymmetric).
class CoupledPpeOperator final : public pressure::LinearOperator {
 public:
  CoupledPpeOperator(const pressure::PpeSystem& ppe, const coupling::HybridInterface& c)
      : a_(ppe.a), keys_(ppe.row_id), c_(c) {}
  std::size_t rows() const override { return a_.rows; }
  void multiply(std::span<const double> x, std::span<double> y) const override {
    a_.multiply(x, y);
    c_.apply_implicit(x, y);
  }
  void diagonal(std::span<double> d) const override { a_.diagonal(d); }
  bool symmetric() const override { return false; }
  const pressure::CsrMatrix* sparse_part() const override { return &a_; }
  std::span<const std::int64_t> row_keys() const override { return keys_; }

 private:
  const pressure::CsrMatrix& a_;
  std::span<const std::int64_t> keys_;
  const coupling::HybridInterface& c_;
};
}  // namespace

bool MpsSimulation::coupled_solve() const {
  return interface_ && interface_->implicit() && !settling_;
}

pressure::SolveInfo MpsSimulation::solve_pressure(std::span<const double> b, std::span<double> x) {
  if (coupled_solve()) return solver_->solve(CoupledPpeOperator(ppe_, *interface_), b, x);
  return solver_->solve(pressure::CsrOperator(ppe_.a, true, ppe_.row_id), b, x);
}

void MpsSimulation::measure_added_mass(bodies::RigidBody& body, double dt) {
  ParticleSet& s = particles_;
  const std::size_t n = s.size();
  bodies::Matrix3 m{};
  for (int k = 0; k < 3; ++k) {
    if (!body.free(k)) continue;
    response_acc_.assign(n, Vec2{0.0, 0.0});
    for (std::size_t i = 0; i < n; ++i)
      if (s.group[i] == body.group()) response_acc_[i] = body.unit_mode(k, s.position[i]);
    pressure::solid_response_rhs(s, neighbors_, ref_, case_.pressure, case_.fluid.density, dt,
                                 response_acc_, ppe_, response_b_);
    response_x_.assign(response_b_.size(), 0.0);
    solve_pressure(response_b_, response_x_);
    response_p_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if (ppe_.row_of[i] >= 0) response_p_[i] = response_x_[ppe_.row_of[i]];
    Vec2 f;
    double moment = 0.0;
    body.pressure_loads(s, response_p_, 0.0, ref_.re_n, false, f, moment);
    m[0][k] = -f.x;  // the load is -M_A a for the unit acceleration a = e_k
    m[1][k] = -f.z;
    m[2][k] = -moment;
  }
  // The exact added mass is symmetric; keep the free block, symmetrised.
  bodies::Matrix3 sym{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (body.free(i) && body.free(j)) sym[i][j] = 0.5 * (m[i][j] + m[j][i]);
  for (int i = 0; i < 3; ++i) sym[i][i] = std::max(sym[i][i], 0.0);
  body.set_added_mass(sym);
}

double MpsSimulation::gravity_at(double t) const {
  const double ramp = case_.time.gravity_ramp;
  if (ramp <= 0.0 || t >= ramp) return case_.gravity;
  return case_.gravity * 0.5 * (1.0 - std::cos(M_PI * std::max(t, 0.0) / ramp));
}

void MpsSimulation::settle(double duration, double damping_time) {
  settling_ = true;
  for (double t = 0.0; t < duration;) {
    const double dt = next_dt();
    advance(dt);
    t += dt;
    // Kinetic damping: the fluid keeps a share exp(-dt/tau) of its velocity (none for tau 0).
    const double keep = damping_time > 0.0 ? std::exp(-dt / damping_time) : 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (particles_.kind[i] == Kind::Fluid) particles_.velocity[i] *= keep;
  }
  settling_ = false;
  last_dt_ = 0.0;
  times_ = PhaseTimes{};
}

StepReport MpsSimulation::advance(double dt) {
  StepReport rep;
  rep.dt = dt;
  ParticleSet& s = particles_;
  const Case& c = case_;

  gravity_ = gravity_at(time_ + 0.5 * dt);  // time.gravity_ramp
  refresh_neighbors();                      // cell-sorted particles, list with skin
  {
    ScopedTimer t(times_.solids);
    move_solids(dt);  // interface (BEM velocity) and wave maker (prescribed) to t + dt
  }
  {
    ScopedTimer t(times_.explicit_step);
    mps::explicit_step(s, neighbors_, ref_, c.fluid.kinematic_viscosity, gravity_, dt,
                       scratch_vec_);  // u*, r*: gravity + viscosity
    mps::collisions(s, neighbors_, c.mps.collision_distance * c.spacing,
                    c.mps.collision_restitution, dt, scratch_vec_);  // too-close pairs
    mps::update_number_density(s, neighbors_, ref_.re_n);            // n* at r*
    pressure::detect_free_surface(s, ref_.n0, c.mps.surface_threshold);
    if (surface_min_neighbours_ > 0)
      pressure::keep_full_neighbourhoods_interior(s, neighbors_, ref_.re_n,
                                                  surface_min_neighbours_);
  }
  {
    ScopedTimer t(times_.ppe_assembly);
    pressure::assemble_ppe(s, neighbors_, ref_, c.pressure, c.fluid.density, gravity_, dt, ppe_);
  }
  {
    ScopedTimer t(times_.ppe_solve);
    if (coupled_solve()) {
      // (A - C) P = b - C P^n: the interface velocity responds to the pressure change.
      interface_->prepare_implicit(s, neighbors_, ppe_, dt);
      interface_->apply_implicit(ppe_.x, ppe_.b);  // x holds P^n (warm start)
    }
    const pressure::SolveInfo info = solve_pressure(ppe_.b, ppe_.x);  // seed eq. (3)
    rep.ppe_iterations = info.iterations;
    rep.ppe_residual = info.relative_residual;
    rep.ppe_converged = info.converged;
    for (double v : ppe_.x)
      if (!std::isfinite(v))
        throw SimulationError(fmt::format(
            "pressure solve produced a non-finite value at t = {:.6g} s (step {}); the run is "
            "unstable, try a smaller time step (time.cfl or time.dt)",
            time_, steps_ + 1));
    pressure::scatter_pressure(ppe_, c.pressure, s);
  }
  if (interface_ && !settling_) {
    ScopedTimer t(times_.solids);
    interface_->finish_step(s, dt, gravity_);  // implicit: Phi and the interface velocity at t + dt
  }
  if (!bodies_.empty() && !settling_) {
    ScopedTimer t(times_.bodies);
    for (bodies::RigidBody& b : bodies_) {
      if (b.any_free() && b.steps_since_added_mass() >= b.spec().added_mass_interval)
        measure_added_mass(b, dt);  // stabilises the coupling (rigid_body.hpp)
      b.update(s, gravity_, ref_.re_n, dt, time_ + dt);  // loads from P^{n+1}, then velocities
    }
  }
  {
    ScopedTimer t(times_.correction);
    mps::pressure_correction(s, neighbors_, ref_, c.fluid.density, gravity_, dt,
                             c.mps.pressure_gradient, scratch_vec_);
    if (c.mps.shifting == "fickian")
      mps::particle_shifting(s, neighbors_, ref_, c.mps.shifting_coefficient, 0.1 * c.spacing,
                             scratch_vec_, shift_vec_, shift_du_);
  }
  if (absorber_ && !settling_) absorber_->damp(s, dt);  // sponge layer at the far end
  if (!settling_) {
    time_ += dt;
    ++steps_;
  }
  last_dt_ = dt;
  rep.lost = remove_lost_particles();
  return rep;
}

void MpsSimulation::save_state(io::CheckpointWriter& w) const {
  w.begin_section("simulation");
  w.f64(time_);
  w.f64(gravity_);
  w.i64(steps_);
  w.f64(last_dt_);  // the 5% growth limit of next_dt
  w.boolean(rebuild_);
  w.u64(lost_total_);
  w.string(first_loss_);
  w.bytes(&times_, sizeof times_);
  // The neighbour list is a function of the positions it was built from (neighbor_list.hpp), so
  // those positions restore it exactly; so do the skin test and the next reordering.
  w.vec2s(built_at_);
  particles_.save_state(w);
  w.u64(bodies_.size());
  for (const bodies::RigidBody& b : bodies_) b.save_state(w);
  w.boolean(interface_ != nullptr);
  if (interface_) interface_->save_state(w);
  solver_->save_state(w);
}

void MpsSimulation::load_state(io::CheckpointReader& r) {
  r.expect_section("simulation");
  time_ = r.f64();
  gravity_ = r.f64();
  steps_ = r.i64();
  last_dt_ = r.f64();
  rebuild_ = r.boolean();
  lost_total_ = r.u64();
  first_loss_ = r.string();
  r.bytes(&times_, sizeof times_);
  built_at_ = r.vec2s();
  particles_.load_state(r);
  if (!rebuild_ && built_at_.size() != particles_.size())
    r.fail("checkpoint holds a neighbour-list build of another particle count");
  if (r.u64() != bodies_.size()) r.fail("checkpoint holds another number of bodies than the case");
  for (bodies::RigidBody& b : bodies_) b.load_state(r);
  if (r.boolean() != (interface_ != nullptr))
    r.fail("checkpoint and case differ in whether the run is hybrid");
  if (interface_) interface_->load_state(r);
  solver_->load_state(r);
  // The lists the next step would use.
  if (!rebuild_) neighbors_.build(built_at_, cutoff_, near_cutoff_, skin_);
}

std::size_t MpsSimulation::remove_lost_particles() {
  ParticleSet& s = particles_;
  const std::size_t n = s.size();
  lost_flag_.assign(n, 0);
  std::size_t lost = 0;
  std::size_t first = n;
  // A moving solid (interface row, wave maker) beyond the domain's own size outside it means its
  // motion has gone unstable; say so rather than let the neighbour grid grow without bound.
  const double wx = domain_.x_max - domain_.x_min, wz = domain_.z_max - domain_.z_min;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 r = s.position[i];
    const bool bad = !is_finite(r) || !is_finite(s.velocity[i]);
    const bool outside =
        r.x < domain_.x_min || r.x > domain_.x_max || r.z < domain_.z_min || r.z > domain_.z_max;
    if (s.kind[i] != Kind::Fluid) {
      if (bad)
        throw SimulationError(fmt::format("{} particle {} has a non-finite state at t = {:.6g} s",
                                          kind_name(s.kind[i]), s.id[i], time_));
      const bool far = r.x < domain_.x_min - wx || r.x > domain_.x_max + wx ||
                       r.z < domain_.z_min - wz || r.z > domain_.z_max + wz;
      if (far) {
        const std::int32_t g = s.group[i];
        const std::string what =
            g == geometry::kInterfaceGroup ? "MPS/BEM interface"
            : g == geometry::kWaveMakerGroup
                ? "wave maker"
                : "body '" + case_.bodies[g - geometry::kBodyGroupBase].name + "'";
        throw SimulationError(fmt::format(
            "{} particle {} of the moving {} left the domain at t = {:.6g} s: it is at (x, z) = "
            "({:.4g}, {:.4g}) m; its motion is unstable",
            kind_name(s.kind[i]), s.id[i], what, time_, r.x, r.z));
      }
      continue;
    }
    if (bad || outside) {
      lost_flag_[i] = 1;
      if (first == n) first = i;
      ++lost;
    }
  }
  if (lost == 0) return 0;
  lost_total_ += lost;
  const Vec2 r = s.position[first];
  const std::string where = fmt::format(
      "at t = {:.6g} s particle {} is at (x, z) = ({:.4g}, {:.4g}) m, outside the domain "
      "x in [{:.4g}, {:.4g}], z in [{:.4g}, {:.4g}] m or not finite",
      time_, s.id[first], r.x, r.z, domain_.x_min, domain_.x_max, domain_.z_min, domain_.z_max);
  if (first_loss_.empty()) first_loss_ = where;
  const double limit = case_.limits.max_lost_fraction * double(n_fluid_initial_);
  if (double(lost_total_) > limit)
    throw SimulationError(fmt::format("{} of {} fluid particles lost (limit {:.0f}, "
                                      "limits.max_lost_fraction = {}); {}",
                                      lost_total_, n_fluid_initial_, limit,
                                      case_.limits.max_lost_fraction, where));
  s.remove_if(lost_flag_);
  rebuild_ = true;
  return lost;
}

}  // namespace hywave
