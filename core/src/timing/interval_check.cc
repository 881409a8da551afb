#include "timing/interval_check.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.h"

namespace geodesic::internal {
namespace {

// Why the second-difference margin covers a kink. Let f be linear on a triple of check points
// except for a kink of slope change J < 0 (concave) at s_j + θh inside the spacing [s_j, s_j+1].
// Over that spacing f exceeds its chord by θ(1 − θ)h|J| at most. The triples covering the spacing
// have −Δ² = (1 − θ)h|J| (centred at s_j) and θh|J| (centred at s_j+1); at an interval end only
// one of them exists, and θ(1 − θ) <= min(θ, 1 − θ) <= either, so one covering triple suffices
// with factor 1 (the factor used). For smooth f the same factor is 8 times what is needed.

double Duration(const PathGrid& grid, const VaProfile& p) {
  double t = 0.0;
  for (int k = 0; k < grid.intervals; ++k) {
    t += 2.0 * grid.ds / (std::sqrt(p.x[k]) + std::sqrt(p.x[k + 1]));
  }
  return t;
}

}  // namespace

Status EvaluateInterior(const GeometricPath& path, const PathGrid& grid, int per_interval,
                        const StopSignal* stop, InteriorPoints* points, StopReason* stopped) {
  *stopped = StopReason::kNone;
  const int N = grid.intervals, m = per_interval;
  points->per_interval = m;
  points->dq.resize(grid.n, static_cast<Eigen::Index>(N) * m);
  points->ddq.resize(grid.n, static_cast<Eigen::Index>(N) * m);
  VectorXd d(grid.n), dd(grid.n);
  long count = 0;
  for (int k = 0; k < N; ++k) {
    for (int j = 1; j <= m; ++j, ++count) {
      if (stop && count % kStopInterval == kStopInterval - 1 &&
          (*stopped = stop->Check()) != StopReason::kNone) {
        return OkStatus();
      }
      // s_k + jΔs/(m + 1), formed from integers so that it lies strictly inside the interval.
      const double s = (static_cast<double>(k) * (m + 1) + j) / (static_cast<double>(N) * (m + 1));
      path.Evaluate(s, nullptr, &d, &dd);
      if (!d.allFinite() || !dd.allFinite()) {
        return FailedPreconditionError("path", std::string(d.allFinite() ? "q''" : "q'") +
                                                   "(s) is not finite at s = " + FormatDouble(s));
      }
      const Eigen::Index col = static_cast<Eigen::Index>(k) * m + (j - 1);
      points->dq.col(col) = d;
      points->ddq.col(col) = dd;
    }
  }
  return OkStatus();
}

void CheckIntervals(const PathGrid& grid, const InteriorPoints& points,
                    const KinematicLimits& limits, const VaProfile& profile,
                    std::vector<IntervalCheck>* out) {
  const int N = grid.intervals, n = grid.n, m = points.per_interval;
  const double h = grid.ds / (m + 1);
  out->resize(N);
  const Eigen::ArrayXd inv_v2 = limits.max_velocity.array().square().inverse();
  const Eigen::ArrayXd inv_a = limits.max_acceleration.array().inverse();
  // Per joint: the last two values of w and r, their maxima and the largest −Δ².
  Eigen::ArrayXd w1(n), w2(n), r1(n), r2(n), wmax(n), rmax(n), wcurve(n), rcurve(n);
  for (int k = 0; k < N; ++k) {
    const double u = profile.u[k], x0 = profile.x[k];
    wmax.setZero();
    rmax.setZero();
    wcurve.setZero();
    rcurve.setZero();
    for (int j = 0; j <= m + 1; ++j) {
      const double* dq;
      const double* ddq;
      double x;
      if (j == 0) {
        dq = grid.dq.col(k).data();
        ddq = grid.ddq.col(k).data();
        x = x0;
      } else if (j == m + 1) {
        dq = grid.dq.col(k + 1).data();
        ddq = grid.ddq.col(k + 1).data();
        x = profile.x[k + 1];
      } else {
        const Eigen::Index col = static_cast<Eigen::Index>(k) * m + (j - 1);
        dq = points.dq.col(col).data();
        ddq = points.ddq.col(col).data();
        x = std::max(0.0, x0 + 2.0 * u * (j * h));
      }
      for (int i = 0; i < n; ++i) {
        const double w = dq[i] * dq[i] * x * inv_v2[i];
        const double r = std::abs(ddq[i] * x + dq[i] * u) * inv_a[i];
        wmax[i] = std::max(wmax[i], w);
        rmax[i] = std::max(rmax[i], r);
        if (j >= 2) {
          wcurve[i] = std::max(wcurve[i], -(w2[i] - 2.0 * w1[i] + w));
          rcurve[i] = std::max(rcurve[i], -(r2[i] - 2.0 * r1[i] + r));
        }
        w2[i] = w1[i];
        w1[i] = w;
        r2[i] = r1[i];
        r1[i] = r;
      }
    }
    IntervalCheck& c = (*out)[k];
    Eigen::Index iv = 0, ia = 0;
    c.velocity = std::sqrt(wmax.maxCoeff(&iv));
    c.acceleration = rmax.maxCoeff(&ia);
    c.velocity_joint = static_cast<int>(iv);
    c.acceleration_joint = static_cast<int>(ia);
    c.velocity_bound = (wmax + wcurve).maxCoeff();
    c.acceleration_bound = (rmax + rcurve).maxCoeff();
  }
}

void RefineVa(const PathGrid& grid, const InteriorPoints& points, const KinematicLimits& limits,
              const VaRequest& request, int max_passes, VaWorkspace* ws, RefinedVa* out) {
  const int N = grid.intervals;
  VaRequest req = request;
  req.scale = nullptr;
  out->passes = 0;
  out->worst_bound = 0.0;
  out->worst_interval = -1;
  out->scale = Eigen::VectorXd::Ones(N + 1);
  out->stop_reason = StopReason::kNone;
  SolveVa(grid, limits, req, ws, &out->profile);
  out->status = out->profile.status;
  out->stop_reason = out->profile.stop_reason;
  if (out->status != VaStatus::kOk) return;
  out->grid_duration = Duration(grid, out->profile);
  const bool protect_start = request.x_start > 0.0, protect_end = request.x_end > 0.0;
  Eigen::VectorXd next(N + 1);
  for (;;) {
    CheckIntervals(grid, points, limits, out->profile, &out->checks);
    out->worst_bound = 0.0;
    out->worst_interval = -1;
    for (int k = 0; k < N; ++k) {
      const IntervalCheck& c = out->checks[k];
      const double b = std::max(c.velocity_bound, c.acceleration_bound);
      if (b > out->worst_bound) {
        out->worst_bound = b;
        out->worst_interval = k;
      }
    }
    if (out->worst_bound <= 1.0 + kIntervalTolerance || out->passes == max_passes) return;
    if (request.stop && (out->stop_reason = request.stop->Check()) != StopReason::kNone) {
      out->status = VaStatus::kStopped;
      return;
    }
    // Scale the limits at both ends of every offending interval by 1/B (B scales with them: x
    // and s̈ follow a limit scaled by c, and so do w and r), with a margin that grows with the
    // passes so that the iteration cannot creep.
    const double margin = 0.5 * std::ldexp(1.0, out->passes);
    next = out->scale;
    bool changed = false;
    for (int k = 0; k < N; ++k) {
      const IntervalCheck& c = out->checks[k];
      const double b = std::max(c.velocity_bound, c.acceleration_bound);
      if (!(b > 1.0 + kIntervalTolerance)) continue;
      const double factor = b * (1.0 + margin * (b - 1.0));
      for (int p : {k, k + 1}) {
        if ((p == 0 && protect_start) || (p == N && protect_end)) continue;
        const double c_new = out->scale[p] / factor;
        if (c_new < next[p]) {
          next[p] = c_new;
          changed = true;
        }
      }
    }
    if (!changed) return;  // only protected points left: the caller decides
    out->scale = next;
    req.scale = &out->scale;
    ++out->passes;
    SolveVa(grid, limits, req, ws, &out->profile);
    out->status = out->profile.status;
    out->stop_reason = out->profile.stop_reason;
    if (out->status != VaStatus::kOk) return;
  }
}

}  // namespace geodesic::internal
