// Two-point geodesics: the wrap-around candidates and, for each target, three steps:
//   1. the discrete solve (Newton while it can, Ipopt from where a bound stops it),
//   2. the polish by Newton shooting (when no bound is active and the metric has exact second
//      derivatives), and, where the polish did not succeed, the discrete solve again at full
//      tolerance,
//   3. the measurement of the answer (length, energy, v0);
// then the discretization-error estimate, the baseline and the time sampling of the winner.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "common/check.h"
#include "common/clock.h"
#include "common/format.h"
#include "geodesic/two_point.h"
#include "two_point/backend.h"
#include "two_point/energy.h"
#include "two_point/ipopt.h"
#include "two_point/newton.h"
#include "two_point/polish.h"
#include "two_point/search.h"

namespace geodesic {
namespace {

using internal::BackendRun;
using internal::Clock;
using internal::IterationMonitor;
using internal::Seconds;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Stationarity tolerance before a polish, at N <= kPrePolishNodes. The energy gradient at a node
// is h times the residual of the discrete geodesic equation there, so beyond that N the
// tolerance shrinks like 1/N: otherwise a fine discretization would stop at its (straight-line)
// start and hand the polish a poor guess.
constexpr double kPrePolishTolerance = 1e-4;
constexpr int kPrePolishNodes = 64;
constexpr int kBaselineSamples = 101;

// What one target's solve needs besides the target itself.
struct TargetSolve {
  const Metric& metric;
  const TwoPointProblem& problem;  ///< q0, nodes, vias, initial guess
  const TwoPointSettings& settings;
  const VectorXd& lower;
  const VectorXd& upper;
  const SolveControl& control;
};

// The discrete minimizer of one target, from one or two back-end runs.
struct DiscreteSolution {
  BackendRun run;      ///< the last back end's report (nodes, outcome, status, bound)
  std::string solver;  ///< "newton", "ipopt" or "newton+ipopt"
  std::string note;    ///< why the back end differs from the one asked for
  double newton_s = 0.0, ipopt_s = 0.0, ipopt_wait_s = 0.0, metric_s = 0.0;
};

// Newton needs exact second derivatives; without them Ipopt runs with a quasi-Newton Hessian.
bool NewtonPossible(const Metric& metric) { return metric.max_order() >= 2; }

// Nodes of the joint-space straight line q0 -> q1, through the vias when there are any.
std::vector<VectorXd> StraightLine(const VectorXd& q0, const VectorXd& q1,
                                   const std::vector<ViaPoint>& vias, int segments) {
  std::vector<VectorXd> nodes(static_cast<size_t>(segments + 1));
  int k0 = 0;
  VectorXd a = q0;
  const auto fill = [&nodes, &k0, &a](int k1, const VectorXd& b) {
    for (int k = k0; k <= k1; ++k) {
      const double t = static_cast<double>(k - k0) / (k1 - k0);
      nodes[static_cast<size_t>(k)] = (1.0 - t) * a + t * b;
    }
    k0 = k1;
    a = b;
  };
  for (const ViaPoint& via : vias) fill(via.node, via.q);
  fill(segments, q1);
  return nodes;
}

// q'(0) from the nodes, second-order one-sided difference.
VectorXd InitialVelocity(const std::vector<VectorXd>& nodes) {
  const double segments = static_cast<double>(nodes.size() - 1);
  if (nodes.size() == 2) return (nodes[1] - nodes[0]) * segments;
  return (-3.0 * nodes[0] + 4.0 * nodes[1] - nodes[2]) * (0.5 * segments);
}

internal::EnergyProblem MakeEnergyProblem(const TargetSolve& c, const VectorXd& target) {
  internal::EnergyProblem problem;
  problem.metric = &c.metric;
  problem.segments = c.problem.nodes;
  problem.q0 = c.problem.q0;
  problem.q1 = target;
  problem.lower = c.lower;
  problem.upper = c.upper;
  problem.vias = c.problem.vias;
  problem.start = c.problem.initial_guess.empty()
                      ? StraightLine(c.problem.q0, target, c.problem.vias, c.problem.nodes)
                      : c.problem.initial_guess;
  problem.start.front() = problem.q0;
  problem.start.back() = problem.q1;
  return problem;
}

// Step 1: the discrete energy minimized to `tol` from problem.start. Newton first when the
// method and the metric allow; Ipopt takes over from Newton's last iterate when a step reaches a
// bound or Newton cannot descend (kAuto). `ipopt_only` continues a solve that a bound already
// handed to Ipopt.
DiscreteSolution SolveDiscrete(const internal::EnergyProblem& problem, double tol,
                               const TwoPointSettings& settings, bool ipopt_only,
                               IterationMonitor* monitor) {
  DiscreteSolution out;
  const bool newton =
      !ipopt_only && settings.method != TwoPointMethod::kIpopt && NewtonPossible(*problem.metric);
  if (settings.method == TwoPointMethod::kNewton && !NewtonPossible(*problem.metric)) {
    out.note = "Newton needs exact second derivatives, which " + problem.metric->Describe() +
               " does not provide: solved by Ipopt with a limited-memory Hessian";
  }
  const auto run_ipopt = [&](const internal::EnergyProblem& from, int max_iterations) {
    internal::IpoptSettings ipopt;
    ipopt.tol = tol;
    ipopt.max_iterations = max_iterations;
    ipopt.monitor = monitor;
    monitor->BeginRun();
    internal::IpoptRun run = internal::SolveEnergyWithIpopt(from, ipopt);
    monitor->EndRun(run.iterations);
    out.ipopt_s += run.seconds;
    out.ipopt_wait_s += run.wait_s;
    out.metric_s += run.callbacks_s;
    return BackendRun(std::move(run));
  };
  if (!newton) {
    out.solver = ipopt_only ? "newton+ipopt" : "ipopt";
    out.run = run_ipopt(problem, std::max(1, settings.max_iterations - monitor->iterations()));
    return out;
  }
  internal::BackendSettings ns;
  ns.tol = tol;
  ns.max_iterations = std::max(0, settings.max_iterations - monitor->iterations());
  ns.monitor = monitor;
  monitor->BeginRun();
  out.run = internal::SolveEnergyWithNewton(problem, ns);
  monitor->EndRun(out.run.iterations);
  out.newton_s = out.run.seconds;
  out.solver = "newton";
  if (out.run.hand_over && settings.method == TwoPointMethod::kAuto) {
    internal::EnergyProblem from = problem;
    from.start = out.run.nodes;
    out.solver = "newton+ipopt";
    out.run = run_ipopt(from, std::max(1, settings.max_iterations - monitor->iterations()));
  }
  return out;
}

// The result of step 2.
struct Polished {
  internal::PolishResult polish;
  bool inside = false;  ///< the exact geodesic stays inside the joint box
  double seconds = 0.0;
};

// Step 2: Newton shooting from the discrete solution's initial velocity.
Polished Polish(const TargetSolve& c, const VectorXd& target, const std::vector<VectorXd>& nodes) {
  GEODESIC_DCHECK(NewtonPossible(c.metric), "the polish needs exact second derivatives");
  const auto t0 = Clock::now();
  Polished out;
  out.polish =
      internal::PolishByShooting(c.metric, c.problem.q0, target, InitialVelocity(nodes),
                                 c.settings.polish_tolerance, c.problem.nodes, c.control.stop);
  out.inside = true;
  for (const VectorXd& q : out.polish.nodes) {
    out.inside =
        out.inside && (q.array() >= c.lower.array()).all() && (q.array() <= c.upper.array()).all();
  }
  out.seconds = Seconds(t0, Clock::now());
  return out;
}

// The discrete solution's fields of the result.
void TakeDiscrete(const DiscreteSolution& d, TwoPointResult* r) {
  r->solver = d.solver;
  r->solver_status = d.run.status;
  r->outcome = d.run.outcome;
  r->message = d.run.message;
  r->constrained = d.run.bound_active;
  r->nodes = d.run.nodes;
  r->timings.newton_s += d.newton_s;
  r->timings.ipopt_s += d.ipopt_s;
  r->timings.ipopt_wait_s += d.ipopt_wait_s;
  r->timings.metric_s += d.metric_s;
}

// Step 3: length and energy. A polished geodesic has constant speed: L = |v0|_g,
// E = ½ |v0|²_g over s in [0, 1]; otherwise the midpoint rule on the nodes.
void Measure(const Metric& metric, const VectorXd& q0, TwoPointResult* r) {
  if (r->polish_succeeded) {
    MetricEval eval;
    eval.Resize(metric.dim(), 0);
    metric.Evaluate(q0, 0, &eval);
    const double speed_sq = r->v0.dot(eval.g * r->v0);
    r->length = std::sqrt(speed_sq);
    r->energy = 0.5 * speed_sq;
    return;
  }
  const int n = metric.dim();
  const int segments = static_cast<int>(r->nodes.size()) - 1;
  VectorXd x(n * (segments + 1));
  for (int k = 0; k <= segments; ++k) x.segment(k * n, n) = r->nodes[static_cast<size_t>(k)];
  internal::DiscreteEnergy energy(metric, segments);
  energy.SetNodes(x);
  r->energy = energy.Energy();
  r->length = energy.Length();
  r->v0 = InitialVelocity(r->nodes);
}

// The answer for one target: steps 1–3.
TwoPointResult SolveTarget(const TargetSolve& c, const VectorXd& target) {
  TwoPointResult r;
  const auto t0 = Clock::now();
  const internal::EnergyProblem problem = MakeEnergyProblem(c, target);
  const TwoPointSettings& settings = c.settings;
  const bool wants_polish = settings.polish && c.problem.vias.empty();
  const bool may_polish = wants_polish && NewtonPossible(c.metric);
  // When the polish can run, the discrete minimizer only needs to be accurate to its own
  // discretization error (the polish finishes the job). If the polish turns out impossible
  // (active bound) or fails, the discrete solve is rerun from there to the full tolerance.
  const double pre_polish_tolerance =
      kPrePolishTolerance * std::min(1.0, static_cast<double>(kPrePolishNodes) / c.problem.nodes);
  const double tol =
      may_polish ? std::max(settings.tolerance, pre_polish_tolerance) : settings.tolerance;
  IterationMonitor monitor(c.control);
  r.timings.setup_s = Seconds(t0, Clock::now());

  if (c.problem.vias.size() == static_cast<size_t>(c.problem.nodes - 1)) {
    // Nothing to optimize: every interior node is a via.
    r.outcome = TwoPointOutcome::kConverged;
    r.solver = "none";
    r.solver_status = "Not_Run_All_Nodes_Fixed";
    r.nodes = problem.start;
    Measure(c.metric, c.problem.q0, &r);
    return r;
  }

  DiscreteSolution discrete = SolveDiscrete(problem, tol, settings, false, &monitor);
  TakeDiscrete(discrete, &r);
  std::string note = discrete.note;
  if (wants_polish && !may_polish) {
    note = "polish skipped: " + c.metric.Describe() +
           " provides no exact second derivatives; the discrete solution is the answer";
  }
  if (may_polish && r.outcome == TwoPointOutcome::kConverged && !r.constrained) {
    Polished p = Polish(c, target, r.nodes);
    r.polished = true;
    r.polish_iterations = p.polish.iterations;
    r.endpoint_residual = p.polish.residual;
    r.timings.polish_s = p.seconds;
    if (p.polish.stop_reason != StopReason::kNone) {
      r.outcome = internal::OutcomeFromStop(p.polish.stop_reason);
      r.message = "polish stopped: " + p.polish.message;
    } else if (p.polish.succeeded && p.inside) {
      r.polish_succeeded = true;
      r.v0 = p.polish.v0;
      r.nodes = std::move(p.polish.nodes);
      r.nodes.front() = c.problem.q0;
      r.nodes.back() = target;
    } else {
      note = p.polish.succeeded
                 ? "polished geodesic leaves the joint limits; kept the discrete solution"
                 : "polish failed: " + p.polish.message;
    }
  }
  // Without a successful polish the discrete answer is the answer: bring it to full tolerance.
  if (!r.polish_succeeded && r.outcome == TwoPointOutcome::kConverged && tol > settings.tolerance) {
    internal::EnergyProblem again = problem;
    again.start = r.nodes;
    discrete = SolveDiscrete(again, settings.tolerance, settings,
                             /*ipopt_only=*/discrete.solver == "newton+ipopt", &monitor);
    TakeDiscrete(discrete, &r);
    if (r.message.empty() && r.constrained) {
      note =
          "a joint bound is active: the discrete solution is the answer (the polish shoots "
          "unconstrained geodesics)";
    }
  }
  if (r.message.empty()) r.message = note;
  r.iterations = monitor.iterations();
  Measure(c.metric, c.problem.q0, &r);
  return r;
}

// Richardson estimate of the node error from a solve at half the nodes: for a second-order rule
// e_N ≈ |q_N − q_{N/2}| / 3 at the common nodes. NaN when N is odd, N < 4 or a via sits on an
// odd node.
double DiscretizationError(const TargetSolve& c, const TwoPointResult& fine) {
  const int n_fine = c.problem.nodes;
  if (n_fine % 2 != 0 || n_fine < 4) return std::numeric_limits<double>::quiet_NaN();
  TwoPointProblem coarse = c.problem;
  coarse.nodes = n_fine / 2;
  coarse.initial_guess.clear();
  for (ViaPoint& via : coarse.vias) {
    if (via.node % 2 != 0) return std::numeric_limits<double>::quiet_NaN();
    via.node /= 2;
  }
  for (int k = 0; k <= coarse.nodes; ++k) {
    coarse.initial_guess.push_back(fine.nodes[2 * static_cast<size_t>(k)]);
  }
  TwoPointSettings settings = c.settings;
  settings.polish = false;
  const SolveControl silent{c.control.stop, {}};
  const TwoPointResult r =
      SolveTarget({c.metric, coarse, settings, c.lower, c.upper, silent}, fine.q1_target);
  if (r.outcome != TwoPointOutcome::kConverged) return std::numeric_limits<double>::quiet_NaN();
  double diff = 0.0;
  for (int k = 0; k <= coarse.nodes; ++k) {
    diff = std::max(diff, (fine.nodes[2 * static_cast<size_t>(k)] - r.nodes[static_cast<size_t>(k)])
                              .lpNorm<Eigen::Infinity>());
  }
  return diff / 3.0;
}

// Targets q1 + 2πk to try. Per periodic unbounded joint, the image with the smallest |Δ| comes
// first; the image on the other side of the circle is tried as well when |Δ| > π/2 (there a
// metric that favours the long way round can make it shorter). One joint is flipped at a time,
// which keeps the number of solves at most n + 1. The goal is reduced modulo 2π in floating
// point first (std::remainder is exact) and the target is q0 + the reduced difference, so that
// no integer arithmetic sees a huge angle and the target carries no cancellation error; k is
// then an int64 (|q1 − q0| <= 2·kMaxCoordinate keeps it below 2^53, exact in a double).
struct WrapCandidate {
  std::vector<std::int64_t> k;
  VectorXd target;
};

std::vector<WrapCandidate> WrapCandidates(const TwoPointProblem& p,
                                          const TwoPointSettings& settings) {
  const int n = static_cast<int>(p.q0.size());
  WrapCandidate base{std::vector<std::int64_t>(static_cast<size_t>(n), 0), p.q1};
  const bool usable =
      settings.try_wraparound && p.limits.has_value() && p.vias.empty() && p.initial_guess.empty();
  std::vector<int> flippable;
  const auto wrapped_target = [&](int i, double reduced, WrapCandidate* c) {
    c->target[i] = p.q0[i] + reduced;
    c->k[static_cast<size_t>(i)] = std::llround((c->target[i] - p.q1[i]) / kTwoPi);
  };
  if (usable) {
    for (int i = 0; i < n; ++i) {
      if (!p.limits->IsPeriodic(i)) continue;
      const double reduced = std::remainder(p.q1[i] - p.q0[i], kTwoPi);  // in [-π, π]
      if (reduced != p.q1[i] - p.q0[i]) wrapped_target(i, reduced, &base);
      if (std::abs(reduced) > 0.5 * std::numbers::pi) flippable.push_back(i);
    }
  }
  std::vector<WrapCandidate> out{base};
  for (int i : flippable) {
    WrapCandidate alt = base;
    const double reduced = base.target[i] - p.q0[i];
    wrapped_target(i, reduced > 0 ? reduced - kTwoPi : reduced + kTwoPi, &alt);
    out.push_back(std::move(alt));
  }
  return out;
}

// An alternative wrap-around image is solved in full only when a cheap coarse solve says that it
// can beat the best length found so far. The long way round often runs through a configuration
// where the metric is singular (the folded 2R arm under the arc-length metric), and a full solve
// there spends its whole iteration cap: ~1.4 s against ~20 ms for the solve that wins.
// The margin is generous because a coarse midpoint-rule length is off by O(h²) either way.
constexpr int kProbeNodes = 16;
constexpr int kProbeMaxIterations = 30;
constexpr double kProbeTolerance = 1e-4;
constexpr double kProbeLengthMargin = 1.1;

bool MayBeShorter(const TargetSolve& c, const VectorXd& target, double best_length) {
  TwoPointProblem probe = c.problem;
  probe.nodes = std::min(c.problem.nodes, kProbeNodes);
  TwoPointSettings settings = c.settings;
  settings.polish = false;
  settings.tolerance = std::max(settings.tolerance, kProbeTolerance);
  settings.max_iterations = std::min(settings.max_iterations, kProbeMaxIterations);
  const SolveControl silent{c.control.stop, {}};
  const TwoPointResult r =
      SolveTarget({c.metric, probe, settings, c.lower, c.upper, silent}, target);
  return r.outcome == TwoPointOutcome::kConverged && r.length < kProbeLengthMargin * best_length;
}

bool IsStop(TwoPointOutcome outcome) {
  return outcome == TwoPointOutcome::kCancelled || outcome == TwoPointOutcome::kDeadline;
}

// The local search: every wrap-around candidate solved from the straight line, and the shortest
// converged answer kept.
std::optional<TwoPointResult> SolveLocal(const TargetSolve& solve) {
  const Metric& metric = solve.metric;
  const TwoPointProblem& p = solve.problem;
  GeometryWorkspace ws;
  std::optional<TwoPointResult> best;
  int starts = 0;
  for (WrapCandidate& candidate : WrapCandidates(p, solve.settings)) {
    const VectorXd& target = candidate.target;
    // A wrapped target must be checked like q1 was: the metric may differ at q1 + 2πk.
    if (target != p.q1 && !CheckPositiveDefinite(metric, target, "q1", &ws).ok()) continue;
    const bool best_converged = best && best->outcome == TwoPointOutcome::kConverged;
    if (best_converged) ++starts;
    if (best_converged && !MayBeShorter(solve, target, best->length)) continue;
    ++starts;
    TwoPointResult r = SolveTarget(solve, target);
    r.q1_target = target;
    r.wrap = std::move(candidate.k);
    const bool better = !best || (r.outcome == TwoPointOutcome::kConverged &&
                                  (!best_converged || r.length < best->length));
    const bool stop = IsStop(r.outcome);
    if (better) best = std::move(r);
    if (stop) break;
  }
  if (!best) return best;
  TwoPointSearchReport& report = best->search;
  report.mode = TwoPointSearch::kLocal;
  report.seed = solve.settings.search_seed;
  report.starts = starts;
  report.polished = best->polished ? 1 : 0;
  if (best->outcome == TwoPointOutcome::kConverged) {
    FoundGeodesic f;
    f.length = best->length;
    f.wrap = best->wrap;
    f.q1_target = best->q1_target;
    f.v0 = best->v0;
    f.verified = best->polish_succeeded;
    f.endpoint_residual =
        best->polish_succeeded ? best->endpoint_residual : std::numeric_limits<double>::quiet_NaN();
    f.start = "straight";
    report.geodesics.push_back(std::move(f));
    report.geodesics_found = 1;
  }
  return best;
}

// Samples the converged (or not) answer as the problem asks. A converged answer that cannot be
// sampled as asked is the caller's error; an unconverged one keeps its outcome (that is the
// news) and says why it has no samples.
Status SampleAnswer(const Metric& metric, const TwoPointProblem& p, const StopSignal* stop,
                    TwoPointResult* r) {
  if (!p.sampling || r->nodes.empty()) return OkStatus();
  const auto t0 = Clock::now();
  StatusOr<TimedPath> timed = SampleTwoPoint(metric, *r, p.q0, p.time_scaling, *p.sampling, stop);
  r->timings.sampling_s = Seconds(t0, Clock::now());
  if (!timed.ok()) {
    if (timed.status().code() == StatusCode::kCancelled ||
        timed.status().code() == StatusCode::kDeadlineExceeded) {
      r->outcome = timed.status().code() == StatusCode::kCancelled ? TwoPointOutcome::kCancelled
                                                                   : TwoPointOutcome::kDeadline;
      r->message = "stopped while sampling";
      return OkStatus();
    }
    if (r->outcome == TwoPointOutcome::kConverged) return timed.status();
    r->message +=
        (r->message.empty() ? "" : "; ") + std::string("not sampled: ") + timed.status().ToString();
    return OkStatus();
  }
  r->samples = std::move(timed->samples);
  r->time_law = std::move(timed->report);
  return OkStatus();
}

}  // namespace

StatusOr<TwoPointResult> TwoPointSolver::Solve(const SolveControl& control) const {
  const auto t_start = Clock::now();
  const Metric& metric = *metric_;
  const TwoPointProblem& p = problem_;
  const int n = metric.dim();
  VectorXd lower = VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  VectorXd upper = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (p.limits) {
    lower = p.limits->lower;
    upper = p.limits->upper;
  }
  const TargetSolve solve{metric, p, settings_, lower, upper, control};

  std::optional<TwoPointResult> best;
  if (settings_.search == TwoPointSearch::kLocal) {
    best = SolveLocal(solve);
  } else {
    const internal::SearchInput in{
        metric,
        p,
        settings_,
        lower,
        upper,
        control,
        [&metric, &lower, &upper](const TwoPointProblem& problem, const TwoPointSettings& settings,
                                  const VectorXd& target, const SolveControl& c) {
          return SolveTarget({metric, problem, settings, lower, upper, c}, target);
        }};
    best = internal::SearchShortest(in);
  }
  if (!best) {
    return FailedPreconditionError("q1", "the metric is not positive definite at any image of q1");
  }
  TwoPointResult result = std::move(*best);

  if (result.outcome == TwoPointOutcome::kConverged && !result.polish_succeeded) {
    result.discretization_error = DiscretizationError(solve, result);
  }
  // Enough samples of the baseline path to draw it (the paper's Fig. 3b): under most metrics its
  // end-effector path is curved.
  if (p.baseline) {
    StatusOr<BaselineResult> baseline =
        JointInterpolationBaseline(metric, p.q0, result.q1_target, kBaselineSamples);
    if (baseline.ok()) result.baseline = std::move(baseline).value();
  }
  if (p.pinv_baseline) {
    PinvBaselineOptions options;
    options.samples = kBaselineSamples;
    options.stop = control.stop;
    result.pinv_baseline = PinvBaselineOrFailure(metric, p.q0, result.q1_target, options);
  }
  result.timings.solve_s = Seconds(t_start, Clock::now());
  GEODESIC_RETURN_IF_ERROR(SampleAnswer(metric, p, control.stop, &result));
  return result;
}

}  // namespace geodesic
