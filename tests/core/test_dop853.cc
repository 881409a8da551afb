// DOP853 (the polish's integrator): eighth-order convergence and seventh-order dense output on an
// analytic system, error control with and without the leading-components norm, how it stops,
// and what it saves against Dormand–Prince 5(4) at a tight tolerance.

#include "integrate/dop853.h"

#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "ode_test_problems.h"

#include "geodesic/integrator.h"

namespace geodesic {
namespace {

using Eigen::VectorXd;
using internal::IntegrateDop853;

using testing::FixedStep;
using testing::kY0;
using testing::Oscillator;
using testing::OscillatorExact;

TEST(Dop853, FixedStepGlobalErrorIsEighthOrder) {
  const double t_final = 4.0;
  double prev = 0.0;
  for (int steps : {4, 8, 16, 32}) {
    const Dopri5Result r =
        IntegrateDop853(Oscillator, 0.0, kY0, t_final, FixedStep(t_final / steps));
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    EXPECT_EQ(r.steps, steps);
    EXPECT_EQ(r.rhs_evaluations, 1 + 12 * steps);  // FSAL: 12 new stages per step
    const double err = (r.y - OscillatorExact(t_final)).norm();
    if (prev > 0.0) {
      const double order = std::log2(prev / err);
      EXPECT_GT(order, 7.5) << "steps = " << steps << " err = " << err;
      EXPECT_LT(order, 8.8) << "steps = " << steps << " err = " << err;
    }
    prev = err;
  }
}

TEST(Dop853, DenseOutputIsSeventhOrderAndCostsThreeStagesPerStepAskedFor) {
  const double t_final = 4.0;
  double prev = 0.0;
  for (int steps : {4, 8, 16}) {
    double max_err = 0.0;
    int asked = 0;
    const StepObserver observer = [&](const Dopri5Step& step) {
      if (asked++ % 2 == 1) return true;  // every other step only
      for (double x : {0.25, 0.5, 0.75}) {
        const double t = step.t0 + x * (step.t1 - step.t0);
        max_err = std::max(max_err, (step.Interpolate(t) - OscillatorExact(t)).norm());
      }
      EXPECT_LT((step.Interpolate(step.t1) - OscillatorExact(step.t1)).norm(), 1e-4);
      return true;
    };
    const Dopri5Result r =
        IntegrateDop853(Oscillator, 0.0, kY0, t_final, FixedStep(t_final / steps), observer);
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    EXPECT_EQ(r.rhs_evaluations, 1 + 12 * steps + 3 * ((steps + 1) / 2));
    if (prev > 0.0) {
      const double order = std::log2(prev / max_err);
      EXPECT_GT(order, 6.5) << "steps = " << steps << " err = " << max_err;
    }
    prev = max_err;
  }
}

TEST(Dop853, MeetsTightToleranceWithFewerEvaluationsThanDopri5) {
  Dopri5Options o;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const double t_final = 20.0;
  const Dopri5Result high = IntegrateDop853(Oscillator, 0.0, kY0, t_final, o);
  const Dopri5Result low = IntegrateDopri5(Oscillator, 0.0, kY0, t_final, o);
  ASSERT_EQ(high.status, Dopri5Status::kCompleted);
  ASSERT_EQ(low.status, Dopri5Status::kCompleted);
  EXPECT_LT((high.y - OscillatorExact(t_final)).norm(), 1e-9);
  EXPECT_LT(high.rhs_evaluations, low.rhs_evaluations / 2)
      << high.rhs_evaluations << " vs " << low.rhs_evaluations;
}

// The second component oscillates fast and carries nothing the first needs: with only the first
// in the error norm the steps follow the slow one.
TEST(Dop853, ErrorComponentsLimitTheNormToTheLeadingComponents) {
  const OdeRhs f = [](double t, const VectorXd&, VectorXd* ydot) {
    ydot->resize(2);
    (*ydot)[0] = std::cos(t);
    (*ydot)[1] = 1e3 * std::cos(1e3 * t);
    return true;
  };
  Dopri5Options o;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  const VectorXd y0 = VectorXd::Zero(2);
  const Dopri5Result all = IntegrateDop853(f, 0.0, y0, 2.0, o);
  o.error_components = 1;
  const Dopri5Result first = IntegrateDop853(f, 0.0, y0, 2.0, o);
  ASSERT_EQ(all.status, Dopri5Status::kCompleted);
  ASSERT_EQ(first.status, Dopri5Status::kCompleted);
  EXPECT_LT(first.steps * 10, all.steps);
  EXPECT_NEAR(first.y[0], std::sin(2.0), 1e-8);
  EXPECT_NEAR(all.y[1], std::sin(2e3), 1e-6);
}

TEST(Dop853, RhsFailureStopsAtTheLastGoodTime) {
  const OdeRhs f = [](double t, const VectorXd& y, VectorXd* ydot) {
    if (t > 0.5) return false;
    return Oscillator(t, y, ydot);
  };
  const Dopri5Result r = IntegrateDop853(f, 0.0, kY0, 1.0, Dopri5Options{});
  EXPECT_EQ(r.status, Dopri5Status::kRhsFailed);
  EXPECT_LE(r.t_reached, 0.5);
  EXPECT_GT(r.t_reached, 0.49);
  EXPECT_LT((r.y - OscillatorExact(r.t_reached)).norm(), 1e-8);
}

TEST(Dop853, StopsOnTheStopSignal) {
  StopSignal stop;
  stop.RequestCancel();
  Dopri5Options o;
  o.stop = &stop;
  const Dopri5Result r = IntegrateDop853(Oscillator, 0.0, kY0, 1.0, o);
  EXPECT_EQ(r.status, Dopri5Status::kCancelled);
  EXPECT_EQ(r.steps, 0);
}

// A long span needs many steps, not smaller ones: the step floor is relative to t (as in
// Dopri5), so t_final = 1e15 stops at the step limit with a trusted state, never as underflow.
TEST(Dop853, LongSpanStopsAtTheStepLimitLikeDopri5) {
  Dopri5Options o;
  o.max_steps = 2000;
  for (const auto& [name, r] :
       {std::pair{"dop853", IntegrateDop853(Oscillator, 0.0, kY0, 1e15, o)},
        std::pair{"dopri5", IntegrateDopri5(Oscillator, 0.0, kY0, 1e15, o)}}) {
    EXPECT_EQ(r.status, Dopri5Status::kStepLimit) << name;
    EXPECT_EQ(r.steps, o.max_steps) << name;
    EXPECT_LT((r.y - OscillatorExact(r.t_reached)).norm(), 1e-6) << name;
  }
}

}  // namespace
}  // namespace geodesic
