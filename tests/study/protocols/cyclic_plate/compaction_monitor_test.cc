// When the surcharge's compaction ends: at a porosity, at refusal, and not while it is landing.
#include "study/protocols/cyclic_plate/compaction_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interlock::cyclic {
namespace {

constexpr double kStep = 0.01;  // the preparation reads the porosity every 10 ms

CompactionRule Refusal() {
  CompactionRule rule;
  rule.refusal_change = 5e-4;
  rule.refusal_window = 0.05;
  return rule;
}

TEST(CompactionMonitor, StopsAtThePorosity) {
  CompactionRule rule;
  rule.stop_porosity = 0.38;
  CompactionMonitor m(rule);
  EXPECT_EQ(m.Add(0.01, 0.39, true), CompactionState::kCompacting);
  EXPECT_EQ(m.Add(0.02, 0.3801, true), CompactionState::kCompacting);
  EXPECT_EQ(m.Add(0.03, 0.38, true), CompactionState::kReached);
}

TEST(CompactionMonitor, WithoutRefusalAFlatCurveGoesOn) {
  CompactionRule rule;
  rule.stop_porosity = 0.30;
  CompactionMonitor m(rule);
  for (int k = 1; k <= 100; ++k) {
    ASSERT_EQ(m.Add(k * kStep, 0.38, true), CompactionState::kCompacting) << k;
  }
}

TEST(CompactionMonitor, RefusalWhenThePorosityStopsFalling) {
  // An exponential approach to 0.38 (as the BM70 layer's under 10 kPa): 0.39 − 0.01·(1 − e^(−t/τ)).
  CompactionMonitor m(Refusal());
  const double tau = 0.03;
  int refused_at = 0;
  for (int k = 1; k <= 200 && refused_at == 0; ++k) {
    const double t = k * kStep;
    const double porosity = 0.38 + 0.01 * std::exp(-t / tau);
    if (m.Add(t, porosity, true) == CompactionState::kRefused) refused_at = k;
  }
  // The porosity falls by 0.01·e^(−t/τ)·(e^(w/τ) − 1) over the window w = 0.05 s ending at t:
  // below 5e-4 from t = τ·ln(0.01·(e^(w/τ) − 1) / 5e-4) = 0.134 s; refusal is the first reading
  // after it.
  const double onset = tau * std::log(0.01 * (std::exp(0.05 / tau) - 1.0) / 5e-4);
  EXPECT_EQ(refused_at, static_cast<int>(std::ceil(onset / kStep)));
}

TEST(CompactionMonitor, NoRefusalBeforeAWholeWindow) {
  // A flat curve is refusal only once a whole window of resting readings lies behind it.
  CompactionMonitor m(Refusal());
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(m.Add(k * kStep, 0.38, true), CompactionState::kCompacting) << k;
  }
  EXPECT_EQ(m.Add(6 * kStep, 0.38, true), CompactionState::kRefused);
}

TEST(CompactionMonitor, TheLandingDoesNotCount) {
  // While the surcharge falls (not resting) the porosity does not change; that is not refusal,
  // and the window starts only once it rests.
  CompactionMonitor m(Refusal());
  for (int k = 1; k <= 10; ++k) {
    ASSERT_EQ(m.Add(k * kStep, 0.39, false), CompactionState::kCompacting) << k;
  }
  for (int k = 11; k <= 15; ++k) {
    ASSERT_EQ(m.Add(k * kStep, 0.39, true), CompactionState::kCompacting) << k;
  }
  // A bounce (not resting) starts the window again.
  EXPECT_EQ(m.Add(0.16, 0.39, false), CompactionState::kCompacting);
  for (int k = 17; k <= 21; ++k) {
    ASSERT_EQ(m.Add(k * kStep, 0.39, true), CompactionState::kCompacting) << k;
  }
  EXPECT_EQ(m.Add(0.22, 0.39, true), CompactionState::kRefused);
}

TEST(CompactionMonitor, ThePorosityWinsOverRefusal) {
  CompactionRule rule = Refusal();
  rule.stop_porosity = 0.385;
  CompactionMonitor m(rule);
  EXPECT_EQ(m.Add(0.01, 0.384, false), CompactionState::kReached);
}

}  // namespace
}  // namespace interlock::cyclic
