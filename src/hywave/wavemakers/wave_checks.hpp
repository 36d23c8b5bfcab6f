// What `hywave check` warns about a case's regular waves: steeper than the breaking limit of
// Miche (1944), H/L > 0.142 tanh(kh) (linear_theory.hpp), or too coarse a particle lattice for
// the wave: fewer than kMinParticlesPerHeight spacings per wave height or
// kMinParticlesPerWavelength per linear wavelength.
#pragma once
#include <string>
#include <vector>

#include "hywave/io/case.hpp"

namespace hywave::wavemakers {

constexpr double kMinParticlesPerHeight = 10.0;
constexpr double kMinParticlesPerWavelength = 50.0;

/// The wave a case's wave maker makes by linear theory: period, linear wavelength and kh, and the
/// height (piston, flap: the target or the Biesel height of the stroke; plunger: 0, unknown).
struct DesignWave {
  double period = 0.0;      ///< [s]
  double wavelength = 0.0;  ///< [m]
  double kh = 0.0;          ///< [-]
  double height = 0.0;      ///< [m]; 0 when linear theory does not give it (plunger)
};
DesignWave design_wave(const Case& c);

/// One sentence per problem found (no "# warning:" prefix); empty without a wave maker.
std::vector<std::string> wave_warnings(const Case& c);

}  // namespace hywave::wavemakers
