// Rigid bodies in the MPS region (seed paper, floating-body section and Figs. 9-11): a closed hull
// polygon made of wall particles with their dummy layers inside, moving rigidly in sway (x),
// heave (z) and roll (rotation about the centre of gravity, counterclockwise positive with x to
// the right and z up). Each degree of freedom is free, fixed or forced.
//
// Loads. The fluid force and moment per unit width are the pressure integrated over the hull,
//   F = -oint P n ds,   M = -oint P (r - r_G) x n ds,   n the hull's outward normal,
// on segments of at most l0/2, with P at each segment midpoint r_s interpolated from the body's
// wall particles that carry a pressure unknown (not free surface): the weighted mean, with the
// MPS weight w(r) of Koshizuka & Oka 1996 eq. 3 over re_n, of P_j + rho g (z_j - z_s), the wall
// particle's pressure carried hydrostatically from the wall row (l0/2 inside the hull, where the
// fluid sees its wall; geometry/lattice.hpp) to the hull. In hydrostatic water a hull thus feels
// exactly rho g times its submerged area. Dry hull points (no wet wall particle within re_n, or
// a negative interpolated value) feel no pressure.
//
// Motion. Newton-Euler equations per unit width about the centre of gravity:
//   m du/dt = F_x + f_moor,   m dw/dt = F_z - m g,   I domega/dt = M + M_moor,
// integrated by symplectic Euler: the loads from the pressure at the end of a step give the
// accelerations; the velocities are advanced; the next step moves the particles rigidly with
// them (positions r = r_G + R(theta) r_local, so the body never deforms).
//
// Added mass. The pressure of a step answers the acceleration a^n that the body's particles had in
// that step (the dummies' Neumann condition and the wall velocity in the source term,
// pressure/ppe.hpp): F = F_0 - M_A a^n, M_A the added mass. A plain staggered update
// m a^{n+1} = F amplifies errors by -M_A/m each step and diverges for bodies lighter than their
// added mass, whatever the time step (Foerster, Wall & Ramm 2007, CMAME 196, "Artificial added
// mass instabilities in sequential staggered coupling..."). The update used here is
//   (m + M~) a^{n+1} = F + M~ a^n    (free degrees of freedom; M~ symmetric 3x3),
// with M~ the discrete added mass of the present configuration, measured by solving the pressure
// equation of the step (same matrix) for a unit acceleration of each free degree of freedom
// (MpsSimulation). For M~ = M_A it returns the monolithic answer a^{n+1} = F_0 / (m + M_A) in one
// step; in general the error factor is (M~ - M_A)/(m + M~), below one in size for any
// M~ > (M_A - m)/2, so an estimate refreshed every added_mass_interval steps stays stable.
//
// Moorings: linear horizontal springs with pretension and damper (io/case.hpp, MooringSpec).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hywave/io/case.hpp"
#include "hywave/particles/particle_set.hpp"
#include "hywave/wavemakers/ramped_sine.hpp"

namespace hywave::bodies {

/// Generalised vector over (sway, heave, roll): [N/m, N/m, N m/m], or [m/s^2, m/s^2, rad/s^2].
using Dof3 = std::array<double, 3>;
using Matrix3 = std::array<std::array<double, 3>, 3>;

struct BodyLoads {
  Vec2 fluid_force{0.0, 0.0};  ///< pressure force on the hull [N/m]
  double fluid_moment = 0.0;   ///< its moment about the centre of gravity [N m/m]
  double mooring_x = 0.0;      ///< horizontal force of all mooring lines [N/m]
  double mooring_moment = 0.0; ///< their moment about the centre of gravity [N m/m]
};

class RigidBody {
 public:
  /// `group` is the particle group of the body's wall and dummy particles (geometry/lattice.hpp).
  /// `spacing` is l0 [m]; `fluid_density` rho [kg/m^3].
  RigidBody(const BodySpec& spec, std::int32_t group, double fluid_density, double spacing);

  /// Records the body-frame coordinates of the body's particles of the initial lattice.
  void attach(const ParticleSet& s);

  const BodySpec& spec() const { return spec_; }
  std::int32_t group() const { return group_; }
  bool free(int dof) const { return mode_[dof] == Mode::Free; }
  bool any_free() const { return free(0) || free(1) || free(2); }

  Vec2 position() const { return {q_[0], q_[1]}; }  ///< centre of gravity [m]
  double angle() const { return q_[2]; }             ///< roll angle [rad]
  Vec2 velocity() const { return {v_[0], v_[1]}; }   ///< of the centre of gravity [m/s]
  double angular_velocity() const { return v_[2]; }  ///< [rad/s]
  const BodyLoads& loads() const { return loads_; }
  /// The hull polygon at the present pose [m].
  std::vector<Vec2> hull() const;

  /// Moves the body over dt to time t (free: with its velocity; forced: by its law; fixed: not)
  /// and gives its particles their rigid position, velocity and acceleration (the velocity
  /// change over the step).
  void move(double t, double dt, ParticleSet& s);

  /// Rigid acceleration at point r of a unit acceleration of degree of freedom `dof` [m/s^2].
  Vec2 unit_mode(int dof, Vec2 r) const;

  /// Pressure force and moment on the hull from a pressure field over the particles (by index).
  /// `gravity` carries the wall particles' pressure to the hull (0 for an acceleration response,
  /// where `clamp_negative` is false too).
  void pressure_loads(const ParticleSet& s, std::span<const double> pressure, double gravity,
                      double re, bool clamp_negative, Vec2& force, double& moment) const;

  /// The discrete added mass (rows and columns sway, heave, roll) for the coupling update.
  void set_added_mass(const Matrix3& m);
  const Matrix3& added_mass() const { return added_mass_; }
  long steps_since_added_mass() const { return steps_since_added_mass_; }

  /// After the pressure solve: loads on the body, then the accelerations and velocities of its
  /// free degrees of freedom over dt. Throws SimulationError when they are not finite.
  void update(const ParticleSet& s, double gravity, double re, double dt, double t);

  /// Fluid mass per unit width on the deck: fluid particles above the hull's top (deck level in
  /// the body frame) and within its length, times rho l0^2 [kg/m].
  double deck_water(const ParticleSet& s, double l0) const;

  /// What the body carries from one step to the next (pose, velocities, the last accelerations,
  /// loads, the added mass and its age), for a checkpoint (io/checkpoint.hpp). The rest follows
  /// from the spec and the initial lattice.
  void save_state(io::CheckpointWriter& w) const;
  void load_state(io::CheckpointReader& r);

 private:
  enum class Mode { Free, Fixed, Forced };

  BodySpec spec_;
  std::int32_t group_;
  double density_;
  double spacing_;
  std::array<Mode, 3> mode_{};
  std::array<wavemakers::RampedSine, 3> forced_{};  ///< forced laws, from the initial pose
  Dof3 q0_{};  ///< initial pose (x_G, z_G, theta)
  Dof3 q_{}, v_{}, a_{};
  Matrix3 added_mass_{};
  long steps_since_added_mass_ = 1L << 40;
  BodyLoads loads_;
  std::vector<Vec2> local_hull_;  ///< hull vertices relative to the centre of gravity, theta = 0
  struct Segment {
    Vec2 mid, normal;  ///< body frame; normal outward
    double length;
  };
  std::vector<Segment> segments_;
  std::vector<Vec2> local_by_id_;    ///< body-frame coordinates of particle id (bodies only)
  double deck_z_ = 0.0, deck_x0_ = 0.0, deck_x1_ = 0.0;  ///< body frame [m]
  mutable std::vector<Vec2> wet_pos_;
  mutable std::vector<double> wet_p_;
};

}  // namespace hywave::bodies
