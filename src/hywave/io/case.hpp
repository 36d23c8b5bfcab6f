// The case: one plain struct tree holding everything a run needs, with every default filled in.
// Loaded and validated once by io/case_loader; the rest of the library only reads it.
// SI units throughout; lengths that scale with the particle spacing are given in units of l0
// where the member's comment says so.
#pragma once
#include <string>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave {

struct FluidProperties {
  double density = 1000.0;              ///< rho [kg/m^3]
  double kinematic_viscosity = 1.0e-6;  ///< nu [m^2/s]
};

/// MPS model constants (Koshizuka & Oka 1996; Koshizuka et al. 1998).
struct MpsParameters {
  // 3.1 l0 for both radii (instead of the classic 2.1 and 4.0) keeps a still tank calm with the
  // mixed source term; with 2.1 the wall/free-surface corner drives a growing circulation.
  double re_number_density = 3.1;   ///< influence radius for n and the gradient [l0]
  double re_laplacian = 3.1;        ///< influence radius for the Laplacian [l0]
  double surface_threshold = 0.97;  ///< beta: free surface where n* < beta n0 [-]
  /// "number_density" (n* < beta n0 alone) or "neighbor_count": a flagged particle with at least
  /// ceil(surface_neighbor_ratio x count0) neighbours within re_n stays interior
  /// (pressure::keep_full_neighbourhoods_interior).
  std::string surface_detection = "number_density";
  double surface_neighbor_ratio = 0.85;  ///< gamma of neighbor_count [-]
  double collision_distance = 0.5;  ///< particles closer than this are pushed apart [l0]
  double collision_restitution = 0.2;  ///< restitution coefficient of that collision [-]
  /// Pressure gradient model: "symmetric" ((P_i + P_j) pair form, momentum conserving),
  /// "minimum" (K&O 1996 eq. 13) or "corrected_minimum" (eq. 13 with the Khayyer & Gotoh 2011
  /// corrective matrix). "symmetric" is the default for still water and violent flow (still tank
  /// within about 0.5 l0, dissipative dam break); for propagating waves "corrected_minimum" is
  /// far better (plunger waves in a 0.15 m channel: wavelength +2.9%, against +19% symmetric
  /// and +4% minimum) but it does not dissipate energy, so the channel examples choose it.
  std::string pressure_gradient = "symmetric";
  /// Particle shifting after each step: "none" or "fickian" (Lind et al. 2012 JCP 231 eq. 9-11,
  /// in the MPS form of Khayyer et al. 2017: dr = -D grad C, normal part removed near the free
  /// surface).
  std::string shifting = "none";
  double shifting_coefficient = 0.01;  ///< A: diffusion coefficient D = A l0^2 per step [-]
};

/// Pressure Poisson equation and its solver.
struct PressureParameters {
  std::string solver = "auto";  ///< name in the pressure-solver registry
  double tolerance = 1.0e-8;         ///< relative residual ||r||/||b|| at which the solve stops [-]
  int max_iterations = 2000;         ///< solve fails beyond this many iterations [-]
  /// Size of the system from which solver "auto" preconditions with AMG instead of Jacobi [-]
  long amg_min_rows = 4000;
  int amg_reuse = 32;                ///< time steps one AMG hierarchy serves at most [-]
  /// Source term of the PPE: "number_density" (Koshizuka et al. 1998) or "mixed" (velocity
  /// divergence plus a weighted number-density term, Tanaka & Masunaga 2010).
  std::string source = "mixed";
  double relaxation = 0.05;          ///< gamma: weight of the number-density source term [-]
  /// Number-density source within re_n of the free surface: "both" (deficit and excess) or
  /// "compression" (excess only; a deficit there is mostly the missing neighbours above).
  std::string near_surface_density = "both";
  double compressibility = 1.0e-8;   ///< alpha: artificial compressibility [1/Pa]
  std::string negative = "clamp";    ///< "clamp": negative pressure set to zero; "allow"
};

struct TimeParameters {
  double end = 1.0;              ///< simulated end time [s]
  double dt = 0.0;               ///< fixed time step [s]; 0 selects the adaptive (CFL) step
  double dt_max = 1.0e-3;        ///< upper bound of the adaptive step [s]
  double cfl = 0.2;              ///< Courant number: dt <= cfl * l0 / u_max [-]
  /// dt <= pressure_cfl * l0 / sqrt(p_max / rho): the pair forces of the pressure gradient
  /// stiffen with the pressure (0: no such limit) [-]
  double pressure_cfl = 0.5;
  double output_interval = 0.05; ///< time between particle (VTU) frames [s]
  double probe_interval = 0.01;  ///< time between probe samples [s]
  /// Gravity grows from 0 to its value over this time, g (1 - cos(pi t / T)) / 2 (0: from the
  /// start) [s]
  double gravity_ramp = 0.0;
  double settle = 0.0;          ///< settling of the initial lattice before t = 0 [s]
  double settle_damping = 0.0;  ///< its velocity damping time (0: velocity zeroed each step) [s]
  /// Simulated time between checkpoints (OUTDIR/checkpoint.bin, for `hywave run --restart`);
  /// 0: only at t = 0, when the run is stopped and when it ends [s]
  double checkpoint_interval = 1.0;
};

/// A block of fluid: a closed polygon filled with particles on the lattice.
struct FluidBlock {
  std::string shape = "rectangle";  ///< "rectangle" or "polygon" (as written in the case)
  std::vector<Vec2> polygon;        ///< vertices [m]; a rectangle is stored as its 4 corners
  Vec2 velocity{0.0, 0.0};          ///< initial velocity [m/s]
  int line = 0;                     ///< line of the block in the case file, for messages
};

/// A wall: a polyline on the solid's surface; wall and dummy layers are generated on its solid side.
struct WallSpec {
  std::vector<Vec2> points;          ///< polyline vertices [m]
  bool closed = false;               ///< join the last point back to the first
  std::string solid_side = "auto";   ///< "left", "right" (walking along the polyline) or "auto"
  int layers = 0;                    ///< particle layers incl. the wall layer; 0: enough for re
  int line = 0;                      ///< line of the wall in the case file, for messages
};

struct ProbeSpec {
  std::string name;   ///< column name in probes.csv
  std::string kind;   ///< "pressure" (at x,z), "elevation" (at x), "front" (surge front x)
  double x = 0.0;     ///< [m]
  double z = 0.0;     ///< [m] (pressure probes only)
};

/// A 2D wave channel: vertical end walls at x = 0 and x = length, flat bottom at z = -depth,
/// calm water level z = 0 (seed paper, Fig. 4). Replaces geometry.fluid and geometry.walls.
struct ChannelSpec {
  bool enabled = false;
  double length = 0.0;       ///< Lx [m]
  double depth = 0.0;        ///< h: bottom at z = -h [m]
  double wall_height = 0.2;  ///< end walls rise to this z above the calm level [m]
  /// Initial standing wave (sloshing): free surface z = a cos(m pi x / Lx) at t = 0, water at
  /// rest. A linear standing-wave mode of the closed tank, so its period checks the dispersion.
  double standing_amplitude = 0.0;  ///< a [m]
  int standing_mode = 1;            ///< m, number of half wavelengths in the tank
};

/// The MPS/BEM interface of a hybrid run (seed paper, Fig. 3 and eq. 4).
struct InterfaceSpec {
  double depth = 0.15;  ///< d: the interface lies at z = -d [m]
  /// Filter applied to the Bernoulli rate -P/rho - g z after interpolation to the BEM nodes:
  /// "binomial" (discrete Gaussian, removes the node-to-node wave), "running_average" (the
  /// paper's), "savitzky_golay" (quadratic) or "none".
  std::string smoothing = "binomial";
  int smoothing_width = 15;  ///< nodes in the filter window (odd) [-]
  /// "implicit": the interface velocity at t + dt is solved together with the pressure
  /// (coupling/interface.hpp); "explicit": from the previous step's pressure, as in the paper.
  std::string coupling = "implicit";
  /// Time constant of the row's relaxation towards z = -d (0: none) [s].
  double relaxation_time = 2.0;
  /// Where the relaxation acts: "ends" (within relaxation_length of the lower region's ends, the
  /// left one measured from the wave maker's far edge,
  /// tapered), "everywhere", or "slow" (ends, plus elsewhere the offset's running mean).
  std::string relaxation = "slow";
  double relaxation_length = 0.3;  ///< [m]
  /// "conserved": the relaxation's net volume flux along the row is taken out again evenly
  /// along the whole row, so it moves no water into or out of the particle region; "free":
  /// not (the row's mean height may then drift; docs/case-format.md has the measurements: in
  /// the plunger channel `conserved` made the row at the wave-maker wall unstable).
  std::string relaxation_volume = "free";
  /// Velocity the row's dummy particles carry (coupling/interface.hpp): "row", the row's velocity
  /// down the whole column; "potential", the lower region's flow continued to each one's depth.
  std::string dummy_velocity = "potential";
  /// Damp the interface potential's waves shorter than ~10 nodes each step (see interface.hpp).
  bool short_wave_damping = true;
  /// Bernoulli equation that integrates the interface potential: "linear" (seed eq. 4,
  /// dPhi/dt = -P/rho - g z) or "quadratic" (adds -|grad Phi|^2 / 2; see interface.hpp).
  std::string bernoulli = "quadratic";
  /// Kinematic condition that moves the row (coupling/interface.hpp): "linear" (d eta/dt = w, the
  /// seed paper's) or "nonlinear" (d eta/dt = w - u d eta/dx, the row a surface the fluid slides
  /// along; upwind slope).
  std::string kinematics = "nonlinear";
  /// Time constant of the high-pass that keeps steady flow out of the interface (0: off) [s].
  double mean_flow_time = 10.0;
  /// "exponential" (time constant mean_flow_time), "periodic" (mean over one wave-maker period)
  /// or "auto": periodic when the case has a wave maker, exponential otherwise
  std::string mean_flow_filter = "auto";
};

/// Wave maker at the left end of the channel, r(t) rising smoothly from 0 to 1 over ramp_periods:
///  * plunger: a triangular wedge oscillating vertically (seed paper, Fig. 4),
///    z(t) = amplitude r(t) sin(2 pi t / period);
///  * piston / flap: a vertical paddle (the channel's left wall) moving horizontally, displacement
///    at the calm level X(t) = (stroke/2) r(t) sin(2 pi t / period); the flap turns about a hinge
///    at depth hinge_depth (wavemakers/paddle.hpp). Full depth: in a hybrid run the paddle's part
///    below the interface is the lower region's left-wall velocity.
struct WaveMakerSpec {
  bool enabled = false;
  std::string type = "plunger";  ///< "plunger", "piston" or "flap"
  double period = 1.0;        ///< T [s]
  double amplitude = 0.025;   ///< plunger: A [m]
  double ramp_periods = 2.0;  ///< length of the cosine ramp r(t) [periods]
  double draft = 0.1;         ///< plunger: depth of the wedge's apex below the calm level [m]
  double width = 0.2;         ///< plunger: horizontal width of the wedge at its top face [m]
  double top = 0.1;           ///< plunger: z of the wedge's top face at rest [m]
  /// piston / flap: S, the paddle's stroke (peak to peak) at the calm level [m]; given, or
  /// resolved by the loader from `height` with the Biesel transfer function
  double stroke = 0.0;
  /// piston / flap: target wave height H the stroke was resolved from (0: stroke given) [m]
  double height = 0.0;
  /// flap: depth l of the hinge below the calm level [m] (resolved: the channel depth when absent)
  double hinge_depth = 0.0;
  /// piston: add Madsen's (1971) second-order motion B r(t)^2 sin(4 pi t / period), which keeps
  /// the paddle from radiating a free second harmonic (wavemakers/second_order.hpp)
  bool second_order = false;
  /// piston with second_order: B [m] (resolved by the loader from the stroke, period and depth)
  double second_order_amplitude = 0.0;
};

/// Wave-absorbing zone at the far (right) end of the channel, x0 = length - absorber.length to
/// the wall: a sponge layer du/dt = -c(x) u on the fluid particles (and on the interface
/// potential in a hybrid run), c(x) = strength ((x - x0) / length)^2 (wavemakers/absorber.hpp).
struct AbsorberSpec {
  bool enabled = false;
  double length = 0.0;    ///< L [m] (resolved: 1.5 wavelengths of the wave maker's period)
  double strength = 0.0;  ///< c at the wall [1/s] (resolved: 2 omega of the wave maker)
};

/// How one degree of freedom of a rigid body moves: "free" (integrated from the loads), "fixed"
/// (held at its initial value) or "forced": q(t) = q0 + amplitude r(t) sin(2 pi t / period +
/// phase), r the cosine ramp of the plunger over ramp_periods.
struct DofMotion {
  std::string mode = "free";
  double amplitude = 0.0;     ///< forced: [m] (sway, heave) or [rad] (roll)
  double period = 1.0;        ///< forced [s]
  double phase = 0.0;         ///< forced [rad]
  double ramp_periods = 1.0;  ///< forced: length of the cosine ramp [periods]
};

/// A linear horizontal mooring spring between a point on the body and a fixed anchor, as the
/// seed paper's carriage and slider: horizontal force on the body
///   f = pretension s - stiffness (x_a - x_a,rest) - damping u_a,
/// s = sign(anchor.x - x_a,rest) (the pretension pulls towards the anchor), x_a and u_a the
/// attachment point's x and horizontal velocity; per unit width.
struct MooringSpec {
  Vec2 attachment{0.0, 0.0};  ///< point on the body in its rest position (before initial_offset) [m]
  Vec2 anchor{0.0, 0.0};      ///< fixed end [m]
  double stiffness = 0.0;     ///< [N/m per m of width]
  double pretension = 0.0;    ///< force at the rest position [N/m]
  double damping = 0.0;       ///< linear damper [N s/m per m]
};

/// A rigid floating (or fixed, or forced) body: a closed hull polygon made of wall particles and
/// their dummy layers that move rigidly (bodies/rigid_body.hpp).
struct BodySpec {
  std::string name;
  std::vector<Vec2> hull;       ///< closed polygon in the rest position [m]
  double density = 0.0;         ///< uniform body: mass, centre of gravity, inertia from it [kg/m^3]
  double mass = 0.0;            ///< per unit width [kg/m] (given, or density x area)
  Vec2 center_of_gravity{0.0, 0.0};  ///< in the rest position [m] (given, or the centroid)
  double inertia = 0.0;         ///< about the centre of gravity, per unit width [kg m^2/m]
  DofMotion sway, heave, roll;  ///< x, z, and the rotation (counterclockwise, x right, z up)
  Vec2 initial_offset{0.0, 0.0};  ///< displacement of the body at t = 0 from the rest position [m]
  double initial_angle = 0.0;     ///< rotation about the centre of gravity at t = 0 [rad]
  std::vector<MooringSpec> moorings;
  int layers = 0;               ///< particle layers inside the hull; 0: enough for re
  /// Steps between recomputations of the discrete added mass that stabilises the coupling
  /// (bodies/rigid_body.hpp) [-]
  int added_mass_interval = 50;
  int line = 0;                 ///< line in the case file, for messages
};

/// A row of elevation probes every `step` from `from` to `to`, named eta_<x in mm>.
struct GaugeArraySpec {
  bool enabled = false;
  double from = 0.0, to = 0.0, step = 0.1;  ///< [m]
};

struct LimitParameters {
  double max_lost_fraction = 0.01;  ///< share of fluid particles that may leave before failing [-]
  /// Domain outside which a particle counts as lost [m]; empty (x_min >= x_max) selects the
  /// bounding box of walls and fluid, extended upward by its own height.
  double x_min = 0.0, x_max = 0.0, z_min = 0.0, z_max = 0.0;
};

/// What each particle frame holds and how it is stored (io/vtu_writer.hpp).
struct OutputSpec {
  /// Point-data arrays of each VTU frame, names from io::vtu_field_names(); positions, cells
  /// and the frame's time are always written.
  std::vector<std::string> fields = {"velocity",     "pressure", "kind", "number_density",
                                     "free_surface", "id",       "group"};
  std::string compression = "zlib";  ///< "zlib" (vtkZLibDataCompressor) or "none"
};

struct Case {
  std::string source_file;  ///< path the case was loaded from
  std::string name;         ///< case name, used in output headers
  std::string description;
  double spacing = 0.0;     ///< l0: particle spacing of the initial square lattice [m]
  double gravity = 9.81;    ///< g: acceleration of gravity, acting in -z [m/s^2]
  FluidProperties fluid;
  MpsParameters mps;
  PressureParameters pressure;
  TimeParameters time;
  std::vector<FluidBlock> fluid_blocks;
  std::vector<WallSpec> walls;
  ChannelSpec channel;
  bool hybrid = false;  ///< MPS above z = -interface.depth, BEM below (needs a channel)
  InterfaceSpec interface;
  WaveMakerSpec wavemaker;
  AbsorberSpec absorber;
  std::vector<BodySpec> bodies;
  std::vector<ProbeSpec> probes;
  GaugeArraySpec gauges;
  LimitParameters limits;
  OutputSpec output;
  int threads = 0;          ///< OpenMP threads; 0: the machine's default
};

}  // namespace hywave
