// Dormand–Prince 5(4): convergence order on an analytic system, dense-output order, error
// control behaviour, FSAL bookkeeping and every way it can stop.

#include "geodesic/integrator.h"

#include <cmath>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "ode_test_problems.h"

namespace geodesic {
namespace {

using Eigen::VectorXd;

using testing::FixedStep;
using testing::kY0;
using testing::Oscillator;
using testing::OscillatorExact;

TEST(Dopri5, FixedStepGlobalErrorIsFifthOrder) {
  const double t_final = 4.0;
  double prev = 0.0;
  for (int steps : {8, 16, 32, 64, 128}) {
    const Dopri5Result r =
        IntegrateDopri5(Oscillator, 0.0, kY0, t_final, FixedStep(t_final / steps));
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    EXPECT_EQ(r.steps, steps);
    EXPECT_EQ(r.rejected, 0);
    const double err = (r.y - OscillatorExact(t_final)).norm();
    if (prev > 0.0) {
      const double order = std::log2(prev / err);
      EXPECT_GT(order, 4.7) << "steps = " << steps << " err = " << err;
      EXPECT_LT(order, 5.4) << "steps = " << steps << " err = " << err;
    }
    prev = err;
  }
}

TEST(Dopri5, DenseOutputConvergesAtLeastAtFourthOrder) {
  const double t_final = 4.0;
  double prev = 0.0;
  for (int steps : {8, 16, 32, 64}) {
    double max_err = 0.0;
    const StepObserver observer = [&](const Dopri5Step& s) {
      for (double theta : {0.2, 0.5, 0.7}) {
        const double t = s.t0 + theta * (s.t1 - s.t0);
        max_err = std::max(max_err, (s.Interpolate(t) - OscillatorExact(t)).norm());
      }
      // The interpolant reproduces both ends of the step.
      EXPECT_LT((s.Interpolate(s.t0) - OscillatorExact(s.t0)).norm(), 1e-3);
      return true;
    };
    const Dopri5Result r =
        IntegrateDopri5(Oscillator, 0.0, kY0, t_final, FixedStep(t_final / steps), observer);
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    if (prev > 0.0) {
      EXPECT_GT(std::log2(prev / max_err), 3.8) << "steps = " << steps;
    }
    prev = max_err;
  }
}

TEST(Dopri5, ResolveHasStepAccuracyAndInterpolantIsFourthOrder) {
  // Local errors inside each step, against the exact flow from the step's own start state
  // (a rotation for the oscillator): Resolve is a full 5th-order step, local error O(h⁶); the
  // continuous extension has local error O(h⁵).
  const double t_final = 4.0;
  double prev_resolve = 0.0, prev_interp = 0.0;
  for (int steps : {8, 16, 32, 64}) {
    double resolve_err = 0.0, interp_err = 0.0;
    const StepObserver observer = [&](const Dopri5Step& s) {
      const VectorXd y0 = s.Interpolate(s.t0);
      for (double theta : {0.3, 0.5, 0.8}) {
        const double tau = theta * (s.t1 - s.t0);
        const VectorXd exact = (VectorXd(2) << y0[0] * std::cos(tau) + y0[1] * std::sin(tau),
                                -y0[0] * std::sin(tau) + y0[1] * std::cos(tau))
                                   .finished();
        resolve_err = std::max(resolve_err, (s.Resolve(s.t0 + tau) - exact).norm());
        interp_err = std::max(interp_err, (s.Interpolate(s.t0 + tau) - exact).norm());
      }
      EXPECT_EQ(s.Resolve(s.t1), s.Interpolate(s.t1));
      return true;
    };
    const Dopri5Result r =
        IntegrateDopri5(Oscillator, 0.0, kY0, t_final, FixedStep(t_final / steps), observer);
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    EXPECT_LT(resolve_err, 0.5 * interp_err) << "steps = " << steps;
    // f(t0, y0), six stages per step, five per Resolve (h_initial given: no probe).
    EXPECT_EQ(r.rhs_evaluations, 1 + 6 * steps + 5 * 3 * steps);
    if (prev_resolve > 0.0) {
      EXPECT_GT(std::log2(prev_resolve / resolve_err), 5.6) << "steps = " << steps;
      EXPECT_GT(std::log2(prev_interp / interp_err), 4.6) << "steps = " << steps;
    }
    prev_resolve = resolve_err;
    prev_interp = interp_err;
  }
}

TEST(Dopri5, InterpolantHitsStepEndpointsExactly) {
  Dopri5Options o;
  o.rtol = 1e-8;
  VectorXd last_end;
  const StepObserver observer = [&](const Dopri5Step& s) {
    if (last_end.size() > 0) {
      EXPECT_LT((s.Interpolate(s.t0) - last_end).norm(), 1e-15);
    }
    last_end = s.Interpolate(s.t1);
    return true;
  };
  const Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, 3.0, o, observer);
  EXPECT_LT((r.y - last_end).norm(), 1e-15);
}

TEST(Dopri5, ToleranceSweepShowsFifthOrderStepCounts) {
  // With error per step ~ C h⁵ held at tol, the number of steps scales like tol^(-1/5), and the
  // global error follows the tolerance.
  const double t_final = 10.0;
  long prev_steps = 0;
  double prev_err = 0.0;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    Dopri5Options o;
    o.rtol = tol;
    o.atol = tol;
    const Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, t_final, o);
    ASSERT_EQ(r.status, Dopri5Status::kCompleted);
    const double err = (r.y - OscillatorExact(t_final)).norm();
    EXPECT_LT(err, 1e3 * tol) << "tol = " << tol;
    if (prev_steps > 0) {
      const double exponent = std::log(static_cast<double>(r.steps) / prev_steps) / std::log(100.0);
      EXPECT_GT(exponent, 0.15) << "tol = " << tol;
      EXPECT_LT(exponent, 0.25) << "tol = " << tol;
      EXPECT_LT(err, prev_err);
    }
    prev_steps = r.steps;
    prev_err = err;
  }
}

TEST(Dopri5, FsalUsesSixEvaluationsPerAttempt) {
  Dopri5Options o;
  o.rtol = 1e-9;
  const Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, 5.0, o);
  // f(t0, y0), one probe for the initial step size, then six new stages per attempted step.
  EXPECT_EQ(r.rhs_evaluations, 2 + 6 * (r.steps + r.rejected));
  EXPECT_DOUBLE_EQ(r.t_reached, 5.0);
}

TEST(Dopri5, RejectsStepsOnStiffTransient) {
  // y' = −50 (y − cos t): the initial guess overshoots, forcing rejections; the answer stays
  // accurate against the closed form.
  const auto f = [](double t, const VectorXd& y, VectorXd* yd) {
    yd->resize(1);
    (*yd)[0] = -50.0 * (y[0] - std::cos(t));
    return true;
  };
  Dopri5Options o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.h_initial = 0.5;
  const Dopri5Result r = IntegrateDopri5(f, 0.0, VectorXd::Zero(1), 2.0, o);
  ASSERT_EQ(r.status, Dopri5Status::kCompleted);
  EXPECT_GT(r.rejected, 0);
  // Exact: y = (2500 cos t + 50 sin t)/2501 − (2500/2501) e^{−50 t}.
  const double exact =
      (2500 * std::cos(2.0) + 50 * std::sin(2.0)) / 2501 - 2500.0 / 2501 * std::exp(-100.0);
  EXPECT_NEAR(r.y[0], exact, 1e-8);
}

TEST(Dopri5, RhsFailureStopsAtTheLastGoodTime) {
  // y' = 1 with f undefined beyond y = 1: integration must stop just before t = 1.
  const auto f = [](double, const VectorXd& y, VectorXd* yd) {
    if (y[0] > 1.0) return false;
    yd->setOnes(1);
    return true;
  };
  Dopri5Options o;
  const Dopri5Result r = IntegrateDopri5(f, 0.0, VectorXd::Zero(1), 3.0, o);
  EXPECT_EQ(r.status, Dopri5Status::kRhsFailed);
  EXPECT_LE(r.t_reached, 1.0);
  EXPECT_GT(r.t_reached, 1.0 - 1e-12);
  EXPECT_NEAR(r.y[0], r.t_reached, 1e-14);
}

TEST(Dopri5, BlowUpEndsWithoutHanging) {
  // y' = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1.
  const auto f = [](double, const VectorXd& y, VectorXd* yd) {
    yd->resize(1);
    (*yd)[0] = y[0] * y[0];
    return true;
  };
  const Dopri5Result r = IntegrateDopri5(f, 0.0, VectorXd::Ones(1), 2.0, Dopri5Options{});
  EXPECT_TRUE(r.status == Dopri5Status::kStepUnderflow || r.status == Dopri5Status::kNonFinite)
      << static_cast<int>(r.status);
  EXPECT_GT(r.t_reached, 0.999);
  EXPECT_LT(r.t_reached, 1.0);
  EXPECT_TRUE(r.y.allFinite());
}

TEST(Dopri5, ObserverCanStopEarly) {
  const StepObserver observer = [](const Dopri5Step& s) { return s.t1 < 0.5; };
  const Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, 3.0, Dopri5Options{}, observer);
  EXPECT_EQ(r.status, Dopri5Status::kCompleted);
  EXPECT_GE(r.t_reached, 0.5);
  EXPECT_LT(r.t_reached, 3.0);
}

TEST(Dopri5, StopSignalCancelsAndDeadlines) {
  StopSignal cancel;
  cancel.RequestCancel();
  Dopri5Options o;
  o.stop = &cancel;
  Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, 3.0, o);
  EXPECT_EQ(r.status, Dopri5Status::kCancelled);
  EXPECT_EQ(r.steps, 0);

  StopSignal deadline;
  deadline.set_deadline(StopSignal::Clock::now() - std::chrono::seconds(1));
  o.stop = &deadline;
  r = IntegrateDopri5(Oscillator, 0.0, kY0, 3.0, o);
  EXPECT_EQ(r.status, Dopri5Status::kDeadline);

  // Cancel from the observer: stops within one step.
  StopSignal later;
  o.stop = &later;
  long seen = 0;
  r = IntegrateDopri5(Oscillator, 0.0, kY0, 100.0, o, [&](const Dopri5Step&) {
    if (++seen == 3) later.RequestCancel();
    return true;
  });
  EXPECT_EQ(r.status, Dopri5Status::kCancelled);
  EXPECT_EQ(r.steps, 3);
}

TEST(Dopri5, StepLimitAndBadInput) {
  Dopri5Options o;
  o.max_steps = 3;
  Dopri5Result r = IntegrateDopri5(Oscillator, 0.0, kY0, 100.0, o);
  EXPECT_EQ(r.status, Dopri5Status::kStepLimit);
  EXPECT_EQ(r.steps, 3);
  EXPECT_GT(r.t_reached, 0.0);

  const VectorXd bad = (VectorXd(2) << std::numeric_limits<double>::quiet_NaN(), 0).finished();
  EXPECT_EQ(IntegrateDopri5(Oscillator, 0.0, bad, 1.0, Dopri5Options{}).status,
            Dopri5Status::kNonFinite);
  EXPECT_EQ(IntegrateDopri5(Oscillator, 1.0, kY0, 1.0, Dopri5Options{}).status,
            Dopri5Status::kStepUnderflow);
  Dopri5Options zero_tol;
  zero_tol.rtol = 0.0;
  EXPECT_EQ(IntegrateDopri5(Oscillator, 0.0, kY0, 1.0, zero_tol).status,
            Dopri5Status::kStepUnderflow);
  // A right-hand side that produces NaN is caught, never returned as a state.
  const auto nan_rhs = [](double t, const VectorXd& y, VectorXd* yd) {
    *yd = y;
    if (t > 0.5) (*yd)[0] = std::numeric_limits<double>::quiet_NaN();
    return true;
  };
  r = IntegrateDopri5(nan_rhs, 0.0, kY0, 1.0, Dopri5Options{});
  EXPECT_NE(r.status, Dopri5Status::kCompleted);
  EXPECT_TRUE(r.y.allFinite());
  EXPECT_LE(r.t_reached, 0.5);
}

// An expensive poll (grpc's IsCancelled) is rate-limited: called at most once per interval however
// often Check() runs, and a positive answer sticks.
TEST(StopSignal, PollIsRateLimitedAndLatches) {
  StopSignal signal;
  int polls = 0;
  bool cancel = false;
  signal.set_cancel_poll(
      [&] {
        ++polls;
        return cancel;
      },
      std::chrono::milliseconds(20));
  const auto start = StopSignal::Clock::now();
  while (StopSignal::Clock::now() - start < std::chrono::milliseconds(100)) {
    EXPECT_EQ(signal.Check(), StopReason::kNone);
  }
  EXPECT_GE(polls, 1);
  EXPECT_LE(polls, 5);  // 100 ms / 20 ms
  cancel = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(25));
  EXPECT_EQ(signal.Check(), StopReason::kCancelled);
  cancel = false;
  const int seen = polls;
  EXPECT_EQ(signal.Check(), StopReason::kCancelled);
  EXPECT_EQ(polls, seen);
}

}  // namespace
}  // namespace geodesic
