// Linear (Airy) wave theory used to set up wave makers and absorbers, and the first-order
// wave-maker transfer functions of Biesel & Suquet (1951).
//
// Dispersion: omega^2 = g k tanh(k h) (e.g. Dean & Dalrymple, "Water Wave Mechanics for Engineers
// and Scientists", 1991, sec. 3.4), solved for k by Newton's method from the deep-water value.
//
// Transfer functions (Dean & Dalrymple 1991, sec. 6.2 "plane wavemaker theory"; Biesel & Suquet
// 1951): a paddle at x = 0 with horizontal displacement X(z, t) = (S/2) f(z) sin(omega t) on
// -h <= z <= 0 radiates the progressive wave of height
//     H/S = 4 k sinh(kh) int_{-h}^{0} f(z) cosh k(h + z) dz / (sinh 2kh + 2kh)        (1)
// (the progressive mode's amplitude from the orthogonality of cosh k(h + z) on [-h, 0], whose
// norm is (sinh 2kh + 2kh) / (4k), with a = (omega / g) A cosh kh and omega^2 / g = k tanh kh).
//  * piston, f = 1:  H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)                       (2)
//  * flap hinged at depth l below the calm level (l <= h), f = (z + l)/l above the hinge, 0 below:
//      H/S = 4 sinh(kh) [sinh kh - (cosh kh - cosh k(h - l)) / (k l)] / (sinh 2kh + 2kh)   (3)
//    which for a hinge at the bottom (l = h) is D&D's
//      H/S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh).
// Shallow-water limits (kh -> 0): piston H/S -> kh, bottom-hinged flap H/S -> kh/2.
//
// Breaking limit of Miche (1944): H/L <= 0.142 tanh(kh).
#pragma once

namespace hywave::wavemakers {

/// Linear wavenumber k [1/m] for angular frequency omega [rad/s] in depth h [m], gravity g [m/s^2].
double wavenumber(double omega, double depth, double gravity);

/// Linear wavelength [m] of period T [s] in depth h [m].
double wavelength(double period, double depth, double gravity);

/// Group velocity [m/s] of period T [s] in depth h [m] (linear theory).
double group_velocity(double period, double depth, double gravity);

/// H/S of a piston wave maker, eq. (2) above; kh > 0 [-].
double piston_height_to_stroke(double kh);

/// H/S of a flap hinged at depth l = hinge_fraction * h below the calm level, eq. (3) above;
/// kh > 0, 0 < hinge_fraction <= 1 [-].
double flap_height_to_stroke(double kh, double hinge_fraction = 1.0);

/// Miche's breaking steepness limit H_max / L = 0.142 tanh(kh) [-].
double miche_steepness_limit(double kh);

}  // namespace hywave::wavemakers
