// The Metric contract as the solvers honour it: a metric that promises first derivatives only
// (max_order() == 1) is never asked for second ones. The two-point solver then minimizes with
// Ipopt's quasi-Newton Hessian, skips the polish (which needs the variational equations) and
// says so; shooting needs first derivatives only and works as usual.

#include <atomic>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::SolveArgs;
using testing::SolveTwoPoint;
using testing::Vec;

// Wraps a metric, promises first derivatives only and counts requests beyond that promise (the
// contract says they never come). Such a request gets NaN second derivatives, so that an answer
// built on them could not pass for a good one either.
class FirstOrderOnly final : public Metric {
 public:
  explicit FirstOrderOnly(MetricPtr base) : base_(std::move(base)) {}
  int dim() const override { return base_->dim(); }
  std::string Describe() const override { return "first-order-only " + base_->Describe(); }
  int max_order() const override { return 1; }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    if (order > 1) {
      ++broken_promises_;
      base_->Evaluate(q, 1, out);
      out->Resize(dim(), 2);
      for (MatrixXd& m : out->d2g) m.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    base_->Evaluate(q, order, out);
  }
  int broken_promises() const { return broken_promises_.load(); }

 private:
  MetricPtr base_;
  mutable std::atomic<int> broken_promises_{0};
};

class MetricContract : public ::testing::Test {
 protected:
  MetricPtr exact_ = *MakeRobotMetric(PaperPlanar2R(), MetricSpec::Kinetic());
  FirstOrderOnly first_order_{exact_};
  VectorXd q0_ = Vec({std::numbers::pi / 6, 2 * std::numbers::pi / 3});
  VectorXd q1_ = Vec({1.2, 2.9});
};

TEST_F(MetricContract, TwoPointUsesQuasiNewtonIpoptAndSkipsThePolish) {
  SolveArgs args;
  args.nodes = 32;
  args.sampling = Sampling::Count(11);
  // Limited-memory BFGS converges linearly: a looser tolerance and more iterations than Newton.
  args.tolerance = 1e-8;
  args.max_iterations = 3000;
  const auto r = SolveTwoPoint(first_order_, q0_, q1_, args);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(first_order_.broken_promises(), 0);
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  EXPECT_EQ(r->solver, "ipopt");
  EXPECT_FALSE(r->polished);
  EXPECT_NE(r->message.find("polish skipped"), std::string::npos) << r->message;
  EXPECT_TRUE(std::isnan(r->endpoint_residual));
  // The answer is the discrete minimizer: the same one the exact metric's unpolished solve
  // finds (limited-memory BFGS converges to it, only in more iterations).
  SolveArgs unpolished;
  unpolished.nodes = args.nodes;
  unpolished.polish = false;
  unpolished.tolerance = 1e-12;
  const auto reference = SolveTwoPoint(*exact_, q0_, q1_, unpolished);
  ASSERT_THAT(reference, IsOk());
  ASSERT_EQ(r->nodes.size(), reference->nodes.size());
  for (size_t k = 0; k < r->nodes.size(); ++k) {
    EXPECT_LT((r->nodes[k] - reference->nodes[k]).lpNorm<Eigen::Infinity>(), 1e-6) << k;
  }
  EXPECT_NEAR(r->length, reference->length, 1e-9 * reference->length);
  std::cout << "[ l-bfgs   ] " << r->iterations << " iterations, length " << r->length << " vs "
            << reference->length << "\n";
  EXPECT_TRUE(std::isfinite(r->discretization_error));
  EXPECT_EQ(r->samples.size(), 11u);
}

TEST_F(MetricContract, NewtonRequestedFallsBackToIpoptAndSaysSo) {
  SolveArgs args;
  args.nodes = 16;
  args.method = TwoPointMethod::kNewton;
  args.polish = false;
  const auto r = SolveTwoPoint(first_order_, q0_, q1_, args);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(first_order_.broken_promises(), 0);
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  EXPECT_EQ(r->solver, "ipopt");
  EXPECT_NE(r->message.find("Newton needs exact second derivatives"), std::string::npos)
      << r->message;
}

TEST_F(MetricContract, ShootingNeedsFirstDerivativesOnly) {
  ShootingProblem problem{q0_, Vec({1.0, 1.0}), 1.0, Sampling::Count(5)};
  const auto a = Shoot(first_order_, problem);
  const auto b = Shoot(*exact_, problem);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ(first_order_.broken_promises(), 0);
  EXPECT_EQ(a->samples.back().q, b->samples.back().q);
}

}  // namespace
}  // namespace geodesic
