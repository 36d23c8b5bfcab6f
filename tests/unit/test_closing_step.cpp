// The time loop's last steps (stepper/runner.hpp, closing_step): the run lands on its end time
// and no step is a sliver.
#include <gtest/gtest.h>

#include <cmath>

#include "hywave/stepper/runner.hpp"

namespace {

struct Schedule {
  double end = 0.0, smallest = 1e300;
  double worst_drop = 0.0;  // largest 1 - h_(n+1) / h_n
  int steps = 0;
};

Schedule march(double t_end, double dt) {
  Schedule s;
  double t = 0.0, last = 0.0;
  const double eps = 1e-9 * std::max(1.0, t_end);  // the runner's tolerance
  while (t < t_end - eps) {
    const double h = hywave::closing_step(dt, t_end - t);
    s.smallest = std::min(s.smallest, h);
    if (s.steps > 0) s.worst_drop = std::max(s.worst_drop, 1.0 - h / last);
    last = h;
    t += h;
    ++s.steps;
  }
  s.end = t;
  return s;
}

TEST(ClosingStep, EndTimeNotAMultipleOfTheStep) {
  // 10 s at dt = 0.99e-3: 10101 steps and 0.01 ms left; the last 20 share 19.81 ms, so no step
  // is more than 5 % shorter than the one before (halving the last two would drop by 49 %).
  const Schedule s = march(10.0, 0.99e-3);
  EXPECT_NEAR(s.end, 10.0, 1e-9);
  EXPECT_GE(s.smallest, 0.95 * 0.99e-3);
  EXPECT_LE(s.worst_drop, 0.05);
  EXPECT_EQ(s.steps, static_cast<int>(std::ceil(10.0 / 0.99e-3)));
}

TEST(ClosingStep, NoStepFallsByMoreThanFivePercentWhateverTheRemainder) {
  // End times from 1.0 s to 1.0 + 20 dt in 97 uneven increments: every remainder modulo dt.
  for (int k = 0; k <= 97; ++k) {
    const double dt = 1.3e-3, t_end = 1.0 + 20.0 * dt * k / 97.0;
    const Schedule s = march(t_end, dt);
    EXPECT_NEAR(s.end, t_end, 1e-9) << "t_end " << t_end;
    EXPECT_LE(s.worst_drop, 0.05 + 1e-12) << "t_end " << t_end;
    EXPECT_EQ(s.steps, static_cast<int>(std::ceil(t_end / dt - 1e-6))) << "t_end " << t_end;
  }
}

TEST(ClosingStep, EndTimeAMultipleOfTheStepTakesEqualSteps) {
  // Rounding leaves a hair more or less than one step at the end: still one step, not two.
  const Schedule s = march(10.0, 1e-3);
  EXPECT_NEAR(s.end, 10.0, 1e-9);
  EXPECT_EQ(s.steps, 10000);
  EXPECT_GT(s.smallest, 0.999e-3);
}

TEST(ClosingStep, Cases) {
  EXPECT_DOUBLE_EQ(hywave::closing_step(1e-3, 5e-3), 1e-3);     // far from the end
  EXPECT_DOUBLE_EQ(hywave::closing_step(1e-3, 1.5e-3), 0.75e-3); // split the rest in two
  EXPECT_DOUBLE_EQ(hywave::closing_step(1e-3, 0.4e-3), 0.4e-3);  // the rest, in one
  EXPECT_DOUBLE_EQ(hywave::closing_step(1e-3, 5.5e-3), 5.5e-3 / 6.0);  // six equal steps
  EXPECT_DOUBLE_EQ(hywave::closing_step(1e-3, 20.5e-3), 1e-3);  // more than 20 steps to go
}

}  // namespace
