// Time sampling of a two-point solution.

#include <algorithm>
#include <cmath>

#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

// Cubic Hermite interpolation of the nodes in s ∈ [0, 1] with central-difference tangents
// (one-sided second-order at the ends). Returns q(s) and q'(s).
void HermiteAt(const std::vector<VectorXd>& nodes, double s, VectorXd* q, VectorXd* dq) {
  const int segments = static_cast<int>(nodes.size()) - 1;
  const double h = 1.0 / segments;
  auto tangent = [&](int k) -> VectorXd {
    const auto& x = nodes;
    if (segments == 1) return (x[1] - x[0]) / h;
    if (k == 0) return (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * h);
    if (k == segments) {
      return (3.0 * x[static_cast<size_t>(k)] - 4.0 * x[static_cast<size_t>(k - 1)] +
              x[static_cast<size_t>(k - 2)]) /
             (2.0 * h);
    }
    return (x[static_cast<size_t>(k + 1)] - x[static_cast<size_t>(k - 1)]) / (2.0 * h);
  };
  const int k = std::clamp(static_cast<int>(std::floor(s * segments)), 0, segments - 1);
  const double t = std::clamp(s * segments - k, 0.0, 1.0);
  const VectorXd& p0 = nodes[static_cast<size_t>(k)];
  const VectorXd& p1 = nodes[static_cast<size_t>(k + 1)];
  const VectorXd m0 = tangent(k) * h, m1 = tangent(k + 1) * h;
  const double t2 = t * t, t3 = t2 * t;
  *q = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 +
       (t3 - t2) * m1;
  *dq = ((6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * p1 +
         (3 * t2 - 2 * t) * m1) /
        h;
}

}  // namespace

StatusOr<std::vector<Sample>> SampleTwoPoint(const Metric& metric, const TwoPointResult& result,
                                             const VectorRef& q0, const TimeScaling& scaling,
                                             const Sampling& sampling) {
  GEODESIC_RETURN_IF_ERROR(scaling.Validate());
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  if (result.nodes.size() < 2) {
    return InvalidArgumentError("result.nodes", "the result holds no solution nodes");
  }
  StatusOr<double> duration_or = scaling.DurationFor(result.length);
  if (!duration_or.ok()) return duration_or.status();
  const double duration = *duration_or;
  GEODESIC_RETURN_IF_ERROR(sampling.Validate(duration, "sampling"));

  std::vector<Sample> samples;
  if (result.polish_succeeded) {
    ShootingProblem shot;
    shot.q0 = q0;
    shot.qd0 = result.v0 / duration;
    shot.t_final = duration;
    shot.sampling = sampling;
    StatusOr<ShootingResult> r = Shoot(metric, shot);
    if (!r.ok()) return r.status();
    if (r->outcome != ShootingOutcome::kCompleted) {
      return FailedPreconditionError("", "re-shooting the polished geodesic failed: " + r->message);
    }
    return std::move(r->samples);
  }
  const std::vector<double> times = sampling.Times(duration);
  samples.reserve(times.size());
  MetricEval eval;
  eval.Resize(metric.dim(), 0);
  for (double t : times) {
    Sample sample;
    sample.t = t;
    VectorXd dq;
    HermiteAt(result.nodes, t / duration, &sample.q, &dq);
    sample.qd = dq / duration;
    metric.Evaluate(sample.q, 0, &eval);
    sample.speed_sq = sample.qd.dot(eval.g * sample.qd);
    samples.push_back(std::move(sample));
  }
  AttachEndEffector(metric, &samples);
  return samples;
}

}  // namespace geodesic
