// The physical metrics of a robot: one Metric implementation for every kind, as weights on the
// robot's metric family (robot.h), plus the armature on M's diagonal.

#include "geodesic/robot_metric.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "common/format.h"

namespace geodesic {

using internal::FormatDouble;

namespace {

std::string ArmLabel(const Robot& robot) {
  const std::string n = std::to_string(robot.dof());
  return robot.task_dim() == 2 ? "a planar " + n + "-joint arm"
                               : "a " + n + "-joint arm (" + robot.name() + ")";
}

class RobotMetric final : public Metric {
 public:
  RobotMetric(RobotPtr robot, MetricSpec spec)
      : robot_(std::move(robot)), spec_(std::move(spec)), weights_(spec_.Weights()) {}

  int dim() const override { return robot_->dof(); }
  int max_order() const override { return robot_->max_metric_order(); }
  const Robot* robot() const override { return robot_.get(); }

  std::string Describe() const override {
    const std::string of = " of " + robot_->name();
    switch (spec_.kind) {
      case MetricKind::kArcLength:
        return "arc-length metric" + of;
      case MetricKind::kKinetic:
        return "kinetic-energy metric" + of;
      case MetricKind::kCombined:
        return "combined metric " + FormatDouble(spec_.c) + "·G + " + FormatDouble(spec_.d) + "·M" +
               of;
      case MetricKind::kPose:
        return "pose metric J_vᵀJ_v + ρ²·J_ωᵀJ_ω (ρ = " + FormatDouble(spec_.rho) + " m/rad)" + of;
    }
    return "metric" + of;
  }

  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    robot_->WeightedMetric(q, weights_, order, out);
    if (spec_.armature.size() > 0 && weights_.kinetic != 0.0) {
      out->g.diagonal() += weights_.kinetic * spec_.armature;
    }
  }

  bool GeodesicForce(const VectorRef& q, const VectorRef& qd, MatrixXd* g,
                     VectorXd* r) const override {
    if (!robot_->GeodesicForce(q, qd, weights_, g, r)) return false;
    // The armature is constant: it adds to g, not to r.
    if (spec_.armature.size() > 0 && weights_.kinetic != 0.0) {
      g->diagonal() += weights_.kinetic * spec_.armature;
    }
    return true;
  }

  std::optional<std::string> StructuralRankDeficiency() const override {
    if (weights_.kinetic > 0.0) return std::nullopt;
    const int rank = robot_->task_dim() + (weights_.rotation > 0.0 ? robot_->rotation_dim() : 0);
    if (robot_->dof() <= rank) return std::nullopt;
    const std::string name = spec_.kind == MetricKind::kCombined
                                 ? "combined metric with d = 0 (pure arc-length)"
                             : spec_.kind == MetricKind::kPose ? "pose metric"
                                                               : "arc-length metric";
    // The pose metric is full rank where the end effector's pose has as many coordinates as the
    // arm has joints (a 6-joint spatial arm, the planar 3R); else it is rank deficient too.
    const int pose_rank = robot_->task_dim() + robot_->rotation_dim();
    std::string advice = "; use the kinetic or combined metric";
    if (spec_.kind != MetricKind::kPose) {
      advice = robot_->dof() <= pose_rank
                   ? "; use the kinetic, combined or pose metric"
                   : "; use the kinetic or combined metric (the pose metric has rank at most " +
                         std::to_string(pose_rank) + " < " + std::to_string(robot_->dof()) +
                         " here too)";
    }
    return name + " of " + ArmLabel(*robot_) + " has rank " +
           (robot_->task_dim() == 2 && weights_.rotation == 0.0 ? "" : "at most ") +
           std::to_string(rank) + " < " + std::to_string(robot_->dof()) + advice;
  }

 private:
  RobotPtr robot_;
  MetricSpec spec_;
  MetricWeights weights_;
};

}  // namespace

Status MetricSpec::Validate() const {
  const auto non_negative = [](double v, const char* field) -> Status {
    if (!std::isfinite(v) || v < 0.0) {
      return InvalidArgumentError(field, "must be finite and >= 0, got " + FormatDouble(v));
    }
    return OkStatus();
  };
  if (kind == MetricKind::kCombined) {
    GEODESIC_RETURN_IF_ERROR(non_negative(c, "metric.c"));
    GEODESIC_RETURN_IF_ERROR(non_negative(d, "metric.d"));
    if (!(c + d > 0.0)) return InvalidArgumentError("metric", "c + d must be > 0, got c = d = 0");
  }
  if (kind == MetricKind::kPose && !(std::isfinite(rho) && rho > 0.0)) {
    return InvalidArgumentError("metric.rho", "must be finite and > 0, got " + FormatDouble(rho));
  }
  for (Eigen::Index i = 0; i < armature.size(); ++i) {
    GEODESIC_RETURN_IF_ERROR(
        non_negative(armature[i], ("metric.armature[" + std::to_string(i) + "]").c_str()));
  }
  return OkStatus();
}

MetricWeights MetricSpec::Weights() const {
  MetricWeights w;
  switch (kind) {
    case MetricKind::kArcLength:
      w.arc_length = 1.0;
      break;
    case MetricKind::kKinetic:
      w.kinetic = 1.0;
      break;
    case MetricKind::kCombined:
      w.arc_length = c;
      w.kinetic = d;
      break;
    case MetricKind::kPose:
      w.arc_length = 1.0;
      w.rotation = rho * rho;
      break;
  }
  return w;
}

StatusOr<MetricPtr> MakeRobotMetric(RobotPtr robot, const MetricSpec& spec) {
  if (robot == nullptr) return InvalidArgumentError("robot", "is null");
  GEODESIC_RETURN_IF_ERROR(spec.Validate());
  if (spec.armature.size() != 0 && spec.armature.size() != robot->dof()) {
    return InvalidArgumentError("metric.armature", "expected " + std::to_string(robot->dof()) +
                                                       " entries (one per joint) or none, got " +
                                                       std::to_string(spec.armature.size()));
  }
  return MetricPtr(std::make_shared<RobotMetric>(std::move(robot), spec));
}

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

}  // namespace geodesic
