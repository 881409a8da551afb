// The joint-interpolation baseline q(s) = q0 + s (q1 − q0) and its length and energy.

#include "geodesic/baseline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "geodesic/robot.h"
#include "geodesic/trajectory.h"

namespace geodesic {

namespace {

// 5-point Gauss–Legendre rule on [−1, 1] (exact for polynomials of degree 9).
constexpr std::array<double, 5> kGaussNodes = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                               0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kGaussWeights = {0.2369268850561891, 0.4786286704993665,
                                                 0.5688888888888889, 0.4786286704993665,
                                                 0.2369268850561891};
constexpr int kMaxSegments = 1'000'000;
constexpr double kMaxRelativeQuadratureError = 1e-6;

struct Quadrature {
  double length = 0.0, energy = 0.0;
};

// Composite Gauss–Legendre over `segments` equal panels of s in [0, 1].
Quadrature Integrate(const Metric& metric, const VectorRef& q0, const VectorXd& dq, int segments) {
  const int n = metric.dim();
  MetricEval eval;
  eval.Resize(n, 0);
  VectorXd q(n);
  Quadrature out;
  const double panel = 1.0 / segments;
  for (int p = 0; p < segments; ++p) {
    const double mid = (p + 0.5) * panel;
    for (size_t i = 0; i < kGaussNodes.size(); ++i) {
      q = q0 + (mid + 0.5 * panel * kGaussNodes[i]) * dq;
      metric.Evaluate(q, 0, &eval);
      // A PSD metric may round to a tiny negative quadratic form; it is a zero speed.
      const double speed_sq = std::max(0.0, dq.dot(eval.g * dq));
      const double w = 0.5 * panel * kGaussWeights[i];
      out.length += w * std::sqrt(speed_sq);
      out.energy += w * 0.5 * speed_sq;
    }
  }
  return out;
}

}  // namespace

StatusOr<BaselineResult> JointInterpolationBaseline(const Metric& metric, const VectorRef& q0,
                                                    const VectorRef& q1, int samples,
                                                    int segments) {
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q1, "q1"));
  if (samples < 2) {
    return InvalidArgumentError("samples", "must be >= 2, got " + std::to_string(samples));
  }
  if (samples > Sampling::kMaxSamples) {
    return InvalidArgumentError("samples", "at most " + std::to_string(Sampling::kMaxSamples) +
                                               ", got " + std::to_string(samples));
  }
  if (segments < 1 || segments > kMaxSegments) {
    return InvalidArgumentError("segments", "must be in [1, " + std::to_string(kMaxSegments) +
                                                "], got " + std::to_string(segments));
  }

  const VectorXd dq = q1 - q0;
  const Quadrature fine = Integrate(metric, q0, dq, segments);
  // The same rule on half the panels estimates the quadrature error: a singular point on the
  // path (an infinite metric between two nodes) shows up as disagreement, not as a finite
  // wrong answer.
  const Quadrature coarse = Integrate(metric, q0, dq, std::max(1, segments / 2));
  if (!std::isfinite(fine.length) || !std::isfinite(fine.energy) || !std::isfinite(coarse.length)) {
    return FailedPreconditionError(
        "q1", metric.Describe() + " is not finite along the joint interpolation");
  }
  const double error = std::abs(fine.length - coarse.length);
  if (error > kMaxRelativeQuadratureError * std::max(fine.length, 1e-300) && error > 1e-300) {
    return FailedPreconditionError(
        "q1", "length of the joint interpolation under " + metric.Describe() +
                  " does not converge (" + std::to_string(segments) + " vs " +
                  std::to_string(std::max(1, segments / 2)) +
                  " panels: " + std::to_string(fine.length) + " vs " +
                  std::to_string(coarse.length) + "); the metric is probably singular on the path");
  }

  BaselineResult result;
  result.length = fine.length;
  result.energy = fine.energy;
  result.quadrature_error = error;
  result.path.reserve(samples);
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1);
    result.path.push_back(i + 1 == samples ? VectorXd(q1) : VectorXd(q0 + s * dq));
  }
  if (const Robot* robot = metric.robot()) {
    result.ee_path.reserve(samples);
    for (const VectorXd& qi : result.path) result.ee_path.push_back(robot->EndEffectorPosition(qi));
  }
  return result;
}

}  // namespace geodesic
