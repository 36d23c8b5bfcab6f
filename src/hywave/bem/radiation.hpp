// Frequency-domain linear radiation problem of a 2D floating body section in water of finite
// depth: added mass A_jk(omega), radiation damping B_jk(omega) per unit width in sway (j = 0, x),
// heave (j = 1, z) and roll (j = 2, counter-clockwise about a reference point), the radiated
// far-field wave amplitudes, and the undamped natural periods of heave and roll.
//
// Linear theory (Newman, "Marine Hydrodynamics", 1977, sec. 6.16-6.18; Wehausen & Laitone,
// "Surface Waves", 1960, sec. 13): time factor e^{i omega t}; the body moves in mode k with
// velocity Re[V_k e^{i omega t}] and the potential is Re[V_k phi_k(x, z) e^{i omega t}], with
//   laplace phi_k = 0                                  in the fluid,
//   dphi_k/dn = n_k                                    on the wetted hull at rest,
//   dphi_k/dz = K phi_k,  K = omega^2 / g              on z = 0 (the free surface),
//   dphi_k/dz = 0                                      on z = -h,
//   dphi_k/dx = -/+ i k0 phi_k                          as x -> +/- infinity (outgoing waves),
// n = unit normal pointing OUT of the body INTO the fluid, (n_0, n_1, n_2) = (n_x, n_z,
// (x - xr) n_z - (z - zr) n_x), k0 tanh(k0 h) = K.
//
// Truncation: on each side the free surface runs from the waterline over a near field and a
// one-wavelength measurement window (together truncation_length, default max(3 h, lambda/2) +
// lambda, so the evanescent modes have decayed in the window) and then over an absorbing beach
// of beach_wavelengths (3) wavelengths, where the free-surface condition carries a Rayleigh
// damping, dphi/dz = K (1 - i mu(x) / omega) phi, mu rising as the fourth power of the distance
// into the beach to beach_strength * omega (Phi_tt + mu Phi_t + g Phi_z = 0); the truncation
// vertical behind it has the outgoing condition dphi/dnu = -i k0 phi. The beach is needed because
// the discretized free surface carries a wave whose wavenumber differs from k0 by O((k0 dx)^2):
// the outgoing condition alone, exact for k0, then reflected ~1 % of the wave, and A, B changed
// by ~1 % with the truncation length (measured while this module was written; with the beach
// they change by < 0.02 %, tests/verification/test_radiation.cpp).
//
// Pressure and force: p = -rho dPhi/dt = -rho Re[i omega V_k phi_k e^{i omega t}]; the force
// (moment) the fluid exerts on the body is F_j = int p nu_j ds with nu = -n the normal pointing
// INTO the body. Writing F_j = -(i omega A_jk + B_jk) V_k (the force opposes acceleration and
// velocity) gives
//   A_jk - i B_jk / omega = -rho int_hull phi_k n_j ds,
// i.e. A_jk = -rho Re int phi_k n_j ds and B_jk = rho omega Im int phi_k n_j ds; with these
// signs the heave terms A_11 > 0 and B_11 >= 0 (indices from 0: 0 sway, 1 heave, 2 roll; B is
// the radiated power, Newman sec. 6.18). Units: A_00, A_11 [kg/m], A_22 [kg m], A_02 [kg]
// (per metre of width), B likewise per second.
//
// Far field: the free-surface elevation eta = -(1/g) dPhi/dt|_{z=0} is, far from the body,
//   eta(x, t) = Re[V_k a_k^{+/-} e^{i (omega t -/+ k0 (x - x_c))}]   for x -> +/- infinity,
// x_c the waterline centre. a^{+/-} is obtained by projecting the free-surface phi over the
// measurement window (one wavelength, so that a residual reflected wave drops out) on
// e^{-/+ i k0 (x - x_c)}; its modulus is accurate, its phase only to O(dk x) (numerical
// dispersion dk over the distance x from the body). The energy flux of the radiated waves, the
// sum over both sides of (1/2) rho g |a V|^2 c_g, equals the mean power (1/2) B_kk |V|^2
// (Newman sec. 6.18): a check of the solver.
//
// Method: Rankine-source (direct) BEM on the closed boundary of the truncated fluid domain,
// constant elements with collocation at the element midpoints, with the exact integrals of
// kernels.hpp (G = -(1/2 pi) ln r, normal outward from the fluid domain, c = 1/2 at a midpoint):
//   (1/2) phi_i + sum_j H_ij phi_j = sum_j G_ij q_j,   q = dphi/dnu (nu: outward of the domain),
// with q = -n_k on the hull, K phi (K (1 - i mu / omega) phi in the beach) on the free surface,
// 0 on the bottom and -i k0 phi on the truncations, so phi is the only unknown; one complex dense LU (Eigen PartialPivLU) serves the
// three modes. A Rankine-source BEM with a truncated free surface was chosen over a free-surface
// Green function (John 1950) because it needs only the kernels the project already has, treats
// any finite depth and any hull polygon, and its truncation and mesh errors are measured by the
// tests (tests/verification/test_radiation.cpp). Elements: on each hull edge of size
// body_length / elements_per_body_length (body_length = max(beam, draft)), refined
// geometrically (ratio 1.2) to a quarter of that next to each hull vertex, where the potential
// is singular at corners; on the free surface they grow (growth_ratio) from that quarter size at
// the waterline to wavelength / elements_per_wavelength; the bottom and the truncations use at
// most three times the far free-surface size (and <= h/4, h/8).
//
// omega = +infinity is accepted: the high-frequency limit phi = 0 on z = 0 (K -> infinity),
// with dphi/dn = 0 on truncation verticals 3 h from the waterline and no beach; then B = 0 and
// the wave amplitudes are 0. It is known in closed form for a half-immersed circle in deep
// water: A_11 = rho pi a^2 / 2 (Korotkin, "Added Masses of Ship Structures", 2009, ch. 5,
// floating cylinders).
//
// Natural periods (uncoupled, undamped): T = 2 pi sqrt((M + A_kk(2 pi / T)) / C), solved for T
// by a safeguarded secant iteration; heave C = rho g B_wl, roll C = rho g (I_wp + V (z_B - z_G))
// = rho g V GM with I_wp = B_wl^3 / 12 per unit width (hydrostatics()). The linear damping ratio
// there is zeta = B_kk / (2 omega (M + A_kk)).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <complex>
#include <span>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave::bem {

/// Degree of freedom of the 2D section.
enum class Mode : int {
  Sway = 0,   ///< translation in x
  Heave = 1,  ///< translation in z
  Roll = 2,   ///< rotation about the reference point, counter-clockwise (x right, z up) positive
};

/// Hydrostatics of the hull at rest, per unit width.
struct WettedSection {
  /// Wetted hull from the right waterline point to the left one, along the submerged part of
  /// the polygon (the fluid domain's boundary order) [m]. First and last points lie on z = 0.
  std::vector<Vec2> contour;
  double x_left = 0.0;    ///< left waterline point [m]
  double x_right = 0.0;   ///< right waterline point [m]
  double beam = 0.0;      ///< waterline beam B_wl = x_right - x_left [m]
  double draft = 0.0;     ///< -min z of the wetted hull [m]
  double area = 0.0;      ///< submerged area V [m^2 per m]
  Vec2 centroid;          ///< centre of buoyancy (x_B, z_B) [m]
  double waterplane_inertia = 0.0;  ///< I_wp = B_wl^3 / 12 about the waterline centre [m^3]
  double x_centre() const { return 0.5 * (x_left + x_right); }  ///< waterline centre [m]
};

/// Cuts the closed hull polygon (vertices in either orientation, the first vertex may be
/// repeated at the end) at z = 0. Throws std::invalid_argument when it has fewer than three
/// distinct vertices, no area, crosses itself, or does not cross z = 0 exactly twice (one
/// wetted arc, one waterline on each side).
WettedSection hydrostatics(std::span<const Vec2> hull);

/// Numerical and physical settings of the radiation solver.
struct RadiationOptions {
  double gravity = 9.81;                  ///< g [m/s^2]
  double density = 1000.0;                ///< rho [kg/m^3]
  double elements_per_wavelength = 40.0;  ///< free-surface elements per wavelength far away
  double elements_per_body_length = 80.0; ///< hull elements per max(beam, draft)
  /// Distance from each waterline point to the start of the absorbing beach [m]; the last
  /// wavelength before it is where the far-field amplitude is measured. 0 = automatic,
  /// max(3 h, wavelength / 2) + wavelength (at omega = infinity: 3 h, no beach).
  double truncation_length = 0.0;
  double beach_wavelengths = 3.0;  ///< length of the absorbing beach [wavelengths]
  double beach_strength = 2.5;     ///< Rayleigh damping at the beach end, mu_max / omega [-]
  double growth_ratio = 1.1;  ///< ratio of neighbouring free-surface element lengths (>= 1)
};

/// Solution at one frequency. Index order j, k = (sway, heave, roll).
struct RadiationResult {
  double omega = 0.0;       ///< angular frequency [rad/s] (may be +infinity)
  double wavenumber = 0.0;  ///< k0, real root of omega^2 = g k tanh(k h) [1/m]
  double wavelength = 0.0;  ///< 2 pi / k0 [m]
  double group_velocity = 0.0;  ///< c_g in depth h [m/s]
  Eigen::Matrix3d added_mass;   ///< A_jk [kg/m, kg, kg m] (per unit width)
  Eigen::Matrix3d damping;      ///< B_jk [kg/(m s), kg/s, kg m/s] (per unit width)
  /// Complex far-field wave amplitude per unit velocity of mode k on the right (x -> +inf) and
  /// left side, referred to the waterline centre (see the header comment) [s] (roll: [m s]).
  std::array<std::complex<double>, 3> wave_right{}, wave_left{};
  int n_elements = 0;       ///< boundary elements used
  double x_truncation_left = 0.0, x_truncation_right = 0.0;  ///< truncation verticals [m]
};

/// Linear radiation solver for one hull section in depth h.
class RadiationSolver {
 public:
  /// hull: closed polygon at rest [m] (z = 0 is the calm water level); depth h [m];
  /// reference: roll axis (xr, zr) [m]. Throws std::invalid_argument on bad geometry (see
  /// hydrostatics()), on depth <= draft, or on bad options.
  RadiationSolver(std::span<const Vec2> hull, double depth, Vec2 reference,
                  RadiationOptions options = {});

  /// Solves the three radiation problems at angular frequency omega [rad/s] (> 0, or +infinity
  /// for the high-frequency limit). Throws std::invalid_argument for omega <= 0 or NaN.
  RadiationResult solve(double omega) const;

  const WettedSection& section() const { return section_; }
  double depth() const { return depth_; }
  Vec2 reference() const { return reference_; }
  const RadiationOptions& options() const { return options_; }

 private:
  WettedSection section_;
  double depth_;
  Vec2 reference_;
  RadiationOptions options_;
};

/// Undamped natural period of one mode and the radiation damping there.
struct NaturalPeriod {
  double period = 0.0;         ///< T [s], T = 2 pi sqrt((M + A(2 pi/T)) / C)
  double omega = 0.0;          ///< 2 pi / T [rad/s]
  double added_mass = 0.0;     ///< A_kk(omega) [kg/m] (roll: [kg m])
  double damping = 0.0;        ///< B_kk(omega) [kg/(m s)] (roll: [kg m/s])
  double damping_ratio = 0.0;  ///< zeta = B / (2 omega (M + A)) [-]
  int iterations = 0;          ///< radiation solves used
};

/// Natural period of mode (heave or roll; sway has no restoring) for body mass or inertia M
/// [kg/m or kg m] about the solver's reference point and restoring C [N/m per m or N m per m].
/// Converges to |T - 2 pi sqrt((M + A)/C)| <= tolerance * T. Throws std::invalid_argument on
/// M <= 0, C <= 0 or Mode::Sway, std::runtime_error when it does not converge.
NaturalPeriod natural_period(const RadiationSolver& solver, Mode mode, double inertia,
                             double restoring, double tolerance = 1e-9);

/// Hydrostatic restoring per unit width [N/m per m] in heave: rho g B_wl.
double heave_restoring(const WettedSection& s, double density, double gravity = 9.81);
/// Roll restoring per unit width [N m per m]: rho g (I_wp + V (z_B - z_G)) = rho g V GM.
double roll_restoring(const WettedSection& s, double z_cog, double density,
                      double gravity = 9.81);

}  // namespace hywave::bem
