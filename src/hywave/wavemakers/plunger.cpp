#include "hywave/wavemakers/plunger.hpp"

#include <cmath>
#include <numbers>

namespace hywave::wavemakers {

PlungerMotion::PlungerMotion(const WaveMakerSpec& spec)
    : amplitude_(spec.amplitude),
      omega_(2.0 * std::numbers::pi / spec.period),
      ramp_time_(spec.ramp_periods * spec.period) {}

double PlungerMotion::ramp(double t) const {
  if (t <= 0.0) return 0.0;
  if (t >= ramp_time_) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t / ramp_time_));
}

double PlungerMotion::displacement(double t) const {
  return amplitude_ * ramp(t) * std::sin(omega_ * t);
}

double PlungerMotion::velocity(double t) const {
  double dr = 0.0;
  if (t > 0.0 && t < ramp_time_)
    dr = 0.5 * std::numbers::pi / ramp_time_ * std::sin(std::numbers::pi * t / ramp_time_);
  return amplitude_ * (dr * std::sin(omega_ * t) + ramp(t) * omega_ * std::cos(omega_ * t));
}

}  // namespace hywave::wavemakers
