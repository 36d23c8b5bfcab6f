// Vertical motion of the triangular plunger wave maker (seed paper, Fig. 4):
// z(t) = A r(t) sin(2 pi t / T), with the cosine ramp r(t) = (1 - cos(pi t / t_r)) / 2 for
// t < t_r = ramp_periods T and r = 1 after, so that position, velocity and acceleration start
// from zero without a jump in velocity.
#pragma once
#include "hywave/io/case.hpp"

namespace hywave::wavemakers {

class PlungerMotion {
 public:
  explicit PlungerMotion(const WaveMakerSpec& spec);
  double ramp(double t) const;          ///< r(t) [-]
  double displacement(double t) const;  ///< z(t) relative to the rest position [m]
  double velocity(double t) const;      ///< dz/dt [m/s]

 private:
  double amplitude_, omega_, ramp_time_;
};

}  // namespace hywave::wavemakers
