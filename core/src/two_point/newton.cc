// Newton back end of the two-point solver; see two_point_newton_internal.h.

#include "two_point/newton.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "common/check.h"
#include "common/clock.h"
#include "common/format.h"
#include "two_point/energy.h"

namespace geodesic::internal {
namespace {

constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr int kMaxShifts = 30;
// Relative size of the first shift, and its growth per failed factorization.
constexpr double kFirstShift = 1e-10;
constexpr double kShiftGrowth = 10.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();
// A Newton correction this small relative to the nodes is below their resolution.
constexpr double kRoundOffStep = 16.0 * kEps;
// Round-off floor of the gradient (see the loop): this many iterations without halving the best
// gradient, each changing the energy by at most kFloorEnergyUlps ulps, end the run; converged if
// the floor is within kFloorAcceptFactor of the tolerance or below kFloorAcceptAbsolute.
constexpr int kFloorStalls = 3;
constexpr double kFloorEnergyUlps = 1e3;
constexpr double kFloorAcceptFactor = 100.0;
constexpr double kFloorAcceptAbsolute = 1e-8;

std::string FormatShort(double v) { return FormatDouble(v, 3); }

enum class NewtonStatus {
  kConverged,
  kIterationLimit,
  kStopped,  ///< the stop signal fired
  kBlocked,  ///< a step would leave the joint box: continue with Ipopt
  kFailed,   ///< no descent possible (non-finite values, line search failure)
};

const char* NewtonStatusName(NewtonStatus status) {
  switch (status) {
    case NewtonStatus::kConverged:
      return "Newton_Converged";
    case NewtonStatus::kIterationLimit:
      return "Newton_Maximum_Iterations_Exceeded";
    case NewtonStatus::kStopped:
      return "Newton_User_Requested_Stop";
    case NewtonStatus::kBlocked:
      return "Newton_Blocked_By_Bound";
    case NewtonStatus::kFailed:
      return "Newton_Failed";
  }
  return "Newton_Unknown";
}

TwoPointOutcome OutcomeOf(NewtonStatus status, StopReason stop) {
  switch (status) {
    case NewtonStatus::kConverged:
      return TwoPointOutcome::kConverged;
    case NewtonStatus::kIterationLimit:
      return TwoPointOutcome::kIterationLimit;
    case NewtonStatus::kStopped:
      return OutcomeFromStop(stop);
    case NewtonStatus::kBlocked:
    case NewtonStatus::kFailed:
      break;
  }
  return TwoPointOutcome::kNumericalFailure;
}

// Block LDLᵀ (block Thomas) solver for the symmetric block-tridiagonal Hessian over the interior
// nodes 1..m (m = segments - 1). Fixed nodes (vias) get an identity block and no coupling, which
// eliminates them. Storage is allocated once per solve.
class BlockTridiagonalSolver {
 public:
  BlockTridiagonalSolver(int n, int m)
      : n_(n), m_(m), pivots_(static_cast<size_t>(m)), coupling_(static_cast<size_t>(m)) {
    // (Default-constructed in place: copying an LLT that has not computed anything copies its
    // uninitialized status, which UBSan rejects.)
    for (auto& b : coupling_) b.setZero(n, n);
    work_.resize(n, n);
    scratch_.resize(n, n);
    z_.resize(n * m);
    rhs_.resize(n);
  }

  /// Factors H + shift·I. hessian[k] holds the blocks of segment k (nodes k, k+1); fixed[k] marks
  /// pinned nodes (index 0..segments). False when some pivot block is not positive definite.
  bool Factor(const std::vector<SegmentHessian>& hessian, const std::vector<char>& fixed,
              double shift) {
    for (int i = 0; i < m_; ++i) {
      const int node = i + 1;
      const size_t s = static_cast<size_t>(i);
      if (fixed[static_cast<size_t>(node)]) {
        work_.setIdentity();
      } else {
        work_ = hessian[s].bb + hessian[s + 1].aa;
        work_.diagonal().array() += shift;
      }
      // Coupling of this node (rows) with the previous interior node (columns): segment i.
      const bool coupled =
          i > 0 && !fixed[static_cast<size_t>(node)] && !fixed[static_cast<size_t>(node - 1)];
      if (coupled) {
        coupling_[s] = hessian[s].ba;
        // C_i = H_ii − B C_{i−1}⁻¹ Bᵀ
        scratch_ = coupling_[s].transpose();
        pivots_[s - 1].solveInPlace(scratch_);
        work_.noalias() -= coupling_[s] * scratch_;
      } else {
        coupling_[s].setZero();
      }
      pivots_[s].compute(work_);
      if (pivots_[s].info() != Eigen::Success) return false;
    }
    return true;
  }

  /// Solves (H + shift·I) p = r for the interior nodes, in place (r and p stacked, m·n).
  void Solve(Eigen::Ref<Eigen::VectorXd> rp) {
    for (int i = 0; i < m_; ++i) {
      z_.segment(i * n_, n_) = rp.segment(i * n_, n_);
      if (i > 0) {
        rhs_ = z_.segment((i - 1) * n_, n_);
        pivots_[i - 1].solveInPlace(rhs_);
        z_.segment(i * n_, n_).noalias() -= coupling_[i] * rhs_;
      }
    }
    for (int i = m_ - 1; i >= 0; --i) {
      rhs_ = z_.segment(i * n_, n_);
      if (i + 1 < m_) rhs_.noalias() -= coupling_[i + 1].transpose() * rp.segment((i + 1) * n_, n_);
      pivots_[i].solveInPlace(rhs_);
      rp.segment(i * n_, n_) = rhs_;
    }
  }

 private:
  int n_, m_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> pivots_;
  std::vector<Eigen::MatrixXd> coupling_;  ///< coupling_[i]: rows node i+1, columns node i
  Eigen::MatrixXd work_, scratch_;
  Eigen::VectorXd z_, rhs_;
};

bool InsideBox(const Eigen::VectorXd& x, const EnergyProblem& p, int n) {
  for (Eigen::Index v = 0; v < x.size(); ++v) {
    const int joint = static_cast<int>(v % n);
    if (x[v] < p.lower[joint] || x[v] > p.upper[joint]) return false;
  }
  return true;
}

}  // namespace

BackendRun SolveEnergyWithNewton(const EnergyProblem& p, const BackendSettings& settings) {
  GEODESIC_DCHECK(settings.monitor != nullptr, "every back-end run reports to a monitor");
  const auto t0 = Clock::now();
  BackendRun run;
  IterationMonitor& monitor = *settings.monitor;
  const int n = p.metric->dim();
  const int segments = p.segments;
  const int m = segments - 1;
  // Pinned nodes: the two ends and the vias.
  std::vector<char> fixed(static_cast<size_t>(segments + 1), 0);
  for (size_t k = 0; k < fixed.size(); ++k) fixed[k] = k == 0 || k + 1 == fixed.size();
  for (const ViaPoint& via : p.vias) fixed[static_cast<size_t>(via.node)] = 1;

  Eigen::VectorXd x((segments + 1) * n);
  for (int k = 0; k <= segments; ++k) x.segment(k * n, n) = p.start[static_cast<size_t>(k)];
  for (const ViaPoint& via : p.vias) x.segment(via.node * n, n) = via.q;
  x.head(n) = p.q0;
  x.tail(n) = p.q1;

  DiscreteEnergy energy(*p.metric, segments);
  BlockTridiagonalSolver solver(n, m);
  Eigen::VectorXd grad, step(m * n), trial = x;
  energy.SetNodes(x);
  energy.Prefetch(2);
  double e = energy.Energy();

  StopReason stop = StopReason::kNone;
  auto finish = [&](NewtonStatus status, std::string message) {
    run.outcome = OutcomeOf(status, stop);
    run.status = NewtonStatusName(status);
    run.message = status == NewtonStatus::kConverged
                      ? std::move(message)  // a note, e.g. a round-off floor
                      : "Newton stopped without converging: " + message;
    run.hand_over = status == NewtonStatus::kBlocked || status == NewtonStatus::kFailed;
    run.nodes.resize(static_cast<size_t>(segments + 1));
    for (int k = 0; k <= segments; ++k) run.nodes[static_cast<size_t>(k)] = x.segment(k * n, n);
    run.seconds = SecondsSince(t0);
    return run;
  };

  double best_gnorm = std::numeric_limits<double>::infinity(), e_previous = e;
  int stalls = 0;
  for (int iter = 0;; ++iter) {
    energy.Gradient(&grad);
    for (int k = 0; k <= segments; ++k) {
      if (fixed[static_cast<size_t>(k)]) grad.segment(k * n, n).setZero();
    }
    const double gnorm = grad.lpNorm<Eigen::Infinity>();
    run.iterations = iter;
    stop = monitor.Iteration(iter, e, 0.0, gnorm);
    if (stop != StopReason::kNone) return finish(NewtonStatus::kStopped, "stopped");
    if (!std::isfinite(e) || !std::isfinite(gnorm)) {
      return finish(NewtonStatus::kFailed, "non-finite energy or gradient");
    }
    if (gnorm <= settings.tol) return finish(NewtonStatus::kConverged, "");
    // The round-off floor: the gradient is a sum of terms (g d)/h whose rounding grows like N, so
    // at large N a tight tolerance may lie below what the arithmetic resolves (~2e-10 at
    // N = 60000 here). There Newton stops improving while the energy no longer changes
    // measurably; a floor this close to the tolerance counts as converged, and says so.
    if (gnorm < 0.5 * best_gnorm) {
      best_gnorm = gnorm;
      stalls = 0;
    } else if (iter > 0 && std::abs(e - e_previous) <= kFloorEnergyUlps * kEps * std::abs(e)) {
      ++stalls;
    }
    e_previous = e;
    if (stalls >= kFloorStalls) {
      const std::string floor = "gradient max-norm stalls at " + FormatShort(gnorm) +
                                " (round-off floor at N = " + std::to_string(segments) +
                                "), tolerance " + FormatShort(settings.tol);
      if (gnorm <= std::max(kFloorAcceptFactor * settings.tol, kFloorAcceptAbsolute)) {
        return finish(NewtonStatus::kConverged, floor);
      }
      return finish(NewtonStatus::kFailed, floor);
    }
    if (iter >= settings.max_iterations) {
      return finish(NewtonStatus::kIterationLimit, "gradient max-norm " + FormatShort(gnorm) +
                                                       " after " + std::to_string(iter) +
                                                       " Newton iterations");
    }

    // Newton direction with the smallest shift that makes the Hessian positive definite.
    const std::vector<SegmentHessian>& hessian = energy.Hessian();
    double scale = 0.0;
    for (const SegmentHessian& s : hessian) {
      scale = std::max(
          {scale, s.aa.diagonal().cwiseAbs().maxCoeff(), s.bb.diagonal().cwiseAbs().maxCoeff()});
    }
    if (!std::isfinite(scale)) return finish(NewtonStatus::kFailed, "non-finite Hessian");
    double shift = 0.0;
    bool factored = solver.Factor(hessian, fixed, shift);
    for (int attempt = 0; !factored && attempt < kMaxShifts; ++attempt) {
      shift = shift == 0.0 ? kFirstShift * scale : shift * kShiftGrowth;
      factored = solver.Factor(hessian, fixed, shift);
    }
    if (!factored) return finish(NewtonStatus::kFailed, "Hessian could not be made definite");
    step = -grad.segment(n, m * n);
    solver.Solve(step);
    if (!step.allFinite()) return finish(NewtonStatus::kFailed, "non-finite Newton step");
    const double step_norm = step.lpNorm<Eigen::Infinity>();
    if (shift == 0.0 && step_norm <= kRoundOffStep * (1.0 + x.lpNorm<Eigen::Infinity>())) {
      return finish(NewtonStatus::kConverged, "");  // round-off floor of the gradient
    }

    // Armijo backtracking; near a minimizer the full step is taken.
    const double slope = grad.segment(n, m * n).dot(step);
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < kMaxBacktracks && !accepted; ++ls, alpha *= 0.5) {
      trial.segment(n, m * n) = x.segment(n, m * n) + alpha * step;
      if (!InsideBox(trial, p, n)) {
        return finish(NewtonStatus::kBlocked, "a Newton step reaches a joint bound");
      }
      energy.SetNodes(trial);
      if (alpha == 1.0) energy.Prefetch(2);  // usually accepted: evaluate f, ∇f, ∇²f at once
      const double e_trial = energy.Energy();
      if (!std::isfinite(e_trial)) continue;
      // Below the resolution of e the decrease cannot be measured: accept a full step there.
      const bool unmeasurable = alpha == 1.0 && -slope <= 64.0 * kEps * std::abs(e);
      if (e_trial <= e + kArmijo * alpha * slope || unmeasurable) {
        accepted = true;
        x.swap(trial);
        e = e_trial;
      }
    }
    // (trial now holds the previous iterate; the pinned nodes, which no step moves, agree.)
    if (!accepted) return finish(NewtonStatus::kFailed, "line search found no decrease");
  }
}

}  // namespace geodesic::internal
