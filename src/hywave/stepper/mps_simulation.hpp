// The MPS time loop for one case: owns the particles and the reusable work buffers, and strings
// the stages of seed Fig. 2 together, one line per physical stage.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hywave/bodies/rigid_body.hpp"
#include "hywave/coupling/interface.hpp"
#include "hywave/io/case.hpp"
#include "hywave/mps/kernel.hpp"
#include "hywave/neighbors/neighbor_list.hpp"
#include "hywave/particles/particle_set.hpp"
#include "hywave/pressure/ppe.hpp"
#include "hywave/pressure/solver.hpp"
#include "hywave/wavemakers/absorber.hpp"
#include "hywave/wavemakers/wave_maker.hpp"

namespace hywave {

/// Wall-clock seconds spent in each phase since the start of the run.
struct PhaseTimes {
  double neighbors = 0, solids = 0, explicit_step = 0, ppe_assembly = 0, ppe_solve = 0,
         correction = 0, bodies = 0, output = 0;
};

struct StepReport {
  double dt = 0.0;  ///< step taken [s]
  int ppe_iterations = 0;
  double ppe_residual = 0.0;  ///< relative residual reached
  bool ppe_converged = true;
  std::size_t lost = 0;  ///< fluid particles removed in this step
};

class MpsSimulation {
 public:
  /// Generates the particles; throws InputError for geometry the lattice cannot hold.
  explicit MpsSimulation(const Case& c);

  /// The step the case asks for at the present state: the fixed time.dt, or the CFL- and
  /// viscosity-limited step, grown by at most 5% per step so the source term stays smooth.
  double next_dt() const;

  /// One step of seed Fig. 2. Throws SimulationError when the state becomes invalid.
  StepReport advance(double dt);

  /// Lets the initial lattice settle before t = 0 (time.settle): steps with walls, wave maker and
  /// interface held still and the fluid's velocity damped after each step (to zero when
  /// damping_time is 0), so that the lattice's own rearrangement under gravity is spent before
  /// the run starts. The clock, step count and phase timers stay at zero.
  void settle(double duration, double damping_time);

  const Case& case_def() const { return case_; }
  const ParticleSet& particles() const { return particles_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const mps::ReferenceValues& reference() const { return ref_; }
  const PhaseTimes& phase_times() const { return times_; }
  PhaseTimes& phase_times() { return times_; }
  double time() const { return time_; }
  /// Gravity at time t: case gravity, grown over time.gravity_ramp by g (1 - cos(pi t / T)) / 2.
  double gravity_at(double t) const;
  long steps() const { return steps_; }
  std::size_t lost_particles() const { return lost_total_; }
  /// Where and when the first fluid particle was lost, in words ("" while none is).
  const std::string& first_loss() const { return first_loss_; }
  std::size_t initial_fluid_particles() const { return n_fluid_initial_; }
  /// The MPS/BEM interface of a hybrid run; null for pure MPS.
  const coupling::HybridInterface* hybrid_interface() const { return interface_.get(); }
  /// The rigid bodies of the case, in its order.
  const std::vector<bodies::RigidBody>& bodies() const { return bodies_; }
  /// Fluid particles are lost when they leave this box [m].
  const LimitParameters& domain() const { return domain_; }

  /// Everything that carries over from one step to the next, in a fixed order: clock, step
  /// count, time-step controller, neighbour-list build, phase timers, the particles in their
  /// present order, the bodies, the MPS/BEM interface and the pressure solver's reuse state
  /// (io/checkpoint.hpp). A simulation built from the same case and given load_state continues
  /// bit for bit as this one would (at the same thread count). Call between steps.
  void save_state(io::CheckpointWriter& w) const;
  /// Throws InputError when the checkpoint does not fit this simulation's case.
  void load_state(io::CheckpointReader& r);

 private:
  void refresh_neighbors();
  void move_solids(double dt);
  std::size_t remove_lost_particles();
  /// Solves the PPE of the step for a unit acceleration of each free degree of freedom of `body`
  /// and gives the body the added-mass matrix that results (bodies/rigid_body.hpp).
  void measure_added_mass(bodies::RigidBody& body, double dt);
  pressure::SolveInfo solve_pressure(std::span<const double> b, std::span<double> x);
  bool coupled_solve() const;  ///< the PPE carries the implicit interface term

  Case case_;
  mps::ReferenceValues ref_;
  ParticleSet particles_;
  NeighborList neighbors_;
  std::unique_ptr<pressure::PressureSolver> solver_;
  pressure::PpeSystem ppe_;
  std::unique_ptr<coupling::HybridInterface> interface_;
  std::unique_ptr<wavemakers::WaveMaker> wave_maker_;
  std::unique_ptr<wavemakers::Absorber> absorber_;  ///< absorber section; null without
  std::vector<bodies::RigidBody> bodies_;
  PhaseTimes times_;
  LimitParameters domain_;

  double time_ = 0.0;
  double gravity_ = 0.0;   ///< gravity of the step being taken (time.gravity_ramp) [m/s^2]
  /// mps.surface_detection = neighbor_count: the neighbours that keep a flagged particle
  /// interior (pressure::full_neighbourhood_count); 0 with number_density alone.
  int surface_min_neighbours_ = 0;
  bool settling_ = false;  ///< inside settle(): solids and interface held, clock stopped
  long steps_ = 0;
  double last_dt_ = 0.0;
  double cutoff_ = 0.0;       // neighbour-list radius: largest influence radius plus a skin [m]
  double near_cutoff_ = 0.0;  // near list: smallest influence radius plus the skin [m]
  double skin_ = 0.0;         // [m]
  bool rebuild_ = true;
  std::size_t lost_total_ = 0;
  std::string first_loss_;
  std::size_t n_fluid_initial_ = 0;
  std::vector<Vec2> built_at_;  // positions when the neighbour list was built
  std::vector<Vec2> scratch_vec_;
  std::vector<Vec2> shift_vec_, shift_du_;  // particle shifting
  std::vector<std::uint8_t> lost_flag_;
  std::vector<Vec2> response_acc_;  // added-mass measurement
  std::vector<double> response_b_, response_x_, response_p_;
};

}  // namespace hywave
