#pragma once
// The contract between the two-point solver and its back ends (Newton in newton.h, Ipopt in
// ipopt.h): the discrete problem they minimize, what they are told, what they report, and the
// one helper that numbers their iterations for progress and checks the stop signal.
//
// Each back end maps its own status onto TwoPointOutcome; the solver never interprets a back
// end's status codes.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/stop.h"
#include "geodesic/two_point.h"

namespace geodesic::internal {

/// The NLP: minimize the midpoint-rule energy over the interior nodes 1..segments-1.
struct EnergyProblem {
  const Metric* metric = nullptr;
  int segments = 0;
  Eigen::VectorXd q0, q1;
  /// Per-joint bounds (dim n), ±infinity when unbounded. Applied to every interior node.
  Eigen::VectorXd lower, upper;
  std::vector<ViaPoint> vias;  ///< pinned nodes (fixed variables)
  /// Starting point: segments+1 nodes, first q0 and last q1.
  std::vector<Eigen::VectorXd> start;
};

/// Numbers iterations across the back-end runs of one solve (a Newton run continued by Ipopt
/// counts on), reports them to the caller's progress callback and checks the stop signal. One
/// per solve target; not thread-safe.
class IterationMonitor {
 public:
  explicit IterationMonitor(const SolveControl& control) : control_(control) {}

  /// Starts a back-end run. Every run after the first starts where the previous one stopped
  /// (Newton handing over to Ipopt, a rerun to full tolerance), so its iteration 0 was reported
  /// already and is skipped.
  void BeginRun() {
    continued_ = started_;
    started_ = true;
  }
  /// Iteration `iter` (0 = the start point) of the current run: reports it and returns whether
  /// the stop signal asks to stop.
  StopReason Iteration(int iter, double objective, double inf_pr, double inf_du) const {
    if (control_.progress && !(iter == 0 && continued_)) {
      control_.progress(SolverProgress{first_ + iter, objective, inf_pr, inf_du});
    }
    return control_.stop != nullptr ? control_.stop->Check() : StopReason::kNone;
  }
  /// Ends the current run after `iterations` iterations: later runs number on from there.
  void EndRun(int iterations) { first_ += iterations; }
  /// Iterations of all finished runs.
  int iterations() const { return first_; }
  const StopSignal* stop() const { return control_.stop; }

 private:
  const SolveControl& control_;
  int first_ = 0;
  bool started_ = false;
  bool continued_ = false;
};

/// What a back end is told.
struct BackendSettings {
  double tol = 1e-10;  ///< stationarity: the gradient max-norm when no bound is active
  int max_iterations = 200;
  IterationMonitor* monitor = nullptr;  ///< required
};

/// What every back end reports.
struct BackendRun {
  TwoPointOutcome outcome = TwoPointOutcome::kNumericalFailure;
  std::string status;   ///< the back end's own status name ("Solve_Succeeded", "Newton_Converged")
  std::string message;  ///< why, when not converged; a note (e.g. a round-off floor) otherwise
  int iterations = 0;
  std::vector<Eigen::VectorXd> nodes;  ///< segments+1 nodes of the last iterate
  bool bound_active = false;           ///< some node component sits on a joint bound
  /// Newton only: a bound blocked the run, or no descent was possible; another back end may
  /// continue from `nodes`.
  bool hand_over = false;
  double seconds = 0.0;      ///< wall time of the run (Ipopt: inside OptimizeTNLP)
  double wait_s = 0.0;       ///< Ipopt: waiting for the process-wide lock
  double callbacks_s = 0.0;  ///< Ipopt: in our f/∇f/∇²f callbacks (metric evaluations)
};

/// The outcome for a run that the stop signal ended.
inline TwoPointOutcome OutcomeFromStop(StopReason reason) {
  return reason == StopReason::kDeadline ? TwoPointOutcome::kDeadline : TwoPointOutcome::kCancelled;
}

}  // namespace geodesic::internal
