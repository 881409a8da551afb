#include "timing/reachability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/format.h"

namespace geodesic::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Boundary speeds this close (relative, in x) to the admissible bound count as admissible, so
// that a caller passing the largest admissible speed it was told is not refused for rounding.
constexpr double kBoundaryTolerance = 1e-12;
// Cap on x = ṡ² (1/s²) from huge velocity limits, so that x and the LP's terms stay finite.
constexpr double kMaxSpeedSquared = 1e300;

// The half-planes of stage k (Pham & Pham 2018, the discretized problem with the interpolation
// scheme), given K_{k+1} = [next_lo, next_hi]:
//   |q'_i(s_k) u + q''_i(s_k) x| <= c_k a_i                          acceleration at s_k
//   |q'_i(s_{k+1}) u + q''_i(s_{k+1}) (x + 2Δs u)| <= c_{k+1} a_i      acceleration at s_{k+1}
//   0 <= x <= c_k X_k                                                 velocity at s_k
//   next_lo <= x + 2Δs u <= next_hi                                   controllability
//   u = 0 on coasting intervals.
// Velocity at s_{k+1} and x_{k+1} >= 0 are implied by K_{k+1} (stage k + 1 imposes them).
void BuildStage(const PathGrid& grid, const KinematicLimits& limits, const VaRequest& request,
                int k, double next_lo, double next_hi, StageLines* h) {
  const double two_ds = 2.0 * grid.ds;
  const double c0 = request.scale ? (*request.scale)[k] : 1.0;
  const double c1 = request.scale ? (*request.scale)[k + 1] : 1.0;
  h->Clear();
  for (int i = 0; i < grid.n; ++i) {
    const double amax = limits.max_acceleration[i];
    h->AddBand(grid.dq(i, k), grid.ddq(i, k), c0 * amax);
    const double b1 = grid.ddq(i, k + 1);
    h->AddBand(grid.dq(i, k + 1) + two_ds * b1, b1, c1 * amax);
  }
  h->AddXMax(c0 * grid.speed_cap[k]);
  h->AddXMin(0.0);
  // next_lo <= x + 2Δs·u <= next_hi.
  const double r = 1.0 / two_ds;
  h->AddUpper(next_hi * r, -r);
  h->AddLower(next_lo * r, -r);
  if (k < request.coast_start || k >= grid.intervals - request.coast_end) {
    h->AddUpper(0.0, 0.0);
    h->AddLower(0.0, 0.0);
  }
}

}  // namespace

Status EvaluateGrid(const GeometricPath& path, const KinematicLimits& limits, int intervals,
                    const StopSignal* stop, PathGrid* grid, StopReason* stopped) {
  *stopped = StopReason::kNone;
  const int n = path.dim();
  grid->n = n;
  grid->intervals = intervals;
  grid->ds = 1.0 / intervals;
  grid->dq.resize(n, intervals + 1);
  grid->ddq.resize(n, intervals + 1);
  grid->speed_cap.resize(intervals + 1);
  VectorXd d(n), dd(n);
  double largest_cap = -kInf;
  bool moving = false;
  for (int k = 0; k <= intervals; ++k) {
    if (stop && k % kStopInterval == kStopInterval - 1 &&
        (*stopped = stop->Check()) != StopReason::kNone) {
      return OkStatus();
    }
    const double s = grid->s(k);
    path.Evaluate(s, nullptr, &d, &dd);
    if (!d.allFinite() || !dd.allFinite()) {
      return FailedPreconditionError("path", std::string(d.allFinite() ? "q''" : "q'") +
                                                 "(s) is not finite at s = " + FormatDouble(s));
    }
    grid->dq.col(k) = d;
    grid->ddq.col(k) = dd;
    double cap = kInf;
    for (int i = 0; i < n; ++i) {
      if (d[i] == 0.0) continue;
      const double ratio = limits.max_velocity[i] / std::abs(d[i]);
      cap = std::min(cap, std::min(ratio * ratio, kMaxSpeedSquared));  // no overflow to +inf
      moving = true;
    }
    grid->speed_cap[k] = cap;
    if (cap < kInf) largest_cap = std::max(largest_cap, cap);
  }
  grid->zero_length = !moving;
  if (grid->zero_length) return OkStatus();
  for (int k = 0; k <= intervals; ++k) {
    if (!(grid->speed_cap[k] < kInf)) grid->speed_cap[k] = largest_cap;
    if (!(grid->speed_cap[k] > 0.0)) {
      return InvalidArgumentError(
          "max_velocity", "too small for this path: ṡ² <= (v_i/|q'_i|)² underflows to 0 at s = " +
                              FormatDouble(grid->s(k)));
    }
  }
  return OkStatus();
}

void SolveVa(const PathGrid& grid, const KinematicLimits& limits, const VaRequest& request,
             VaWorkspace* ws, VaProfile* p) {
  const int N = grid.intervals;
  const double two_ds = 2.0 * grid.ds;
  p->status = VaStatus::kOk;
  p->stop_reason = StopReason::kNone;
  p->failed_stage = -1;
  auto stopped = [&](int k) {
    if (!request.stop || k % kStopInterval != kStopInterval - 1) return false;
    p->stop_reason = request.stop->Check();
    if (p->stop_reason == StopReason::kNone) return false;
    p->status = VaStatus::kStopped;
    return true;
  };
  p->x.assign(N + 1, 0.0);
  p->u.assign(N, 0.0);
  p->lo.assign(N + 1, 0.0);
  p->hi.assign(N + 1, 0.0);
  ws->stage.Reserve(4 * grid.n + 8);

  const double end_scale = request.scale ? (*request.scale)[N] : 1.0;
  if (request.x_end > end_scale * grid.speed_cap[N] * (1.0 + kBoundaryTolerance)) {
    p->status = VaStatus::kEndTooFast;
    p->failed_stage = N;
    return;
  }
  p->lo[N] = p->hi[N] = request.x_end;

  // Backward pass: K_k = {x : some admissible u at stage k leads into K_{k+1}}.
  for (int k = N - 1; k >= 0; --k) {
    if (stopped(k)) return;
    BuildStage(grid, limits, request, k, p->lo[k + 1], p->hi[k + 1], &ws->stage);
    double hi = 0.0, lo = 0.0;
    if (!ExtremeX(ws->stage, +1, &hi)) {
      p->status = k == N - 1 ? VaStatus::kEndTooFast : VaStatus::kNotControllable;
      p->failed_stage = k;
      return;
    }
    // With 0 ∈ K_{k+1}, (u, x) = (0, 0) is admissible (every limit is a band around 0), so
    // min K_k = 0 without solving.
    if (p->lo[k + 1] > 0.0 && !ExtremeX(ws->stage, -1, &lo)) {
      p->status = VaStatus::kNotControllable;
      p->failed_stage = k;
      return;
    }
    p->hi[k] = std::max(hi, 0.0);
    p->lo[k] = std::clamp(lo, 0.0, p->hi[k]);
  }
  p->start_min = p->lo[0];
  p->start_max = p->hi[0];
  const double x0 = request.x_start;
  if (x0 > p->hi[0] * (1.0 + kBoundaryTolerance)) {
    p->status = VaStatus::kStartTooFast;
    return;
  }
  if (x0 < p->lo[0] * (1.0 - kBoundaryTolerance)) {
    p->status = VaStatus::kStartTooSlow;
    return;
  }

  // Forward pass: the largest admissible u at each stage (Algorithm 1's greedy step).
  p->x[0] = std::clamp(x0, p->lo[0], p->hi[0]);
  for (int k = 0; k < N; ++k) {
    if (stopped(k)) return;
    BuildStage(grid, limits, request, k, p->lo[k + 1], p->hi[k + 1], &ws->stage);
    // x_k ∈ K_k, so the u-interval is not empty up to rounding; its top is finite (bounded by
    // max K_{k+1}). u is kept as the LP gives it (recomputing it from x_{k+1} − x_k would cost
    // ~eps·x/(2Δs·u) of relative accuracy, i.e. grow with N); clamping x_{k+1} moves it by
    // rounding errors only.
    const double u = LargestU(UInterval(ws->stage, p->x[k]));
    p->u[k] = u;
    p->x[k + 1] = std::clamp(p->x[k] + two_ds * u, p->lo[k + 1], p->hi[k + 1]);
  }
}

bool BuildVaTimeLaw(const PathGrid& grid, const VaProfile& profile, PathTimeLaw* law) {
  const int N = grid.intervals;
  law->pieces.resize(N);
  double t = 0.0;
  double sd0 = std::sqrt(profile.x[0]);
  for (int k = 0; k < N; ++k) {
    const double sd1 = std::sqrt(profile.x[k + 1]);
    const double dt = 2.0 * grid.ds / (sd0 + sd1);
    if (!std::isfinite(dt)) return false;
    law->pieces[k] = PathTimeLaw::Piece{t, grid.s(k), sd0, profile.u[k], 0.0};
    t += dt;
    sd0 = sd1;
  }
  law->end_time = t;
  return true;
}

}  // namespace geodesic::internal
