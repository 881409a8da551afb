// Ipopt back end of the two-point solver; see two_point_ipopt_internal.h.

#include "two_point/ipopt.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <optional>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "common/check.h"
#include "common/clock.h"
#include "two_point/energy.h"

namespace geodesic::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Never destroyed: thread-local application holders lock it during their own destruction at
// thread exit, which may come after static destructors of other translation units.
std::timed_mutex& IpoptMutex() {
  static auto* mutex = new std::timed_mutex;
  return *mutex;
}

// How often a solve waiting for the Ipopt lock checks its stop signal: a queue of waiting
// solves must stop at once (a server shutting down, a client leaving), not one by one as each
// gets the lock and reaches its first iteration.
constexpr auto kLockPoll = std::chrono::milliseconds(2);

Ipopt::SmartPtr<Ipopt::IpoptApplication> NewApplication() {
  // No console journal: Ipopt prints nothing to stdout, whatever the options say.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/false);
  app->RethrowNonIpoptException(false);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Initialize("");  // a bare Initialize() would read ./ipopt.opt
  return app;
}

// Destroys an application under the Ipopt lock: its algorithm owns a MUMPS instance.
void ReleaseApplication(Ipopt::SmartPtr<Ipopt::IpoptApplication>* app) {
  if (Ipopt::IsNull(*app)) return;
  std::lock_guard<std::timed_mutex> lock(IpoptMutex());
  *app = nullptr;
}

// IpoptApplications kept per thread and reused across solves. Constructing one registers several
// hundred options, and each OptimizeTNLP builds a new algorithm with a new MUMPS instance; when
// a problem has the same structure as an earlier one, ReOptimizeTNLP on that application reuses
// all of it. Two slots, because an unpolished solve alternates between N and N/2 nodes (the
// discretization-error estimate).
class ThreadCache {
 public:
  struct Slot {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
    Ipopt::SmartPtr<Ipopt::TNLP> nlp;  ///< the NLP of the last completed solve, or null
    std::string key;                   ///< its structure key
    long last_use = 0;
  };

  ~ThreadCache() {
    for (Slot& slot : slots_) {
      slot.nlp = nullptr;
      ReleaseApplication(&slot.app);
    }
  }

  /// The slot whose last NLP has this structure, else the least recently used one (its NLP
  /// cleared).
  Slot& Acquire(const std::string& key) {
    Slot* chosen = nullptr;
    for (Slot& slot : slots_) {
      if (Ipopt::IsValid(slot.nlp) && slot.key == key) chosen = &slot;
    }
    if (chosen == nullptr) {
      chosen = &slots_[0];
      for (Slot& slot : slots_) {
        if (slot.last_use < chosen->last_use) chosen = &slot;
      }
      chosen->nlp = nullptr;
      chosen->key.clear();
    }
    if (Ipopt::IsNull(chosen->app)) chosen->app = NewApplication();
    chosen->last_use = ++clock_;
    return *chosen;
  }

 private:
  Slot slots_[2];
  long clock_ = 0;
};

// Collects Ipopt's journal output in a string (derivative checker reports).
class StringJournal : public Ipopt::Journal {
 public:
  explicit StringJournal(Ipopt::EJournalLevel level) : Journal("geodesic-string", level) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    text += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[1024];
    va_list copy;
    va_copy(copy, ap);
    const int len = std::vsnprintf(buffer, sizeof(buffer), format, copy);
    va_end(copy);
    if (len < 0) return;
    if (static_cast<size_t>(len) < sizeof(buffer)) {
      text.append(buffer, static_cast<size_t>(len));
    } else {
      std::string big(static_cast<size_t>(len) + 1, '\0');
      std::vsnprintf(big.data(), big.size(), format, ap);
      big.resize(static_cast<size_t>(len));
      text += big;
    }
  }
  void FlushBufferImpl() override {}
};

class EnergyNlp : public Ipopt::TNLP {
 public:
  EnergyNlp(const EnergyProblem& problem, const IpoptSettings& settings, IpoptRun* run) {
    Bind(problem, settings, run);
  }

  // Points the NLP at a new problem of the same structure (see StructureKey) for ReOptimizeTNLP.
  void Bind(const EnergyProblem& problem, const IpoptSettings& settings, IpoptRun* run) {
    p_ = &problem;
    s_ = &settings;
    run_ = run;
    n_ = problem.metric->dim();
    interior_ = problem.segments - 1;
    energy_.emplace(*problem.metric, problem.segments);
    full_.resize((p_->segments + 1) * n_);
    full_.head(n_) = p_->q0;
    full_.tail(n_) = p_->q1;
    fixed_.assign(static_cast<size_t>(p_->segments + 1), nullptr);
    for (const ViaPoint& via : p_->vias) fixed_[static_cast<size_t>(via.node)] = &via.q;
    initialized_ = false;
    stop_reason_ = StopReason::kNone;
  }

  // Problems with equal keys have the same Ipopt structure: sizes, Hessian pattern, which
  // variables are fixed and which bounds are finite.
  static std::string StructureKey(const EnergyProblem& p) {
    std::string key = std::to_string(p.metric->dim()) + "/" + std::to_string(p.segments) + "/" +
                      (p.metric->max_order() >= 2 ? "h" : "l");
    for (Eigen::Index i = 0; i < p.lower.size(); ++i) {
      key += std::isfinite(p.lower[i]) ? 'L' : '-';
      key += std::isfinite(p.upper[i]) ? 'U' : '-';
    }
    for (const ViaPoint& via : p.vias) key += "/" + std::to_string(via.node);
    return key;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = interior_ * n_;
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = interior_ * n_ * (n_ + 1) / 2 + std::max(0, interior_ - 1) * n_ * n_;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    for (Index v = 0; v < n; ++v) {
      const int node = v / n_ + 1, joint = v % n_;
      if (const VectorXd* q = fixed_[static_cast<size_t>(node)]) {
        x_l[v] = x_u[v] = (*q)[joint];
      } else {
        x_l[v] = std::isfinite(p_->lower[joint]) ? p_->lower[joint] : -2e19;
        x_u[v] = std::isfinite(p_->upper[joint]) ? p_->upper[joint] : 2e19;
      }
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index v = 0; v < n; ++v) x[v] = p_->start[static_cast<size_t>(v / n_ + 1)][v % n_];
    return true;
  }

  bool eval_f(Index, const Number* x, bool new_x, Number& obj_value) override {
    const auto t0 = Clock::now();
    Update(x, new_x);
    obj_value = energy_->Energy();
    run_->callbacks_s += Seconds(t0, Clock::now());
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    const auto t0 = Clock::now();
    Update(x, new_x);
    energy_->Gradient(&grad_);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = grad_.segment(n_, n);
    run_->callbacks_s += Seconds(t0, Clock::now());
    return grad_.allFinite();
  }

  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }

  // Lower triangle, node by node: the diagonal block of node k, then the block coupling node k
  // (columns) with node k+1 (rows).
  bool eval_h(Index, const Number* x, bool new_x, Number obj_factor, Index, const Number*, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    const auto t0 = Clock::now();
    Index e = 0;
    if (values == nullptr) {
      for (int k = 0; k < interior_; ++k) {
        for (int i = 0; i < n_; ++i) {
          for (int j = 0; j <= i; ++j, ++e) rows[e] = k * n_ + i, cols[e] = k * n_ + j;
        }
        if (k + 1 < interior_) {
          for (int i = 0; i < n_; ++i) {
            for (int j = 0; j < n_; ++j, ++e) rows[e] = (k + 1) * n_ + i, cols[e] = k * n_ + j;
          }
        }
      }
      return true;
    }
    Update(x, new_x);
    const std::vector<SegmentHessian>& h = energy_->Hessian();
    for (int k = 0; k < interior_; ++k) {
      // Interior node k+1 is the end b of segment k and the start a of segment k+1.
      const auto& bb = h[static_cast<size_t>(k)].bb;
      const auto& aa = h[static_cast<size_t>(k + 1)].aa;
      for (int i = 0; i < n_; ++i) {
        for (int j = 0; j <= i; ++j, ++e) values[e] = obj_factor * (bb(i, j) + aa(i, j));
      }
      if (k + 1 < interior_) {
        const auto& ba = h[static_cast<size_t>(k + 1)].ba;
        for (int i = 0; i < n_; ++i) {
          for (int j = 0; j < n_; ++j, ++e) values[e] = obj_factor * ba(i, j);
        }
      }
    }
    run_->callbacks_s += Seconds(t0, Clock::now());
    return std::isfinite(values[0]);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    run_->iterations = iter;
    stop_reason_ = s_->monitor->Iteration(iter, obj_value, inf_pr, inf_du);
    return stop_reason_ == StopReason::kNone;
  }

  /// Why the last solve was stopped by the caller (kNone when it was not).
  StopReason stop_reason() const { return stop_reason_; }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    run_->nodes.assign(static_cast<size_t>(p_->segments + 1), Eigen::VectorXd());
    run_->nodes.front() = p_->q0;
    run_->nodes.back() = p_->q1;
    for (int k = 1; k < p_->segments; ++k) {
      run_->nodes[static_cast<size_t>(k)] = Eigen::Map<const Eigen::VectorXd>(x + (k - 1) * n_, n_);
    }
    (void)obj_value;
    bool active = false;
    for (Index v = 0; v < n && !active; ++v) {
      const int node = v / n_ + 1, joint = v % n_;
      if (fixed_[static_cast<size_t>(node)] != nullptr) continue;
      const double lo = p_->lower[joint], hi = p_->upper[joint];
      if (std::isfinite(lo) && x[v] - lo <= 1e-7 * (1.0 + std::abs(lo))) active = true;
      if (std::isfinite(hi) && hi - x[v] <= 1e-7 * (1.0 + std::abs(hi))) active = true;
    }
    run_->bound_active = active;
  }

 private:
  // Ipopt's new_x flag is not trusted (the derivative checker evaluates at perturbed points
  // between calls at the same x): the nodes are compared, which costs little next to a metric
  // evaluation.
  void Update(const Number* x, bool) {
    const Eigen::Map<const Eigen::VectorXd> xv(x, interior_ * n_);
    if (initialized_ && full_.segment(n_, interior_ * n_) == xv) return;
    full_.segment(n_, interior_ * n_) = xv;
    energy_->SetNodes(full_);
    initialized_ = true;
  }

  StopReason stop_reason_ = StopReason::kNone;
  const EnergyProblem* p_ = nullptr;
  const IpoptSettings* s_ = nullptr;
  IpoptRun* run_ = nullptr;
  int n_ = 0;
  int interior_ = 0;
  std::optional<DiscreteEnergy> energy_;
  std::vector<const VectorXd*> fixed_;
  Eigen::VectorXd full_, grad_;
  bool initialized_ = false;
};

void SetOptions(Ipopt::OptionsList& o, const EnergyProblem& problem,
                const IpoptSettings& settings) {
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", settings.tol);
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetStringValue("hessian_approximation",
                   problem.metric->max_order() >= 2 ? "exact" : "limited-memory");
  // The start (a straight line or the caller's path) is feasible and usually close: keep it
  // where it is instead of pushing it deep into the box.
  o.SetNumericValue("bound_push", 1e-8);
  o.SetNumericValue("bound_frac", 1e-8);
  o.SetStringValue("mu_strategy", "adaptive");
  // MUMPS' default workspace is 11× its estimate (mumps_mem_percent 1000): allocating and
  // faulting in those pages cost more than the factorization of these small banded systems.
  // Ipopt retries with more memory if MUMPS reports too little.
  o.SetIntegerValue("mumps_mem_percent", 10);
  // The energy is well scaled by construction (gradient O(|g| L), Hessian O(N |g|)).
  o.SetStringValue("nlp_scaling_method", "none");
  o.SetStringValue("derivative_test", settings.derivative_test ? "second-order" : "none");
  if (settings.derivative_test) {
    o.SetStringValue("derivative_test_print_all", "no");
    o.SetNumericValue("derivative_test_tol", 1e-5);
    // Check at the given start point: Ipopt's default moves it randomly by up to 10 (drand48, a
    // process-global generator), which the caller cannot control.
    o.SetNumericValue("point_perturbation_radius", 0.0);
  }
}

int ParseDerivativeErrors(const std::string& text) {
  if (text.find("No errors detected by derivative checker") != std::string::npos) return 0;
  static constexpr char kDetected[] = "Derivative checker detected ";
  const size_t at = text.find(kDetected);
  if (at == std::string::npos) return -1;
  return static_cast<int>(std::strtol(text.c_str() + at + sizeof(kDetected) - 1, nullptr, 10));
}

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

TwoPointOutcome OutcomeOf(Ipopt::ApplicationReturnStatus status, StopReason stop) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return TwoPointOutcome::kConverged;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return TwoPointOutcome::kIterationLimit;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return TwoPointOutcome::kInfeasible;
    case Ipopt::User_Requested_Stop:
      return OutcomeFromStop(stop);
    default:
      return TwoPointOutcome::kNumericalFailure;
  }
}

}  // namespace

IpoptRun SolveEnergyWithIpopt(const EnergyProblem& problem, const IpoptSettings& settings) {
  GEODESIC_DCHECK(settings.monitor != nullptr, "every back-end run reports to a monitor");
  IpoptRun run;
  static thread_local ThreadCache cache;
  const std::string key = EnergyNlp::StructureKey(problem);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> own_app;  // derivative test only
  Ipopt::SmartPtr<StringJournal> journal;
  ThreadCache::Slot* slot = nullptr;
  Ipopt::IpoptApplication* app = nullptr;
  if (settings.derivative_test) {
    // A private application whose journal captures the checker's report.
    own_app = NewApplication();
    journal = new StringJournal(Ipopt::J_WARNING);
    own_app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
    app = Ipopt::GetRawPtr(own_app);
  } else {
    slot = &cache.Acquire(key);
    app = Ipopt::GetRawPtr(slot->app);
  }
  SetOptions(*app->Options(), problem, settings);
  const bool reoptimize = slot != nullptr && Ipopt::IsValid(slot->nlp);
  Ipopt::SmartPtr<EnergyNlp> nlp;
  if (reoptimize) {
    nlp = static_cast<EnergyNlp*>(Ipopt::GetRawPtr(slot->nlp));
    nlp->Bind(problem, settings, &run);
  } else {
    nlp = new EnergyNlp(problem, settings, &run);
  }

  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  const auto t_wait = Clock::now();
  {
    std::unique_lock<std::timed_mutex> lock(IpoptMutex(), std::defer_lock);
    const StopSignal* stop = settings.monitor->stop();
    while (!lock.try_lock_for(kLockPoll)) {
      const StopReason reason = stop != nullptr ? stop->Check() : StopReason::kNone;
      if (reason != StopReason::kNone) {
        run.wait_s = Seconds(t_wait, Clock::now());
        run.status = IpoptStatusName(Ipopt::User_Requested_Stop);
        run.outcome = OutcomeFromStop(reason);
        run.message = "stopped while waiting for the process-wide Ipopt lock";
        run.nodes = problem.start;  // the last iterate is where it would have started
        if (settings.derivative_test) ReleaseApplication(&own_app);
        return run;
      }
    }
    const auto t_start = Clock::now();
    run.wait_s = Seconds(t_wait, t_start);
    const Ipopt::SmartPtr<Ipopt::TNLP> tnlp = Ipopt::GetRawPtr(nlp);
    status = reoptimize ? app->ReOptimizeTNLP(tnlp) : app->OptimizeTNLP(tnlp);
    if (Ipopt::IsValid(app->Statistics())) run.iterations = app->Statistics()->IterationCount();
    run.seconds = Seconds(t_start, Clock::now());
  }
  if (slot != nullptr) {
    // Reuse the structure only after a solve that got as far as running the algorithm.
    const bool reusable = status > Ipopt::Not_Enough_Degrees_Of_Freedom;
    slot->nlp = reusable ? Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)) : nullptr;
    slot->key = reusable ? key : std::string();
  }
  run.status = IpoptStatusName(status);
  run.outcome = OutcomeOf(status, nlp->stop_reason());
  if (run.outcome != TwoPointOutcome::kConverged) {
    run.message = std::string("Ipopt stopped without converging: ") + run.status;
  }
  if (settings.derivative_test) {
    run.journal = journal->text;
    run.derivative_errors = ParseDerivativeErrors(run.journal);
    ReleaseApplication(&own_app);
  }
  return run;
}

}  // namespace geodesic::internal
