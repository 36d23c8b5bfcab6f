#include "hywave/wavemakers/linear_theory.hpp"

#include <cmath>
#include <numbers>

namespace hywave::wavemakers {

double wavenumber(double omega, double depth, double gravity) {
  double k = omega * omega / gravity;  // deep water
  if (depth * k < 1e-3) k = omega / std::sqrt(gravity * depth);  // shallow start
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * depth);
    const double f = gravity * k * t - omega * omega;
    const double df = gravity * t + gravity * k * depth * (1.0 - t * t);
    const double next = k - f / df;
    if (std::abs(next - k) <= 1e-15 * k) return next;
    k = next;
  }
  return k;
}

double wavelength(double period, double depth, double gravity) {
  return 2.0 * std::numbers::pi / wavenumber(2.0 * std::numbers::pi / period, depth, gravity);
}

double group_velocity(double period, double depth, double gravity) {
  const double omega = 2.0 * std::numbers::pi / period;
  const double k = wavenumber(omega, depth, gravity);
  const double kh = k * depth;
  return 0.5 * omega / k * (1.0 + 2.0 * kh / std::sinh(2.0 * kh));
}

double piston_height_to_stroke(double kh) {
  return 2.0 * (std::cosh(2.0 * kh) - 1.0) / (std::sinh(2.0 * kh) + 2.0 * kh);
}

double flap_height_to_stroke(double kh, double hinge_fraction) {
  const double kl = kh * hinge_fraction;
  const double s = std::sinh(kh);
  return 4.0 * s * (s - (std::cosh(kh) - std::cosh(kh - kl)) / kl) /
         (std::sinh(2.0 * kh) + 2.0 * kh);
}

double miche_steepness_limit(double kh) { return 0.142 * std::tanh(kh); }

}  // namespace hywave::wavemakers
