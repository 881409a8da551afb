#include "timing/jerk_filter.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/format.h"

namespace geodesic::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The velocity/acceleration law extended at constant speed before 0 and after T. Positions are
// returned as grid knot + local offset (s = knot/N + local) so that differences of nearby
// positions do not cancel; queries through one cursor must not decrease in t.
class ExtendedLaw {
 public:
  ExtendedLaw(const PathTimeLaw& va, int intervals, double sd_start, double sd_end)
      : va_(va), n_(intervals), sd_start_(sd_start), sd_end_(sd_end) {}

  struct At {
    int knot = 0;
    double local = 0.0, sd = 0.0, sdd = 0.0;
  };

  At Eval(double t, int* cursor) const {
    if (t < 0.0) return At{0, sd_start_ * t, sd_start_, 0.0};
    if (t >= va_.end_time) return At{n_, sd_end_ * (t - va_.end_time), sd_end_, 0.0};
    int k = *cursor;
    while (k + 1 < n_ && va_.pieces[k + 1].t0 <= t) ++k;
    *cursor = k;
    const PathTimeLaw::Piece& p = va_.pieces[k];
    const double tau = t - p.t0;
    return At{k, tau * (p.sd0 + 0.5 * tau * p.sdd0), p.sd0 + tau * p.sdd0, p.sdd0};
  }

  double Difference(const At& hi, const At& lo) const {
    return static_cast<double>(hi.knot - lo.knot) / n_ + (hi.local - lo.local);
  }

 private:
  const PathTimeLaw& va_;
  int n_;
  double sd_start_, sd_end_;
};

// Intervals with u = 0 at an end moving at speed sd, so that the coast lasts >= τ/2.
int CoastIntervals(double sd, double tau, double ds, int intervals) {
  if (!(sd > 0.0)) return 0;
  const double count = std::ceil(sd * 0.5 * tau / ds * (1.0 + 1e-12));
  return count > intervals ? intervals + 1 : static_cast<int>(count);
}

constexpr int kMaxJerkIterations = 40;
// Calibration of τ: at most this many steps per round, until the filter part of the jerk is
// within kWindowTolerance of its limit; at most kMaxRecalibrations rounds after the first.
constexpr int kMaxCalibrationSteps = 6;
constexpr int kMaxRecalibrations = 2;
constexpr double kWindowTolerance = 0.02;
// Steps of the global acceleration scale (SolveJerkLimited).
constexpr int kMaxAccelerationSteps = 3;
// Each tightening overshoots by this fraction so that the iteration does not creep.
constexpr double kTighteningMargin = 1e-3;

const char* VaStatusText(VaStatus status) {
  switch (status) {
    case VaStatus::kOk:
      return "ok";
    case VaStatus::kStartTooFast:
      return "the start path speed is too fast";
    case VaStatus::kStartTooSlow:
      return "the start path speed is too slow to reach the end path speed";
    case VaStatus::kEndTooFast:
      return "the end path speed is too fast";
    case VaStatus::kNotControllable:
      return "the end path speed cannot be reached";
    case VaStatus::kStopped:
      return "stopped";
  }
  return "?";
}

}  // namespace

void FilterTimeLaw(const PathTimeLaw& va, int intervals, double sd_start, double sd_end, double tau,
                   PathTimeLaw* out, double* t_offset) {
  const int N = intervals;
  const double T = va.end_time, half = 0.5 * tau;
  const double t_start = sd_start > 0.0 ? 0.0 : -half;
  const double t_end = sd_end > 0.0 ? T : T + half;
  auto knot = [&](int k) { return k < N ? va.pieces[k].t0 : T; };

  // Breakpoints: the merged knots shifted by ∓τ/2, inside (t_start, t_end). Close ones are kept
  // (only exact duplicates go): merging them would drop the s̈ ramps of a tiny window.
  std::vector<double> b;
  b.reserve(2 * N + 4);
  b.push_back(t_start);
  for (int ia = 0, ib = 0; ia <= N || ib <= N;) {
    const double ta = ia <= N ? knot(ia) - half : kInf;
    const double tb = ib <= N ? knot(ib) + half : kInf;
    double t;
    if (ta <= tb) {
      t = ta;
      ++ia;
    } else {
      t = tb;
      ++ib;
    }
    if (t > b.back() && t < t_end) b.push_back(t);
  }
  b.push_back(t_end);

  const ExtendedLaw ext(va, N, sd_start, sd_end);
  int c_lo = 0, c_hi = 0, c_mid_lo = 0, c_mid_hi = 0;
  const int pieces = static_cast<int>(b.size()) - 1;
  out->pieces.resize(pieces);
  double s = 0.0;
  for (int j = 0; j < pieces; ++j) {
    const double t = b[j], h = b[j + 1] - b[j], mid = t + 0.5 * h;
    const ExtendedLaw::At lo = ext.Eval(t - half, &c_lo);
    const ExtendedLaw::At hi = ext.Eval(t + half, &c_hi);
    const ExtendedLaw::At mlo = ext.Eval(mid - half, &c_mid_lo);
    const ExtendedLaw::At mhi = ext.Eval(mid + half, &c_mid_hi);
    PathTimeLaw::Piece& p = out->pieces[j];
    p.t0 = t - t_start;
    p.s0 = std::clamp(s, 0.0, 1.0);
    p.sd0 = std::max(0.0, ext.Difference(hi, lo) / tau);
    p.sdd0 = (hi.sd - lo.sd) / tau;
    p.sddd = (mhi.sdd - mlo.sdd) / tau;
    s = p.s0 + h * (p.sd0 + h * (0.5 * p.sdd0 + h * p.sddd / 6.0));
  }
  out->end_time = t_end - t_start;
  *t_offset = t_start;
}

void StretchTimeLaw(double lambda, PathTimeLaw* law) {
  for (PathTimeLaw::Piece& p : law->pieces) {
    p.t0 *= lambda;
    p.sd0 /= lambda;
    p.sdd0 /= lambda * lambda;
    p.sddd /= lambda * lambda * lambda;
  }
  law->end_time *= lambda;
}

namespace {

// One refinement with the acceleration limits of the underlying optimum scaled by beta <= 1
// (the checks use the true limits).
Status Refine(const GeometricPath& path, const KinematicLimits& limits, double beta,
              const TimeOptimalOptions& options, const PathGrid& grid, double x_start, double x_end,
              VaWorkspace* ws, JerkResult* result) {
  const int N = grid.intervals;
  const double sd_start = std::sqrt(x_start), sd_end = std::sqrt(x_end);
  const bool rest_to_rest = x_start == 0.0 && x_end == 0.0;
  KinematicLimits va_limits = limits;
  va_limits.max_acceleration *= beta;
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(N + 1);
  // A first window: the time to ramp each joint's acceleration limit at its jerk limit.
  double tau = 0.0;
  for (int i = 0; i < grid.n; ++i) {
    tau = std::max(tau, va_limits.max_acceleration[i] / limits.max_jerk[i]);
  }
  // While iterating, one interior point per piece; a law is accepted only after the check at the
  // requested density (every piece boundary and check_points_per_piece interior points).
  CheckSettings settings;
  settings.interior = options.check_points_per_piece;
  settings.jerk = true;
  settings.stop = options.stop;
  CheckSettings sparse = settings;
  sparse.interior = std::min(1, settings.interior);
  CheckReport sparse_report;
  VaProfile va;
  PathTimeLaw va_law;
  double offset = 0.0, tau_used = tau;
  bool have_law = false;
  struct Candidate {
    PathTimeLaw law;
    CheckReport report;
    double tau;
  };
  std::optional<Candidate> best;  // the fastest law found within the limits
  std::vector<double> need(N + 1);
  result->met = false;
  result->message.clear();
  result->stop_reason = StopReason::kNone;
  // A stop at any point ends the refinement without a law.
  auto stopped = [&](StopReason reason) {
    if (reason == StopReason::kNone) return false;
    result->stop_reason = reason;
    result->met = false;
    return true;
  };

  enum class Phase { kCalibrate, kTighten };
  Phase phase = Phase::kCalibrate;
  int calibration_steps = 0, recalibrations = 0;
  int it = 1;
  for (; it <= kMaxJerkIterations; ++it) {
    if (options.stop && stopped(options.stop->Check())) return OkStatus();
    VaRequest request;
    request.stop = options.stop;
    request.x_start = x_start;
    request.x_end = x_end;
    request.scale = &scale;
    request.coast_start = CoastIntervals(sd_start, tau, grid.ds, N);
    request.coast_end = CoastIntervals(sd_end, tau, grid.ds, N);
    if (request.coast_start + request.coast_end > N) {
      result->message = "coasting at the boundary path speeds for half the jerk filter window (" +
                        FormatDouble(0.5 * tau) + " s) needs more than the whole path";
      have_law = false;
      break;
    }
    SolveVa(grid, va_limits, request, ws, &va);
    if (stopped(va.stop_reason)) return OkStatus();
    if (va.status != VaStatus::kOk) {
      result->message =
          std::string("with s̈ = 0 for half the jerk filter window (") + FormatDouble(0.5 * tau) +
          " s) at the moving ends" +
          (it > 1 ? " and the limits tightened where the jerk filter exceeded them" : "") + ", " +
          VaStatusText(va.status);
      have_law = false;
      break;
    }
    if (!BuildVaTimeLaw(grid, va, &va_law)) {
      result->message = "the path speed vanishes on a grid interval";
      have_law = false;
      break;
    }
    FilterTimeLaw(va_law, N, sd_start, sd_end, tau, &result->law, &offset);
    tau_used = tau;
    GEODESIC_RETURN_IF_ERROR(CheckTimeLaw(path, limits, result->law, N, sparse, &sparse_report));
    if (stopped(sparse_report.stop_reason)) return OkStatus();
    have_law = true;
    const CheckReport* check = &sparse_report;
    if (sparse_report.max_ratio <= 1.0 + kCheckTolerance) {
      GEODESIC_RETURN_IF_ERROR(
          CheckTimeLaw(path, limits, result->law, N, settings, &result->report));
      if (stopped(result->report.stop_reason)) return OkStatus();
      check = &result->report;
    }
    const CheckReport& r = *check;
    const bool within = r.max_ratio <= 1.0 + kCheckTolerance;
    if (within && (!best || result->law.end_time < best->law.end_time)) {
      best = Candidate{result->law, result->report, tau_used};
    }
    const bool window_off = r.filter_need > 0.0 && std::abs(r.filter_need - 1.0) > kWindowTolerance;
    if (phase == Phase::kTighten && within) {
      // Within the limits. If the slow-downs left the window longer than the filter part of the
      // jerk needs, shrink it and go on (the fastest law within the limits is kept).
      if (!window_off || r.filter_need > 1.0 || recalibrations == kMaxRecalibrations) break;
      phase = Phase::kCalibrate;
      calibration_steps = 0;
      ++recalibrations;
    }
    if (phase == Phase::kCalibrate) {
      // Set τ so that the filter part q'·s⃛ of the jerk, which scales like 1/τ, meets the limit
      // where it dominates; damped after two steps (the filtered s̈ itself changes with τ).
      if (window_off && calibration_steps < kMaxCalibrationSteps) {
        tau *= std::pow(r.filter_need, calibration_steps < 2 ? 1.0 : 0.5);
        ++calibration_steps;
        continue;
      }
      phase = Phase::kTighten;
      if (within) break;
    }

    bool changed = false;
    if (r.filter_need > 1.0 + kCheckTolerance) {
      tau *= r.filter_need;
      changed = true;
    }
    // Local slow-down where velocity, acceleration or the curvature part of the jerk is over:
    // tighten the limits of the underlying problem at every grid point that the filter window
    // of an offending time averaged over. The windows' ends are nondecreasing in t, so the
    // pointwise maximum of rho over the windows is a sliding maximum (a monotone deque).
    std::fill(need.begin(), need.end(), 1.0);
    struct Window {
      int lo, hi;
      double rho;
    };
    std::deque<Window> open;
    size_t next_excess = 0;
    std::vector<Window> windows;
    windows.reserve(r.excess.size());
    for (const Excess& e : r.excess) {
      const double t_va = e.t + offset;
      const double s_lo = va_law.Evaluate(t_va - 0.5 * tau_used).s;
      const double s_hi = va_law.Evaluate(t_va + 0.5 * tau_used).s;
      const int lo = std::max(0, static_cast<int>(std::floor(s_lo * N)) - 1);
      const int hi = std::min(N, static_cast<int>(std::ceil(s_hi * N)) + 1);
      windows.push_back(Window{lo, hi, e.rho});
    }
    for (int k = 0; k <= N; ++k) {
      while (next_excess < windows.size() && windows[next_excess].lo <= k) {
        const Window& w = windows[next_excess++];
        while (!open.empty() && open.back().rho <= w.rho) open.pop_back();
        open.push_back(w);
      }
      while (!open.empty() && open.front().hi < k) open.pop_front();
      if (!open.empty()) need[k] = std::max(need[k], open.front().rho);
    }
    const int protect_lo = x_start > 0.0 ? request.coast_start : -1;
    const int protect_hi = x_end > 0.0 ? N - request.coast_end : N + 1;
    for (int k = 0; k <= N; ++k) {
      if (need[k] > 1.0 && k > protect_lo && k < protect_hi) {
        scale[k] /= need[k] * need[k] * (1.0 + kTighteningMargin);
        changed = true;
      }
    }
    if (!changed) break;
  }
  result->iterations = std::min(it, kMaxJerkIterations);
  result->tau = tau_used;
  result->stretch = 1.0;
  if (best) {
    result->law = std::move(best->law);
    result->report = std::move(best->report);
    result->tau = best->tau;
    have_law = true;
  }
  if (!have_law) return OkStatus();
  if (!best) {
    GEODESIC_RETURN_IF_ERROR(CheckTimeLaw(path, limits, result->law, N, settings, &result->report));
    if (stopped(result->report.stop_reason)) return OkStatus();
  }

  if (result->report.max_ratio > 1.0 && rest_to_rest) {
    const PeakRatios& p = result->report.peaks;
    const double lambda = std::max({1.0, p.velocity, std::sqrt(p.acceleration), std::cbrt(p.jerk)});
    StretchTimeLaw(lambda, &result->law);
    result->stretch = lambda;
    GEODESIC_RETURN_IF_ERROR(CheckTimeLaw(path, limits, result->law, N, settings, &result->report));
    if (stopped(result->report.stop_reason)) return OkStatus();
  }
  result->met = result->report.max_ratio <= 1.0 + kCheckTolerance;
  if (result->met) {
    result->message.clear();
  } else {
    result->message = "after " + std::to_string(result->iterations) +
                      " refinement passes the jerk-filtered trajectory still exceeds a limit "
                      "by a factor " +
                      FormatDouble(result->report.max_ratio) +
                      " (no uniform time stretch is possible with non-zero boundary speeds)";
  }
  return OkStatus();
}

}  // namespace

Status SolveJerkLimited(const GeometricPath& path, const KinematicLimits& limits,
                        const TimeOptimalOptions& options, const PathGrid& grid, double x_start,
                        double x_end, double optimal_duration, VaWorkspace* ws,
                        JerkResult* result) {
  GEODESIC_RETURN_IF_ERROR(Refine(path, limits, 1.0, options, grid, x_start, x_end, ws, result));
  double beta = 1.0;
  // With a moving end, a long window can make the coasting it needs impossible; lower
  // accelerations shorten the window. Tried only when the first refinement fails; its message is
  // kept if none succeeds.
  for (double trial_beta = 0.25;
       !result->met && result->stop_reason == StopReason::kNone && trial_beta > 1e-3;
       trial_beta *= 0.25) {
    JerkResult trial;
    GEODESIC_RETURN_IF_ERROR(
        Refine(path, limits, trial_beta, options, grid, x_start, x_end, ws, &trial));
    if (trial.stop_reason != StopReason::kNone) {
      result->stop_reason = trial.stop_reason;
      break;
    }
    trial.iterations += result->iterations;
    if (trial.met) {
      beta = trial_beta;
      *result = std::move(trial);
    } else {
      result->iterations = trial.iterations;
    }
  }
  // A window long against the motion means the jerk limit, not the acceleration limit, sets the
  // pace: lowering the acceleration limits by beta lengthens the optimum about like 1/√beta and
  // shortens τ like beta, which is best at beta = (T/(2τ))^(2/3) (exact on a line in the
  // acceleration-limited regime). At most three such steps, each kept only if faster.
  for (int step = 0; step < kMaxAccelerationSteps && result->met; ++step) {
    // The filter adds τ/2 at each end at rest (moving ends coast inside the optimum).
    const double rest_ends = (x_start == 0.0 ? 0.5 : 0.0) + (x_end == 0.0 ? 0.5 : 0.0);
    const double va_time = result->law.end_time - rest_ends * result->tau;
    if (!(result->tau > 0.5 * std::max(va_time, optimal_duration))) break;
    const double next = beta * std::pow(va_time / (2.0 * result->tau), 2.0 / 3.0);
    if (!(next < 0.9 * beta) || !(next > 1e-12)) break;
    JerkResult trial;
    GEODESIC_RETURN_IF_ERROR(Refine(path, limits, next, options, grid, x_start, x_end, ws, &trial));
    if (!trial.met || !(trial.law.end_time < result->law.end_time)) break;
    beta = next;
    trial.iterations += result->iterations;
    *result = std::move(trial);
  }
  result->acceleration_scale = beta;
  return OkStatus();
}

}  // namespace geodesic::internal
