// Wave-absorbing zone (numerical beach, "sponge layer") at the far end of the channel.
//
// In the zone x0 <= x <= x1 (x1 the right wall, x0 = x1 - L) the fluid's velocity is damped,
//     du/dt = ... - c(x) u,   c(x) = c_max ((x - x0) / L)^2,
// the absorbing layer of Israeli & Orszag (1981, J. Comput. Phys. 41, 115-135, eq. 2.3 with a
// quadratic profile; their sec. 3 shows that a smooth ramp keeps the layer's own reflection
// small) as used for the "numerical beach" of Clement (1996, J. Comput. Phys. 126, 139-151,
// sec. 2). Integrated exactly over a step: u <- u exp(-c(x) dt), unconditionally stable. In a
// hybrid run the interface potential is damped the same way, dPhi/dt = ... - c(x) Phi, so the
// lower region's flow dies out in the zone too and waves are absorbed through the whole depth.
//
// A wave whose energy travels at c_g loses (for a zone much longer than the wavelength, half its
// energy being kinetic) amplitude at the rate c(x) / (2 c_g) per unit length, so a round trip
// through the zone leaves exp(-c_max L / (3 c_g)) of it; the defaults (L = 1.5 wavelengths,
// c_max = 2 omega) give well under 1 % from that estimate, the rest being what the ramp reflects.
#pragma once
#include <span>

#include "hywave/io/case.hpp"
#include "hywave/particles/particle_set.hpp"

namespace hywave::wavemakers {

class Absorber {
 public:
  /// Zone of length `length` [m] ending at x_end [m], maximum strength `strength` [1/s].
  Absorber(double x_end, double length, double strength);
  /// The zone of a case (c.absorber.enabled; its right end is the channel's right wall).
  explicit Absorber(const Case& c);

  double start() const { return x0_; }  ///< x0 [m]
  /// c(x) [1/s]: 0 before the zone, strength ((x - x0)/L)^2 in it, strength beyond its end.
  double coefficient(double x) const;
  /// The fluid particles' velocity damped over a step of dt [s].
  void damp(ParticleSet& s, double dt) const;
  /// Values v at positions x (e.g. the interface potential at the BEM nodes) damped over dt.
  void damp(std::span<const double> x, std::span<double> v, double dt) const;

 private:
  double x0_, length_, strength_;
};

}  // namespace hywave::wavemakers
