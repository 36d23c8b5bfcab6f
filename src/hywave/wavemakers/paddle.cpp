#include "hywave/wavemakers/paddle.hpp"

#include <cmath>
#include <numbers>

#include "hywave/wavemakers/plunger.hpp"

namespace hywave::wavemakers {

PaddleMotion::PaddleMotion(const WaveMakerSpec& spec)
    : flap_(spec.type == "flap"),
      half_stroke_(0.5 * spec.stroke),
      omega_(2.0 * std::numbers::pi / spec.period),
      ramp_time_(spec.ramp_periods * spec.period),
      hinge_depth_(spec.hinge_depth) {}

double PaddleMotion::ramp(double t) const {
  if (t <= 0.0) return 0.0;
  if (t >= ramp_time_) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t / ramp_time_));
}

double PaddleMotion::displacement(double t) const {
  return half_stroke_ * ramp(t) * std::sin(omega_ * t);
}

double PaddleMotion::velocity(double t) const {
  double dr = 0.0;
  if (t > 0.0 && t < ramp_time_)
    dr = 0.5 * std::numbers::pi / ramp_time_ * std::sin(std::numbers::pi * t / ramp_time_);
  return half_stroke_ * (dr * std::sin(omega_ * t) + ramp(t) * omega_ * std::cos(omega_ * t));
}

double PaddleMotion::shape(double z) const {
  if (!flap_) return 1.0;
  return z > -hinge_depth_ ? (z + hinge_depth_) / hinge_depth_ : 0.0;
}

Vec2 PaddleMotion::step_velocity(Vec2 p, double t, double dt) const {
  if (!flap_) return {(displacement(t + dt) - displacement(t)) / dt, 0.0};
  // Rigid rotation about the hinge by the change of theta = atan(X / l) (clockwise for X > 0);
  // composing exact rotations keeps the flap straight and its particles' spacing over any run.
  const double dtheta = std::atan2(displacement(t + dt), hinge_depth_) -
                        std::atan2(displacement(t), hinge_depth_);
  const Vec2 hinge{0.0, -hinge_depth_};
  const Vec2 d = p - hinge;
  const double c = std::cos(dtheta), s = std::sin(dtheta);
  const Vec2 turned{c * d.x + s * d.z, -s * d.x + c * d.z};
  return (turned - d) / dt;
}

namespace {
class PlungerWaveMaker final : public WaveMaker {
 public:
  explicit PlungerWaveMaker(const WaveMakerSpec& spec) : motion_(spec) {}
  Vec2 step_velocity(Vec2, double t, double dt) const override {
    return {0.0, (motion_.displacement(t + dt) - motion_.displacement(t)) / dt};
  }

 private:
  PlungerMotion motion_;
};
}  // namespace

std::unique_ptr<WaveMaker> make_wave_maker(const WaveMakerSpec& spec) {
  if (spec.type == "plunger") return std::make_unique<PlungerWaveMaker>(spec);
  return std::make_unique<PaddleMotion>(spec);
}

}  // namespace hywave::wavemakers
