#include "hywave/wavemakers/plunger.hpp"

#include <numbers>

namespace hywave::wavemakers {

PlungerMotion::PlungerMotion(const WaveMakerSpec& spec)
    : law_{.amplitude = spec.amplitude,
           .omega = 2.0 * std::numbers::pi / spec.period,
           .ramp_time = spec.ramp_periods * spec.period} {}

}  // namespace hywave::wavemakers
