// Vertical motion of the triangular plunger wave maker (seed paper, Fig. 4):
// z(t) = A r(t) sin(2 pi t / T), r the cosine ramp over t_r = ramp_periods T (ramped_sine.hpp).
#pragma once
#include "hywave/io/case.hpp"
#include "hywave/wavemakers/ramped_sine.hpp"

namespace hywave::wavemakers {

class PlungerMotion {
 public:
  explicit PlungerMotion(const WaveMakerSpec& spec);
  double ramp(double t) const { return law_.ramp(t); }          ///< r(t) [-]
  double displacement(double t) const { return law_.value(t); }  ///< z(t) from rest [m]
  double velocity(double t) const { return law_.rate(t); }       ///< dz/dt [m/s]

 private:
  RampedSine law_;
};

}  // namespace hywave::wavemakers
