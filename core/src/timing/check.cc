#include "timing/check.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.h"
#include "timing/path_eval.h"

namespace geodesic::internal {
namespace {

struct State {
  double s = 0.0, sd = 0.0, sdd = 0.0;
};

// The cubic of a piece at local time tau (s clamped to [0, 1]).
State AtLocal(const PathTimeLaw::Piece& p, double tau) {
  State st;
  st.s = std::clamp(p.s0 + tau * (p.sd0 + tau * (0.5 * p.sdd0 + tau * p.sddd / 6.0)), 0.0, 1.0);
  st.sd = std::max(0.0, p.sd0 + tau * (p.sdd0 + 0.5 * tau * p.sddd));
  st.sdd = p.sdd0 + tau * p.sddd;
  return st;
}

class Accumulator {
 public:
  Accumulator(const KinematicLimits& limits, int intervals, bool jerk, CheckReport* report)
      : limits_(limits),
        inv_v_(limits.max_velocity.cwiseInverse()),
        inv_a_(limits.max_acceleration.cwiseInverse()),
        intervals_(intervals),
        jerk_(jerk),
        r_(report) {
    r_->peaks = PeakRatios{};
    r_->peaks.velocity = 0.0;
    r_->peaks.acceleration = 0.0;
    if (jerk_) r_->peaks.jerk = 0.0;
    r_->active.assign(intervals, ActiveConstraint{});
    r_->max_ratio = 0.0;
    r_->excess.clear();
    r_->filter_need = 0.0;
  }

  int IntervalOf(double s) const {
    return std::clamp(static_cast<int>(std::floor(s * intervals_)), 0, intervals_ - 1);
  }

  // One point: state st at time t in grid interval `interval`, the path's derivatives there, and
  // the one or two values of s⃛ (left and right of a piece boundary).
  void Add(double t, int interval, const State& st, const VectorRef& dq, const VectorRef& ddq,
           const VectorXd* dddq, const double* sddd, int sddd_count) {
    ++r_->peaks.points;
    ActiveConstraint& act = r_->active[interval];
    // Velocity and acceleration: the worst joint of each (sd >= 0).
    Eigen::Index iv = 0, ia = 0;
    const double point_v = (dq.array().abs() * inv_v_.array()).maxCoeff(&iv) * st.sd;
    const double point_a =
        ((ddq.array() * (st.sd * st.sd) + dq.array() * st.sdd).abs() * inv_a_.array())
            .maxCoeff(&ia);
    Record(point_v, static_cast<int>(iv), ConstraintKind::kVelocity, &r_->peaks.velocity,
           &r_->peaks.velocity_joint, &act);
    Record(point_a, static_cast<int>(ia), ConstraintKind::kAcceleration, &r_->peaks.acceleration,
           &r_->peaks.acceleration_joint, &act);
    double point_j_curvature = 0.0;
    for (int i = 0; jerk_ && i < dq.size(); ++i) {
      const double jmax = limits_.max_jerk[i];
      const double curvature = (*dddq)[i] * st.sd * st.sd * st.sd + 3.0 * ddq[i] * st.sd * st.sdd;
      const bool filter_dominated = std::abs(curvature) <= 0.5 * jmax;
      for (int c = 0; c < sddd_count; ++c) {
        const double filter = dq[i] * sddd[c];
        const double rj = std::abs(curvature + filter) / jmax;
        Record(rj, i, ConstraintKind::kJerk, &r_->peaks.jerk, &r_->peaks.jerk_joint, &act);
        if (filter_dominated) {
          r_->filter_need =
              std::max(r_->filter_need, std::abs(filter) / (jmax - std::abs(curvature)));
        } else {
          point_j_curvature = std::max(point_j_curvature, rj);
        }
      }
    }
    const double limit = 1.0 + kCheckTolerance;
    if (point_v > limit || point_a > limit || point_j_curvature > limit) {
      r_->excess.push_back(
          Excess{t, std::max({point_v, std::sqrt(point_a), std::cbrt(point_j_curvature)})});
    }
  }

  void Finish() {
    for (ActiveConstraint& act : r_->active) {
      if (act.ratio < 1.0 - ActiveConstraint::kActiveTolerance) {
        act.kind = ConstraintKind::kNone;
        act.joint = -1;
      }
    }
  }

 private:
  void Record(double ratio, int joint, ConstraintKind kind, double* peak, int* peak_joint,
              ActiveConstraint* act) {
    if (ratio > *peak) {
      *peak = ratio;
      *peak_joint = joint;
    }
    if (ratio > act->ratio) *act = ActiveConstraint{kind, joint, ratio};
    r_->max_ratio = std::max(r_->max_ratio, ratio);
  }

  const KinematicLimits& limits_;
  const Eigen::VectorXd inv_v_, inv_a_;
  int intervals_;
  bool jerk_;
  CheckReport* r_;
};

Status NonFinite(double s) {
  return FailedPreconditionError("path", "a derivative is not finite at s = " + FormatDouble(s));
}

}  // namespace

Status CheckTimeLaw(const GeometricPath& path, const KinematicLimits& limits,
                    const PathTimeLaw& law, int grid_intervals, const CheckSettings& settings,
                    CheckReport* report) {
  Accumulator acc(limits, grid_intervals, settings.jerk, report);
  PathDerivatives d(path);
  const int pieces = static_cast<int>(law.pieces.size());
  const int m = settings.interior;
  const VectorXd* third = settings.jerk ? &d.dddq() : nullptr;

  auto evaluate = [&](double s) -> bool {
    d.Evaluate(s);
    if (settings.jerk) d.EvaluateThird(s);
    return d.dq().allFinite() && d.ddq().allFinite() && (!settings.jerk || d.dddq().allFinite());
  };
  auto piece_end = [&](int j) { return j + 1 < pieces ? law.pieces[j + 1].t0 : law.end_time; };

  report->stop_reason = StopReason::kNone;
  for (int j = 0; j < pieces; ++j) {
    if (settings.stop && j % kStopInterval == kStopInterval - 1 &&
        (report->stop_reason = settings.stop->Check()) != StopReason::kNone) {
      return OkStatus();
    }
    const PathTimeLaw::Piece& p = law.pieces[j];
    const double dt = piece_end(j) - p.t0;
    // Piece boundaries.
    if (settings.va_grid != nullptr) {
      const PathGrid& g = *settings.va_grid;
      const State start{p.s0, p.sd0, p.sdd0};
      State end = AtLocal(p, dt);
      end.s = g.s(j + 1);
      acc.Add(p.t0, j, start, g.dq.col(j), g.ddq.col(j), nullptr, nullptr, 0);
      acc.Add(p.t0 + dt, j, end, g.dq.col(j + 1), g.ddq.col(j + 1), nullptr, nullptr, 0);
    } else {
      // The start of this piece, with s⃛ on both sides (the end of the law is added below).
      const State start{p.s0, p.sd0, p.sdd0};
      if (!evaluate(start.s)) return NonFinite(start.s);
      const double sddd[2] = {j > 0 ? law.pieces[j - 1].sddd : p.sddd, p.sddd};
      acc.Add(p.t0, acc.IntervalOf(start.s), start, d.dq(), d.ddq(), third, sddd, j > 0 ? 2 : 1);
    }
    // Interior points (in increasing t, which the jerk refinement relies on).
    for (int c = 1; c <= m; ++c) {
      const double tau = dt * c / (m + 1);
      const State st = AtLocal(p, tau);
      if (!evaluate(st.s)) return NonFinite(st.s);
      const int interval = settings.va_grid != nullptr ? j : acc.IntervalOf(st.s);
      acc.Add(p.t0 + tau, interval, st, d.dq(), d.ddq(), third, &p.sddd, 1);
    }
    if (settings.va_grid == nullptr && j + 1 == pieces) {  // the end of the law
      const State end = AtLocal(p, dt);
      if (!evaluate(end.s)) return NonFinite(end.s);
      acc.Add(p.t0 + dt, acc.IntervalOf(end.s), end, d.dq(), d.ddq(), third, &p.sddd, 1);
    }
  }
  acc.Finish();
  return OkStatus();
}

}  // namespace geodesic::internal
