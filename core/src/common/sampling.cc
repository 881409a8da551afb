#include "geodesic/trajectory.h"

#include <cmath>
#include <string>

#include "common/format.h"
#include "geodesic/robot.h"

namespace geodesic {

namespace {

// Times i·step closer than this fraction of a step to T are merged into the final sample at T.
constexpr double kMergeFraction = 1e-9;

// Number of samples i·step < T (not counting the final sample at T), or -1 if absurd.
double StepSampleCount(double t_final, double step) {
  return std::ceil(t_final / step - kMergeFraction);
}

}  // namespace

Status Sampling::Validate(double t_final, const std::string& prefix) const {
  if (count != 0 && step != 0.0) {
    return InvalidArgumentError(prefix, "set exactly one of count or step, not both");
  }
  if (count == 0 && step == 0.0) {
    return InvalidArgumentError(prefix, "set count >= 2 or step > 0");
  }
  if (count != 0) {
    if (count < 2) {
      return InvalidArgumentError(prefix + ".count",
                                  "must be >= 2 (both ends), got " + std::to_string(count));
    }
    if (count > max_samples) {
      return InvalidArgumentError(prefix + ".count", "asks for " + std::to_string(count) +
                                                         " samples, more than the cap of " +
                                                         std::to_string(max_samples));
    }
    return OkStatus();
  }
  if (!std::isfinite(step) || step <= 0.0) {
    return InvalidArgumentError(prefix + ".step",
                                "must be finite and > 0, got " + internal::FormatDouble(step));
  }
  if (!(t_final > 0.0) || !std::isfinite(t_final)) {
    return InvalidArgumentError(prefix + ".step", "needs a finite time span > 0");
  }
  const double samples = StepSampleCount(t_final, step) + 1.0;
  if (!(samples <= static_cast<double>(max_samples))) {
    return InvalidArgumentError(
        prefix + ".step", "step " + internal::FormatDouble(step) + " over " +
                              internal::FormatDouble(t_final) + " s gives " +
                              internal::FormatDouble(samples) + " samples, more than the cap of " +
                              std::to_string(max_samples));
  }
  return OkStatus();
}

std::vector<double> Sampling::Times(double t_final) const {
  std::vector<double> times;
  if (count >= 2) {
    times.resize(count);
    for (int i = 0; i < count; ++i) times[i] = t_final * i / (count - 1);
    times.back() = t_final;
    return times;
  }
  const long m = static_cast<long>(StepSampleCount(t_final, step));
  times.reserve(m + 1);
  for (long i = 0; i < m; ++i) times.push_back(static_cast<double>(i) * step);
  times.push_back(t_final);
  return times;
}

void AttachEndEffector(const Metric& metric, std::vector<Sample>* samples) {
  const Robot* robot = metric.robot();
  if (robot == nullptr) return;
  for (Sample& s : *samples) {
    if (s.q.size() == robot->dof()) s.ee = robot->EndEffectorPosition(s.q);
  }
}

void AttachChainPoints(const Metric& metric, const Sampling& sampling,
                       std::vector<Sample>* samples) {
  const Robot* robot = metric.robot();
  if (robot == nullptr || !sampling.chain_points) return;
  for (Sample& s : *samples) {
    if (s.q.size() == robot->dof()) s.chain_points = robot->ChainPoints(s.q);
  }
}

}  // namespace geodesic
