#include "hywave/bodies/rigid_body.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "hywave/errors.hpp"
#include "hywave/geometry/polygon.hpp"
#include "hywave/io/checkpoint.hpp"
#include "hywave/mps/kernel.hpp"

namespace hywave::bodies {

namespace {
Vec2 rotate(Vec2 d, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * d.x - s * d.z, s * d.x + c * d.z};
}
/// Velocity of a point at d from the axis of a rotation at omega (counterclockwise) [m/s].
Vec2 spin(double omega, Vec2 d) { return {-omega * d.z, omega * d.x}; }
}  // namespace

RigidBody::RigidBody(const BodySpec& spec, std::int32_t group, double fluid_density,
                     double spacing)
    : spec_(spec), group_(group), density_(fluid_density), spacing_(spacing) {
  const DofMotion* dofs[3] = {&spec.sway, &spec.heave, &spec.roll};
  for (int k = 0; k < 3; ++k) {
    mode_[k] = dofs[k]->mode == "fixed"    ? Mode::Fixed
               : dofs[k]->mode == "forced" ? Mode::Forced
                                           : Mode::Free;
    forced_[k] = {.amplitude = dofs[k]->amplitude,
                  .omega = 2.0 * std::numbers::pi / dofs[k]->period,
                  .phase = dofs[k]->phase,
                  .ramp_time = dofs[k]->ramp_periods * dofs[k]->period};
  }
  const Vec2 g0 = spec.center_of_gravity + spec.initial_offset;
  q0_ = {g0.x, g0.z, spec.initial_angle};
  q_ = q0_;
  for (Vec2 p : spec.hull) local_hull_.push_back(p - spec.center_of_gravity);
  // Quadrature segments of at most l0/2 on each edge, with the outward normal.
  const double orient = geometry::signed_area(local_hull_) > 0 ? 1.0 : -1.0;
  const std::size_t n = local_hull_.size();
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2 p = local_hull_[e], q = local_hull_[(e + 1) % n];
    const double len = norm(q - p);
    const Vec2 t = (q - p) / len;
    const Vec2 normal = Vec2{t.z, -t.x} * orient;  // right of a counterclockwise edge
    const int m = std::max(1, static_cast<int>(std::ceil(len / (0.5 * spacing))));
    for (int k = 0; k < m; ++k)
      segments_.push_back({p + (q - p) * ((k + 0.5) / m), normal, len / m});
  }
  deck_z_ = local_hull_[0].z;
  deck_x0_ = deck_x1_ = local_hull_[0].x;
  for (Vec2 p : local_hull_) {
    deck_z_ = std::max(deck_z_, p.z);
    deck_x0_ = std::min(deck_x0_, p.x);
    deck_x1_ = std::max(deck_x1_, p.x);
  }
}

void RigidBody::attach(const ParticleSet& s) {
  std::int64_t max_id = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.group[i] == group_) max_id = std::max(max_id, s.id[i]);
  local_by_id_.assign(max_id + 1, Vec2{0.0, 0.0});
  const Vec2 g{q_[0], q_[1]};
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.group[i] != group_) continue;
    local_by_id_[s.id[i]] = rotate(s.position[i] - g, -q_[2]);
  }
}

std::vector<Vec2> RigidBody::hull() const {
  std::vector<Vec2> h;
  for (Vec2 p : local_hull_) h.push_back(position() + rotate(p, q_[2]));
  return h;
}

void RigidBody::move(double t, double dt, ParticleSet& s) {
  for (int k = 0; k < 3; ++k) {
    switch (mode_[k]) {
      case Mode::Free: q_[k] += dt * v_[k]; break;
      case Mode::Forced:
        q_[k] = q0_[k] + forced_[k].value(t);
        v_[k] = forced_[k].rate(t);
        break;
      case Mode::Fixed: v_[k] = 0.0; break;
    }
  }
  const Vec2 g = position(), vg = velocity();
  const double theta = q_[2], omega = v_[2];
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (s.group[i] != group_) continue;
    const Vec2 d = rotate(local_by_id_[s.id[i]], theta);
    const Vec2 old = s.velocity[i];
    s.position[i] = g + d;
    s.velocity[i] = vg + spin(omega, d);
    s.acceleration[i] = (s.velocity[i] - old) / dt;
  }
}

Vec2 RigidBody::unit_mode(int dof, Vec2 r) const {
  if (dof == 0) return {1.0, 0.0};
  if (dof == 1) return {0.0, 1.0};
  return spin(1.0, r - position());  // unit angular acceleration about the centre of gravity
}

void RigidBody::pressure_loads(const ParticleSet& s, std::span<const double> pressure,
                               double gravity, double re, bool clamp_negative, Vec2& force,
                               double& moment) const {
  wet_pos_.clear();
  wet_p_.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.group[i] != group_ || s.kind[i] != Kind::Wall || s.surface[i]) continue;
    wet_pos_.push_back(s.position[i]);
    wet_p_.push_back(pressure[i]);
  }
  force = {0.0, 0.0};
  moment = 0.0;
  const Vec2 g = position();
  const double re2 = re * re;
  for (const Segment& seg : segments_) {
    const Vec2 d = rotate(seg.mid, q_[2]);
    const Vec2 r = g + d, normal = rotate(seg.normal, q_[2]);
    double sw = 0.0, sp = 0.0;
    for (std::size_t j = 0; j < wet_pos_.size(); ++j) {
      const double r2 = norm2(wet_pos_[j] - r);
      if (r2 >= re2) continue;
      const double w = mps::weight(std::sqrt(r2), re);
      sw += w;
      sp += w * (wet_p_[j] + density_ * gravity * (wet_pos_[j].z - r.z));
    }
    if (sw <= 0.0) continue;
    double p = sp / sw;
    if (clamp_negative) p = std::max(p, 0.0);
    const Vec2 f = normal * (-p * seg.length);
    force += f;
    moment += cross(d, f);
  }
}

void RigidBody::set_added_mass(const Matrix3& m) {
  added_mass_ = m;
  steps_since_added_mass_ = 0;
}

void RigidBody::update(const ParticleSet& s, double gravity, double re, double dt, double t) {
  ++steps_since_added_mass_;
  pressure_loads(s, s.pressure, gravity, re, true, loads_.fluid_force, loads_.fluid_moment);
  loads_.mooring_x = loads_.mooring_moment = 0.0;
  const Vec2 g = position();
  for (const MooringSpec& m : spec_.moorings) {
    const Vec2 d = rotate(m.attachment - spec_.center_of_gravity, q_[2]);
    const Vec2 u = velocity() + spin(v_[2], d);
    const double side = (m.anchor.x > m.attachment.x) - (m.anchor.x < m.attachment.x);
    const double f = m.pretension * side - m.stiffness * (g.x + d.x - m.attachment.x) -
                     m.damping * u.x;
    loads_.mooring_x += f;
    loads_.mooring_moment += cross(d, Vec2{f, 0.0});
  }
  const Dof3 load{loads_.fluid_force.x + loads_.mooring_x,
                  loads_.fluid_force.z - spec_.mass * gravity,
                  loads_.fluid_moment + loads_.mooring_moment};
  const Dof3 inertia{spec_.mass, spec_.mass, spec_.inertia};
  // (m + M~) a^{n+1} = F + M~ a^n over the free degrees of freedom (see the header).
  Eigen::Matrix3d lhs = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (!free(i)) continue;
    rhs[i] = load[i];
    for (int j = 0; j < 3; ++j) {
      if (!free(j)) continue;
      lhs(i, j) = (i == j ? inertia[i] : 0.0) + added_mass_[i][j];
      rhs[i] += added_mass_[i][j] * a_[j];
    }
  }
  const Eigen::Vector3d acc = lhs.partialPivLu().solve(rhs);
  for (int k = 0; k < 3; ++k) {
    if (!free(k)) {
      a_[k] = 0.0;
      continue;
    }
    a_[k] = acc[k];
    v_[k] += dt * a_[k];
    if (!std::isfinite(v_[k]) || !std::isfinite(q_[k]))
      throw SimulationError(fmt::format(
          "body '{}': its {} motion became non-finite at t = {:.6g} s (load {:.4g}); the body "
          "coupling is unstable",
          spec_.name, k == 0 ? "sway" : k == 1 ? "heave" : "roll", t, load[k]));
  }
}

double RigidBody::deck_water(const ParticleSet& s, double l0) const {
  const Vec2 g = position();
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    const Vec2 r = rotate(s.position[i] - g, -q_[2]);
    count += r.z > deck_z_ && r.x >= deck_x0_ && r.x <= deck_x1_;
  }
  return density_ * l0 * l0 * double(count);
}

void RigidBody::save_state(io::CheckpointWriter& w) const {
  w.begin_section("body " + spec_.name);
  for (const Dof3* d : {&q_, &v_, &a_})
    for (double x : *d) w.f64(x);
  for (const auto& row : added_mass_)
    for (double x : row) w.f64(x);
  w.i64(steps_since_added_mass_);
  w.vec2(loads_.fluid_force);
  w.f64(loads_.fluid_moment);
  w.f64(loads_.mooring_x);
  w.f64(loads_.mooring_moment);
}

void RigidBody::load_state(io::CheckpointReader& r) {
  r.expect_section("body " + spec_.name);
  for (Dof3* d : {&q_, &v_, &a_})
    for (double& x : *d) x = r.f64();
  for (auto& row : added_mass_)
    for (double& x : row) x = r.f64();
  steps_since_added_mass_ = r.i64();
  loads_.fluid_force = r.vec2();
  loads_.fluid_moment = r.f64();
  loads_.mooring_x = r.f64();
  loads_.mooring_moment = r.f64();
}

}  // namespace hywave::bodies
