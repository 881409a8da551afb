// The Metric implementations induced by a Robot: arc-length G, kinetic-energy M and c·G + d·M.

#include <cmath>
#include <string>
#include <utility>

#include "format_internal.h"
#include "geodesic/robot.h"

namespace geodesic {

namespace {

std::string RankDeficiencyMessage(const Robot& robot, const char* metric_name) {
  const std::string n = std::to_string(robot.dof());
  const std::string r = std::to_string(robot.task_dim());
  const std::string arm = robot.task_dim() == 2 ? "a planar " + n + "-joint arm"
                                                : "a " + n + "-joint arm (" + robot.name() + ")";
  return std::string(metric_name) + " of " + arm + " has rank " +
         (robot.task_dim() == 2 ? "" : "at most ") + r + " < " + n +
         "; use the kinetic or combined metric";
}

class RobotMetricBase : public Metric {
 public:
  explicit RobotMetricBase(RobotPtr robot) : robot_(std::move(robot)) {}
  int dim() const override { return robot_->dof(); }
  int max_order() const override { return robot_->max_metric_order(); }

 protected:
  RobotPtr robot_;
};

class ArcLengthRobotMetric final : public RobotMetricBase {
 public:
  using RobotMetricBase::RobotMetricBase;
  std::string Describe() const override { return "arc-length metric of " + robot_->name(); }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    robot_->ArcLengthMetric(q, order, out);
  }
  std::optional<std::string> StructuralRankDeficiency() const override {
    if (robot_->dof() <= robot_->task_dim()) return std::nullopt;
    return RankDeficiencyMessage(*robot_, "arc-length metric");
  }
};

class KineticRobotMetric final : public RobotMetricBase {
 public:
  using RobotMetricBase::RobotMetricBase;
  std::string Describe() const override { return "kinetic-energy metric of " + robot_->name(); }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    robot_->KineticMetric(q, order, out);
  }
};

class CombinedRobotMetric final : public RobotMetricBase {
 public:
  CombinedRobotMetric(RobotPtr robot, double c, double d)
      : RobotMetricBase(std::move(robot)), c_(c), d_(d) {}
  std::string Describe() const override {
    return "combined metric " + internal::FormatDouble(c_) + "·G + " + internal::FormatDouble(d_) +
           "·M of " + robot_->name();
  }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    robot_->CombinedMetric(q, c_, d_, order, out);
  }
  std::optional<std::string> StructuralRankDeficiency() const override {
    if (d_ > 0.0 || robot_->dof() <= robot_->task_dim()) return std::nullopt;
    return RankDeficiencyMessage(*robot_, "combined metric with d = 0 (pure arc-length)");
  }

 private:
  double c_, d_;
};

}  // namespace

Status MetricSpec::Validate() const {
  if (kind != MetricKind::kCombined) return OkStatus();
  if (!std::isfinite(c) || c < 0.0) {
    return InvalidArgumentError("metric.c", "must be finite and >= 0, got " + std::to_string(c));
  }
  if (!std::isfinite(d) || d < 0.0) {
    return InvalidArgumentError("metric.d", "must be finite and >= 0, got " + std::to_string(d));
  }
  if (!(c + d > 0.0)) return InvalidArgumentError("metric", "c + d must be > 0, got c = d = 0");
  return OkStatus();
}

StatusOr<MetricPtr> MakeRobotMetric(RobotPtr robot, const MetricSpec& spec) {
  if (robot == nullptr) return InvalidArgumentError("robot", "is null");
  GEODESIC_RETURN_IF_ERROR(spec.Validate());
  switch (spec.kind) {
    case MetricKind::kArcLength:
      return MetricPtr(std::make_shared<ArcLengthRobotMetric>(std::move(robot)));
    case MetricKind::kKinetic:
      return MetricPtr(std::make_shared<KineticRobotMetric>(std::move(robot)));
    case MetricKind::kCombined:
      return MetricPtr(std::make_shared<CombinedRobotMetric>(std::move(robot), spec.c, spec.d));
  }
  return InvalidArgumentError("metric.kind", "unknown metric kind");
}

}  // namespace geodesic
