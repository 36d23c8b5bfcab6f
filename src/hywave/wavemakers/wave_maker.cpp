#include "hywave/wavemakers/wave_maker.hpp"

#include "hywave/wavemakers/paddle.hpp"
#include "hywave/wavemakers/plunger.hpp"

namespace hywave::wavemakers {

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
