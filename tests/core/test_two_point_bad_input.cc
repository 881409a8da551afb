// Bad input to the two-point solver yields error values naming the offending field.

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::SolveArgs;
using testing::SolveTwoPoint;

using testing::IsErrorWithField;
using testing::IsOk;
using testing::Vec;

class TwoPointBadInput : public ::testing::Test {
 protected:
  MetricPtr metric_ = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  VectorXd q0_ = Vec({0.1, 0.5});
  VectorXd q1_ = Vec({0.9, 1.4});
};

TEST(TwoPointSettings, DefaultsAreValid) { EXPECT_THAT(TwoPointSettings{}.Validate(), IsOk()); }

TEST_F(TwoPointBadInput, NodesOutOfRange) {
  SolveArgs options;
  options.nodes = 1;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "nodes"));
  options.nodes = TwoPointProblem::kMaxNodes + 1;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "nodes"));
  options.nodes = -5;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "nodes"));
}

TEST_F(TwoPointBadInput, NonFiniteAndWrongSizedEndpoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(SolveTwoPoint(*metric_, Vec({0.1, nan}), q1_, {}),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0[1]"));
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, Vec({inf, 0.0}), {}),
              IsErrorWithField(StatusCode::kInvalidArgument, "q1[0]"));
  const auto wrong = SolveTwoPoint(*metric_, Vec({0.1, 0.2, 0.3}), q1_, {});
  EXPECT_THAT(wrong, IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
  EXPECT_NE(wrong.status().message().find("expected 2 entries, got 3"), std::string::npos)
      << wrong.status().ToString();
}

TEST_F(TwoPointBadInput, EndpointsOutsideTheJointLimits) {
  SolveArgs options;
  JointLimits limits = JointLimits::Unbounded(2, false);
  limits.lower << -1.0, 0.0;
  limits.upper << 1.0, 1.0;
  options.limits = limits;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kOutOfRange, "q1[1]"));
  EXPECT_THAT(SolveTwoPoint(*metric_, Vec({-1.5, 0.5}), Vec({0.5, 0.5}), options),
              IsErrorWithField(StatusCode::kOutOfRange, "q0[0]"));
  limits.lower[0] = std::numeric_limits<double>::quiet_NaN();
  options.limits = limits;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "limits.lower[0]"));
}

TEST_F(TwoPointBadInput, SingularMetricAtAnEndpoint) {
  // The arc-length metric of the 2R arm is singular with the arm stretched (q2 = 0).
  const MetricPtr arc = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength});
  EXPECT_THAT(SolveTwoPoint(*arc, Vec({0.3, 0.0}), q1_, {}),
              IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(SolveTwoPoint(*arc, q0_, Vec({0.3, 0.0}), {}),
              IsErrorWithField(StatusCode::kFailedPrecondition, "q1"));
  // The 3R arm's arc-length metric is rank deficient everywhere.
  const MetricPtr arc3 = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kArcLength});
  const auto r = SolveTwoPoint(*arc3, Vec({0.1, 0.2, 0.3}), Vec({0.4, 0.5, 0.6}), {});
  EXPECT_THAT(r, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_NE(r.status().message().find("rank 2 < 3"), std::string::npos) << r.status().ToString();
}

TEST_F(TwoPointBadInput, BadViasAndInitialGuesses) {
  SolveArgs options;
  options.nodes = 10;
  options.vias = {{10, Vec({0.5, 0.5})}};
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "vias[0].node"));
  options.vias = {{3, Vec({0.5, 0.5})}, {3, Vec({0.6, 0.5})}};
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "vias[1].node"));
  options.vias = {{3, Vec({0.5, std::numeric_limits<double>::quiet_NaN()})}};
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "vias[0].q[1]"));
  options.vias.clear();
  options.initial_guess.assign(5, q0_);
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "initial_guess"));
  options.initial_guess.assign(11, q0_);  // last node is not q1
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "initial_guess[10]"));
  options.initial_guess.back() = q1_;
  options.initial_guess[4] = Vec({1.0});
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "initial_guess[4].q"));
}

TEST_F(TwoPointBadInput, BadTolerances) {
  SolveArgs options;
  options.tolerance = 0.0;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "options.tolerance"));
  options = {};
  options.polish_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "options.polish_tolerance"));
  options = {};
  options.max_iterations = 0;
  EXPECT_THAT(SolveTwoPoint(*metric_, q0_, q1_, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "options.max_iterations"));
}

TEST_F(TwoPointBadInput, BadSampling) {
  const auto result = SolveTwoPoint(*metric_, q0_, q1_, {});
  ASSERT_THAT(result, IsOk());
  TimeScaling scaling;  // neither set
  EXPECT_THAT(SampleTwoPoint(*metric_, *result, q0_, scaling, Sampling::Count(10)),
              IsErrorWithField(StatusCode::kInvalidArgument, "time_scaling"));
  scaling.duration = -1.0;
  EXPECT_THAT(SampleTwoPoint(*metric_, *result, q0_, scaling, Sampling::Count(10)),
              IsErrorWithField(StatusCode::kInvalidArgument, "time_scaling.duration"));
  scaling.duration = 1.0;
  EXPECT_THAT(SampleTwoPoint(*metric_, *result, q0_, scaling, Sampling::Count(1)),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  EXPECT_THAT(SampleTwoPoint(*metric_, TwoPointResult{}, q0_, scaling, Sampling::Count(10)),
              IsErrorWithField(StatusCode::kInvalidArgument, "result.nodes"));
}

// An iteration limit is an outcome, not an error, and never passes for a geodesic, whichever back
// end hit it.
TEST_F(TwoPointBadInput, IterationLimitIsFlagged) {
  for (const auto& [method, status] :
       {std::pair{TwoPointMethod::kIpopt, "Maximum_Iterations_Exceeded"},
        std::pair{TwoPointMethod::kAuto, "Newton_Maximum_Iterations_Exceeded"}}) {
    SCOPED_TRACE(TwoPointMethodName(method));
    SolveArgs options;
    options.max_iterations = 1;
    options.polish = false;
    options.method = method;
    const auto r = SolveTwoPoint(*metric_, q0_, Vec({2.5, -1.0}), options);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, TwoPointOutcome::kIterationLimit);
    EXPECT_EQ(r->solver_status, status);
    EXPECT_FALSE(r->polished);
    EXPECT_FALSE(r->message.empty());
  }
}

}  // namespace
}  // namespace geodesic
