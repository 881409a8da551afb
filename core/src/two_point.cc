// Two-point geodesics: validation, wrap-around candidates, the Ipopt solve of the discrete
// energy, the Newton-shooting polish and the discretization-error estimate.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "geodesic/two_point.h"
#include "two_point_energy_internal.h"
#include "two_point_ipopt_internal.h"
#include "two_point_newton_internal.h"
#include "two_point_polish_internal.h"

namespace geodesic {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Stationarity tolerance before a polish (see SolveCandidate), at N <= kPrePolishNodes. The
// energy gradient at a node is h times the residual of the discrete geodesic equation there, so
// beyond that N the tolerance shrinks like 1/N: otherwise a fine discretization would stop at
// its (straight-line) start and hand the polish a poor guess.
constexpr double kPrePolishTolerance = 1e-4;
constexpr int kPrePolishNodes = 64;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The solve of one target (q1 or one of its wrap-around images).
struct Candidate {
  VectorXd target;
  std::vector<int> wrap;
  TwoPointResult result;
};

TwoPointOutcome OutcomeFromIpopt(const internal::IpoptRun& run) {
  switch (run.status) {
    case 0:  // Solve_Succeeded
    case 1:  // Solved_To_Acceptable_Level
      return TwoPointOutcome::kConverged;
    case -1:  // Maximum_Iterations_Exceeded
    case -4:  // Maximum_CpuTime_Exceeded
      return TwoPointOutcome::kIterationLimit;
    case 2:    // Infeasible_Problem_Detected
    case -10:  // Not_Enough_Degrees_Of_Freedom
      return TwoPointOutcome::kInfeasible;
    case 5:  // User_Requested_Stop
      return run.stop_reason == StopReason::kDeadline ? TwoPointOutcome::kDeadline
                                                      : TwoPointOutcome::kCancelled;
    default:
      return TwoPointOutcome::kNumericalFailure;
  }
}

TwoPointOutcome OutcomeFromStop(StopReason reason) {
  return reason == StopReason::kDeadline ? TwoPointOutcome::kDeadline : TwoPointOutcome::kCancelled;
}

TwoPointOutcome OutcomeFromNewton(const internal::NewtonRun& run) {
  switch (run.status) {
    case internal::NewtonStatus::kConverged:
      return TwoPointOutcome::kConverged;
    case internal::NewtonStatus::kIterationLimit:
      return TwoPointOutcome::kIterationLimit;
    case internal::NewtonStatus::kStopped:
      return OutcomeFromStop(run.stop_reason);
    case internal::NewtonStatus::kBlocked:
    case internal::NewtonStatus::kFailed:
      break;
  }
  return TwoPointOutcome::kNumericalFailure;
}

// Nodes of the joint-space straight line q0 -> q1, through the vias when there are any.
std::vector<VectorXd> StraightLine(const VectorXd& q0, const VectorXd& q1,
                                   const std::vector<ViaPoint>& vias, int segments) {
  std::vector<VectorXd> nodes(static_cast<size_t>(segments + 1));
  int k0 = 0;
  VectorXd a = q0;
  auto fill = [&](int k1, const VectorXd& b) {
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

void FillDiscreteMeasures(const Metric& metric, TwoPointResult* r) {
  const int n = metric.dim();
  const int segments = static_cast<int>(r->nodes.size()) - 1;
  VectorXd x(n * (segments + 1));
  for (int k = 0; k <= segments; ++k) x.segment(k * n, n) = r->nodes[static_cast<size_t>(k)];
  internal::DiscreteEnergy energy(metric, segments);
  energy.SetNodes(x);
  r->energy = energy.Energy();
  r->length = energy.Length();
}

// Ipopt on the discrete energy, then (when allowed) the polish, for one target.
TwoPointResult SolveCandidate(const Metric& metric, const VectorXd& q0, const VectorXd& q1,
                              const TwoPointOptions& options, const VectorXd& lower,
                              const VectorXd& upper, const ProgressCallback& progress) {
  TwoPointResult r;
  const auto t0 = Clock::now();
  internal::EnergyProblem problem;
  problem.metric = &metric;
  problem.segments = options.nodes;
  problem.q0 = q0;
  problem.q1 = q1;
  problem.lower = lower;
  problem.upper = upper;
  problem.vias = options.vias;
  problem.start = options.initial_guess.empty() ? StraightLine(q0, q1, options.vias, options.nodes)
                                                : options.initial_guess;
  problem.start.front() = q0;
  problem.start.back() = q1;
  internal::IpoptSettings settings;
  // When the polish can run, the discrete minimizer only needs to be accurate to its own
  // discretization error (the polish finishes the job): Ipopt stops earlier. If the polish turns
  // out impossible (active bound) or fails, Ipopt is rerun from there to the full tolerance.
  const bool may_polish = options.polish && options.vias.empty();
  const double pre_polish_tolerance =
      kPrePolishTolerance * std::min(1.0, static_cast<double>(kPrePolishNodes) / options.nodes);
  settings.tol = may_polish ? std::max(options.tolerance, pre_polish_tolerance) : options.tolerance;
  settings.max_iterations = options.max_iterations;
  settings.stop = options.stop;
  settings.progress = &progress;
  r.timings.setup_s = Seconds(t0, Clock::now());

  auto run_ipopt = [&](double tol) {
    settings.tol = tol;
    const internal::IpoptRun run = internal::SolveEnergyWithIpopt(problem, settings);
    r.timings.ipopt_s += run.ipopt_s;
    r.timings.ipopt_wait_s += run.wait_s;
    r.timings.metric_s += run.callbacks_s;
    r.ipopt_status = run.status;
    r.ipopt_status_name = run.status_name;
    r.iterations += run.iterations;
    r.outcome = OutcomeFromIpopt(run);
    r.constrained = run.bound_active;
    if (!run.nodes.empty()) r.nodes = run.nodes;
    r.message = r.outcome == TwoPointOutcome::kConverged
                    ? std::string()
                    : std::string("Ipopt stopped without converging: ") + run.status_name;
  };
  // Newton first (when the metric has exact second derivatives); Ipopt takes over from its last
  // iterate when a step reaches a bound or Newton cannot descend.
  const bool newton = options.method != TwoPointMethod::kIpopt && metric.max_order() >= 2;
  auto run_solver = [&](double tol) {
    settings.first_iteration = r.iterations;
    settings.continued = !r.solver.empty();
    // Once a bound has stopped Newton, a rerun (to full tolerance) starts on that bound: Ipopt.
    if (!newton || r.solver == "newton+ipopt") {
      if (r.solver.empty()) r.solver = "ipopt";
      run_ipopt(tol);
      return;
    }
    internal::NewtonSettings ns = settings;  // the settings both back ends share
    ns.tol = tol;
    ns.max_iterations = std::max(0, options.max_iterations - r.iterations);
    const internal::NewtonRun run = internal::SolveEnergyWithNewton(problem, ns);
    r.timings.newton_s += run.seconds;
    r.iterations += run.iterations;
    r.nodes = run.nodes;
    const bool hand_over = run.status == internal::NewtonStatus::kBlocked ||
                           run.status == internal::NewtonStatus::kFailed;
    if (hand_over && options.method == TwoPointMethod::kAuto) {
      r.solver = "newton+ipopt";
      problem.start = run.nodes;
      settings.first_iteration = r.iterations;
      settings.continued = true;
      settings.max_iterations = std::max(1, options.max_iterations - r.iterations);
      run_ipopt(tol);
      return;
    }
    r.solver = "newton";
    r.ipopt_status = 0;
    r.ipopt_status_name = internal::NewtonStatusName(run.status);
    r.constrained = false;
    r.outcome = OutcomeFromNewton(run);
    // A converged run's message, if any, notes a round-off floor.
    r.message = r.outcome == TwoPointOutcome::kConverged
                    ? run.message
                    : "Newton stopped without converging: " + run.message;
  };
  r.nodes = problem.start;
  const bool all_fixed = options.vias.size() == static_cast<size_t>(options.nodes - 1);
  if (all_fixed) {
    // Nothing to optimize: every interior node is a via.
    r.outcome = TwoPointOutcome::kConverged;
    r.ipopt_status_name = "Not_Run_All_Nodes_Fixed";
  } else {
    run_solver(settings.tol);
  }

  if (may_polish && r.outcome == TwoPointOutcome::kConverged && !r.constrained) {
    const auto tp = Clock::now();
    internal::PolishResult p =
        internal::PolishByShooting(metric, q0, q1, InitialVelocity(r.nodes),
                                   options.polish_tolerance, options.nodes, options.stop);
    r.polished = true;
    r.polish_iterations = p.iterations;
    r.endpoint_residual = p.residual;
    if (p.stop_reason != StopReason::kNone) {
      r.outcome = OutcomeFromStop(p.stop_reason);
      r.message = "polish stopped: " + p.message;
    } else if (p.succeeded) {
      // The exact geodesic must also respect the bounds the discrete one did.
      bool inside = true;
      for (const VectorXd& q : p.nodes) {
        inside = inside && (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
      }
      if (inside) {
        r.polish_succeeded = true;
        r.v0 = p.v0;
        r.nodes = std::move(p.nodes);
        r.nodes.front() = q0;
        r.nodes.back() = q1;
      } else {
        r.message = "polished geodesic leaves the joint limits; kept the discrete solution";
      }
    } else {
      r.message = "polish failed: " + p.message;
    }
    r.timings.polish_s = Seconds(tp, Clock::now());
  }
  // Without a successful polish the discrete answer is the answer: bring it to full tolerance.
  if (!r.polish_succeeded && r.outcome == TwoPointOutcome::kConverged && !all_fixed &&
      settings.tol > options.tolerance) {
    const std::string polish_message = r.message;
    problem.start = r.nodes;
    run_solver(options.tolerance);
    if (r.message.empty() && r.constrained) {
      r.message =
          "a joint bound is active: the discrete solution is the answer (the polish "
          "shoots unconstrained geodesics)";
    } else if (r.message.empty()) {
      r.message = polish_message;
    }
  }

  if (r.polish_succeeded) {
    // Constant speed along a geodesic: L = |v0|_g, E = ½ |v0|²_g over s in [0, 1].
    MetricEval eval;
    eval.Resize(metric.dim(), 0);
    metric.Evaluate(q0, 0, &eval);
    const double speed_sq = r.v0.dot(eval.g * r.v0);
    r.length = std::sqrt(speed_sq);
    r.energy = 0.5 * speed_sq;
  } else {
    FillDiscreteMeasures(metric, &r);
    r.v0 = InitialVelocity(r.nodes);
  }
  return r;
}

// Richardson estimate of the node error from a solve at half the nodes: for a second-order rule
// e_N ≈ |q_N − q_{N/2}| / 3 at the common nodes. NaN when N is odd, N < 4 or a via sits on an
// odd node.
double DiscretizationError(const Metric& metric, const TwoPointResult& fine, const VectorXd& q0,
                           const TwoPointOptions& options, const VectorXd& lower,
                           const VectorXd& upper) {
  const int n_fine = options.nodes;
  if (n_fine % 2 != 0 || n_fine < 4) return std::numeric_limits<double>::quiet_NaN();
  TwoPointOptions coarse = options;
  coarse.nodes = n_fine / 2;
  coarse.polish = false;
  coarse.initial_guess.clear();
  for (ViaPoint& via : coarse.vias) {
    if (via.node % 2 != 0) return std::numeric_limits<double>::quiet_NaN();
    via.node /= 2;
  }
  for (int k = 0; k <= coarse.nodes; ++k) {
    coarse.initial_guess.push_back(fine.nodes[static_cast<size_t>(2 * k)]);
  }
  const TwoPointResult c =
      SolveCandidate(metric, q0, fine.q1_target, coarse, lower, upper, ProgressCallback{});
  if (c.outcome != TwoPointOutcome::kConverged) return std::numeric_limits<double>::quiet_NaN();
  double diff = 0.0;
  for (int k = 0; k <= coarse.nodes; ++k) {
    diff = std::max(diff, (fine.nodes[static_cast<size_t>(2 * k)] - c.nodes[static_cast<size_t>(k)])
                              .lpNorm<Eigen::Infinity>());
  }
  return diff / 3.0;
}

// Targets q1 + 2πk to try. Per periodic unbounded joint, the image with the smallest |Δ| comes
// first; the image on the other side of the circle is tried as well when |Δ| > π/2 (there a
// metric that favours the long way round can make it shorter). One joint is flipped at a time,
// which keeps the number of solves at most n + 1.
std::vector<std::vector<int>> WrapCandidates(const VectorXd& q0, const VectorXd& q1,
                                             const TwoPointOptions& options) {
  const int n = static_cast<int>(q0.size());
  std::vector<int> base(static_cast<size_t>(n), 0);
  std::vector<std::vector<int>> out;
  const bool usable = options.try_wraparound && options.limits.has_value() &&
                      options.vias.empty() && options.initial_guess.empty();
  std::vector<int> flippable;
  if (usable) {
    for (int i = 0; i < n; ++i) {
      const bool periodic = static_cast<size_t>(i) < options.limits->periodic.size() &&
                            options.limits->periodic[static_cast<size_t>(i)] &&
                            !options.limits->IsBounded(i);
      if (!periodic) continue;
      const double delta = q1[i] - q0[i];
      const int k = static_cast<int>(-std::round(delta / kTwoPi));
      base[static_cast<size_t>(i)] = k;
      const double wrapped = delta + kTwoPi * k;
      if (std::abs(wrapped) > 0.5 * std::numbers::pi) flippable.push_back(i);
    }
  }
  out.push_back(base);
  for (int i : flippable) {
    std::vector<int> alt = base;
    const double wrapped = q1[i] - q0[i] + kTwoPi * base[static_cast<size_t>(i)];
    alt[static_cast<size_t>(i)] += wrapped > 0 ? -1 : 1;
    out.push_back(alt);
  }
  return out;
}

// An alternative wrap-around image is solved in full only when a cheap coarse solve says that it
// can beat the best length found so far. The long way round often runs through a configuration
// where the metric is singular (the folded 2R arm under the arc-length metric), and a full solve
// there spends its whole iteration cap: ~1.4 s against ~20 ms for the solve that wins.
// The margin is generous because a coarse midpoint-rule length is off by O(h²) either way.
constexpr int kProbeNodes = 16;
constexpr int kBaselineSamples = 101;
constexpr int kProbeMaxIterations = 30;
constexpr double kProbeTolerance = 1e-4;
constexpr double kProbeLengthMargin = 1.1;

bool MayBeShorter(const Metric& metric, const VectorXd& q0, const VectorXd& target,
                  const TwoPointOptions& options, const VectorXd& lower, const VectorXd& upper,
                  double best_length) {
  TwoPointOptions probe = options;
  probe.nodes = std::min(options.nodes, kProbeNodes);
  probe.polish = false;
  probe.tolerance = std::max(options.tolerance, kProbeTolerance);
  probe.max_iterations = std::min(options.max_iterations, kProbeMaxIterations);
  const TwoPointResult r =
      SolveCandidate(metric, q0, target, probe, lower, upper, ProgressCallback{});
  return r.outcome == TwoPointOutcome::kConverged && r.length < kProbeLengthMargin * best_length;
}

}  // namespace

StatusOr<TwoPointResult> SolveTwoPoint(const Metric& metric, const VectorRef& q0_in,
                                       const VectorRef& q1_in, const TwoPointOptions& options,
                                       const ProgressCallback& progress) {
  const auto t_start = Clock::now();
  const int n = metric.dim();
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0_in, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q1_in, "q1"));
  GEODESIC_RETURN_IF_ERROR(options.Validate(n));
  const VectorXd q0 = q0_in, q1 = q1_in;
  VectorXd lower = VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  VectorXd upper = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (options.limits) {
    GEODESIC_RETURN_IF_ERROR(options.limits->Contains(q0, "q0"));
    GEODESIC_RETURN_IF_ERROR(options.limits->Contains(q1, "q1"));
    if (options.limits->lower.size() == n) lower = options.limits->lower;
    if (options.limits->upper.size() == n) upper = options.limits->upper;
  }
  if (!options.initial_guess.empty()) {
    const double scale =
        1e-9 * (1.0 + std::max(q0.lpNorm<Eigen::Infinity>(), q1.lpNorm<Eigen::Infinity>()));
    if ((options.initial_guess.front() - q0).lpNorm<Eigen::Infinity>() > scale) {
      return InvalidArgumentError("options.initial_guess[0]", "must equal q0");
    }
    if ((options.initial_guess.back() - q1).lpNorm<Eigen::Infinity>() > scale) {
      return InvalidArgumentError("options.initial_guess[" + std::to_string(options.nodes) + "]",
                                  "must equal q1");
    }
  }
  GeometryWorkspace ws;
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, q0, "q0", &ws));
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, q1, "q1", &ws));

  // Solve every candidate target and keep the shortest converged one.
  std::optional<Candidate> best;
  for (const std::vector<int>& wrap : WrapCandidates(q0, q1, options)) {
    Candidate c;
    c.wrap = wrap;
    c.target = q1;
    for (int i = 0; i < n; ++i) c.target[i] += kTwoPi * wrap[static_cast<size_t>(i)];
    // A wrapped target must be checked like q1 was: the metric may differ at q1 + 2πk.
    if (c.target != q1 && !CheckPositiveDefinite(metric, c.target, "q1", &ws).ok()) continue;
    if (best && best->result.outcome == TwoPointOutcome::kConverged &&
        !MayBeShorter(metric, q0, c.target, options, lower, upper, best->result.length)) {
      continue;
    }
    c.result = SolveCandidate(metric, q0, c.target, options, lower, upper, progress);
    c.result.q1_target = c.target;
    c.result.wrap = c.wrap;
    const TwoPointOutcome outcome = c.result.outcome;
    const bool better = !best || (outcome == TwoPointOutcome::kConverged &&
                                  (best->result.outcome != TwoPointOutcome::kConverged ||
                                   c.result.length < best->result.length));
    if (better) best = std::move(c);
    if (outcome == TwoPointOutcome::kCancelled || outcome == TwoPointOutcome::kDeadline) break;
  }
  if (!best) {
    return FailedPreconditionError("q1", "the metric is not positive definite at any image of q1");
  }
  TwoPointResult result = std::move(best->result);

  if (result.outcome == TwoPointOutcome::kConverged && !result.polish_succeeded) {
    result.discretization_error = DiscretizationError(metric, result, q0, options, lower, upper);
  }
  // Enough samples of the baseline path to draw it (the paper's Fig. 3b): under most metrics its
  // end-effector path is curved.
  StatusOr<BaselineResult> baseline =
      JointInterpolationBaseline(metric, q0, result.q1_target, nullptr, kBaselineSamples);
  if (baseline.ok()) result.baseline = std::move(baseline).value();
  result.timings.total_s = Seconds(t_start, Clock::now());
  return result;
}

}  // namespace geodesic
