#include "hywave/wavemakers/wave_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "hywave/wavemakers/linear_theory.hpp"

namespace hywave::wavemakers {

DesignWave design_wave(const Case& c) {
  DesignWave w;
  const WaveMakerSpec& m = c.wavemaker;
  w.period = m.period;
  const double h = c.channel.depth;
  const double k = wavenumber(2.0 * std::numbers::pi / m.period, h, c.gravity);
  w.wavelength = 2.0 * std::numbers::pi / k;
  w.kh = k * h;
  if (m.type == "piston") w.height = m.stroke * piston_height_to_stroke(w.kh);
  if (m.type == "flap") w.height = m.stroke * flap_height_to_stroke(w.kh, m.hinge_depth / h);
  return w;
}

std::vector<std::string> wave_warnings(const Case& c) {
  std::vector<std::string> out;
  if (!c.wavemaker.enabled || !c.channel.enabled) return out;
  const DesignWave w = design_wave(c);
  const double l0 = c.spacing;
  if (w.height > 0.0) {
    const double limit = miche_steepness_limit(w.kh);
    if (w.height / w.wavelength > limit)
      out.push_back(fmt::format(
          "the wave is steeper than the breaking limit of Miche: H/L = {:.4g} (H = {:.4g} m, "
          "L = {:.4g} m) > 0.142 tanh(kh) = {:.4g} (kh = {:.3g}); it will break",
          w.height / w.wavelength, w.height, w.wavelength, limit, w.kh));
    if (w.height / l0 < kMinParticlesPerHeight)
      out.push_back(fmt::format(
          "coarse resolution for the wave height: {:.3g} particles per H = {:.4g} m (spacing "
          "{:.4g} m; at least {:.0f} are advised)",
          w.height / l0, w.height, l0, kMinParticlesPerHeight));
  }
  if (w.wavelength / l0 < kMinParticlesPerWavelength)
    out.push_back(fmt::format(
        "coarse resolution for the wavelength: {:.3g} particles per L = {:.4g} m (spacing "
        "{:.4g} m; at least {:.0f} are advised)",
        w.wavelength / l0, w.wavelength, l0, kMinParticlesPerWavelength));
  return out;
}

}  // namespace hywave::wavemakers
