// The wave makers behind one small interface (case key wavemaker.type): the stepper moves the
// wave maker's particles (group geometry::kWaveMakerGroup) with step_velocity and, in a hybrid
// run, gives the lower region's left wall the paddle's face velocity (coupling/interface.hpp).
//  * plunger: the triangular wedge of the seed paper, vertical motion (plunger.hpp);
//  * piston, flap: a vertical paddle at x = 0 moving horizontally (paddle.hpp).
#pragma once
#include <memory>

#include "hywave/geometry/vec2.hpp"
#include "hywave/io/case.hpp"

namespace hywave::wavemakers {

class WaveMaker {
 public:
  virtual ~WaveMaker() = default;
  /// The velocity that carries the wave maker's particle at p [m] (its position at t [s]) to its
  /// position at t + dt: p + v dt [m/s].
  virtual Vec2 step_velocity(Vec2 p, double t, double dt) const = 0;
  /// True for a paddle whose vertical face at x = 0 reaches into the lower region.
  virtual bool has_face() const { return false; }
  /// Horizontal velocity of the paddle's face at height z [m] and time t [s] in the linear
  /// sense (the face taken at its rest position x = 0) [m/s]; 0 without a face.
  virtual double face_velocity(double /*z*/, double /*t*/) const { return 0.0; }
};

/// The wave maker of a case's wavemaker section (spec.enabled must be true).
std::unique_ptr<WaveMaker> make_wave_maker(const WaveMakerSpec& spec);

}  // namespace hywave::wavemakers
