// The multi-start search for the shortest two-point geodesic.
//
// Between q0 and q1 there may be several geodesics: other local minima of length in the same
// homotopy class (regions of positive curvature), and geodesics towards the other wrap-around
// images q1 + 2πk of periodic joints (other homotopy classes on the torus). The search runs in
// rounds; the starts of a round are independent tasks run through the caller's Executor, each
// writing only its own slot, and every decision between rounds is taken on the calling thread
// from the slots in index order. So the answer is the same, bit for bit, on any number of threads.
//
//   1. Home image (the nearest image of q1, or q1 itself when an initial guess is given): coarse
//      discrete solves (N = coarse_nodes, unpolished) from the straight line, the initial guess,
//      and bumps q(s) = line(s) + a sin(πs) e along the cheapest directions e of the metric (the
//      eigenvectors of g with the smallest eigenvalues at the line's midpoint: moving that way
//      costs least, so that is where other minima of length are found), plus seeded random
//      directions (kExhaustive).
//   2. Other images, in order of their length bound (length_bound.h: every path to q1 + 2πk is
//      at least |q1 + 2πk − q0|_A long): every image whose bound is below the best coarse length
//      (× a margin for the coarse discretization error), up to the mode's cap, each solved from
//      the best path so far moved onto it (the best answer's neighbour: q(s) + s·2π(k − k_best))
//      and, in kMultiStart for small n and kExhaustive, from the straight line and bumps.
//   3. The distinct coarse minima (by wrap, length and v0) within a margin of the best are
//      polished by Newton shooting (or, where the polish cannot run, solved at the full N): each
//      polished one is a geodesic verified by shooting to the polish tolerance.
//   4. Newton shooting from a fan of initial directions around the best verified v0 (rotated by
//      θ towards g-orthonormal directions, at the same speed): every fan start that converges is
//      another verified geodesic to the same image.
// The distinct geodesics (same wrap, v0 within 1e-6 relative, length within 1e-8) are reported
// shortest first; the answer is the shortest. The report's missed_lower_bound bounds the length
// of any path to an image that was not solved towards: the smallest bound among the enumerated
// images not searched and, beyond the enumeration (|k − k_near|_∞ > r), the tail bound
// 2πr·√λ_min(A) − |q1 + 2πk_near − q0|_A (triangle inequality).

#include "two_point/search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "common/clock.h"
#include "common/format.h"
#include "two_point/backend.h"
#include "two_point/length_bound.h"
#include "two_point/polish.h"

namespace geodesic::internal {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Coarse solves stop at this gradient norm: the polish (or the full-N solve) finishes the job.
constexpr double kCoarseTolerance = 1e-7;
constexpr int kCoarseMaxIterations = 40;
// Coarse lengths are midpoint-rule lengths at a small N (O(h²) off either way): images and
// candidates within this factor of the best coarse length stay in.
constexpr double kCoarseMargin = 1.1;
// Two coarse minima are the same when their lengths agree to this and their v0 to that (relative).
constexpr double kCoarseSameLength = 2e-3;
constexpr double kCoarseSameV0 = 5e-2;
// Two verified geodesics are the same when ...
constexpr double kSameLength = 1e-8;
constexpr double kSameV0 = 1e-6;
// The tail bound's enumeration: shells |k − k_near|_∞ <= r up to this r, at most this many images.
constexpr int kMaxShell = 8;
constexpr int kMaxEnumerated = 20'000;
// Fan screening: Newton shooting with the Jacobian shots only, to this residual; an end point
// within kScreenSameV0 (relative) of a known geodesic's v0 is that geodesic.
constexpr double kScreenRtol = 1e-7;
constexpr double kScreenResidual = 1e-5;
constexpr int kScreenHalvings = 4;
constexpr double kScreenSameV0 = 1e-3;

struct ModeParams {
  int coarse_nodes = 16;
  int bump_directions = 2;  ///< eigen-directions of g, cheapest first
  std::vector<double> bump_amplitudes = {1.0};
  int random_bumps = 0;
  int max_images = 4;          ///< other images solved towards
  bool image_straight = true;  ///< also the straight line towards other images
  int image_bumps = 0;         ///< bumps (cheapest directions, ±1 rad) towards other images
  int polish_count = 3;
  double polish_margin = kCoarseMargin;
  std::vector<double> fan_angles = {0.5};
  int fan_directions = 1;  ///< g-orthonormal complement directions (both signs)
  int fan_random = 0;
  int fan_seeds = 1;  ///< verified geodesics to fan around, shortest first
  int fan_iterations = 8;
};

ModeParams Params(TwoPointSearch mode, int n) {
  ModeParams p;
  if (mode == TwoPointSearch::kExhaustive) {
    p.bump_directions = n;
    p.bump_amplitudes = {0.6, 1.2};
    p.random_bumps = 4;
    p.max_images = 24;
    p.polish_count = 6;
    p.polish_margin = 1.2;
    p.fan_angles = {0.4, 0.9, 1.6};
    p.fan_directions = n - 1;
    p.fan_random = 2;
    p.fan_seeds = 2;
    p.fan_iterations = 10;
  } else {
    p.max_images = 2 * n;
    p.image_straight = n <= 2;
    p.fan_directions = std::min(n - 1, 1);
  }
  return p;
}

struct Image {
  Wrap wrap;
  Eigen::VectorXd target;
  double bound = 0.0;  ///< lower bound on any path's length towards it
  double euclid = 0.0;
};

// One coarse (or full-N) discrete solve.
struct Start {
  int image = 0;
  const char* kind = "straight";
  std::vector<Eigen::VectorXd> guess;  ///< empty: the solver's own straight line
};

// A candidate answer: a verified geodesic or, where no polish can run, a discrete solution.
struct Candidate {
  int image = 0;
  const char* kind = "straight";
  TwoPointResult result;  ///< full: nodes at N, v0, length, polish fields
  bool verified = false;
};

std::vector<Eigen::VectorXd> Line(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                  int segments) {
  std::vector<Eigen::VectorXd> nodes(static_cast<size_t>(segments + 1));
  for (int k = 0; k <= segments; ++k) {
    const double s = static_cast<double>(k) / segments;
    nodes[static_cast<size_t>(k)] = (1.0 - s) * a + s * b;
  }
  return nodes;
}

// Linear interpolation in s of a path onto `segments` segments.
std::vector<Eigen::VectorXd> Resample(const std::vector<Eigen::VectorXd>& nodes, int segments) {
  const int from = static_cast<int>(nodes.size()) - 1;
  if (from == segments || from < 1 || segments < 1) return nodes;
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<size_t>(segments + 1));
  for (int k = 0; k <= segments; ++k) {
    const double x = static_cast<double>(k) * from / segments;
    const int i = std::min(from - 1, static_cast<int>(std::floor(x)));
    const double t = x - i;
    if (k == 0 || k == segments) {
      out.push_back(nodes[static_cast<size_t>(k == 0 ? 0 : from)]);
    } else {
      out.push_back((1.0 - t) * nodes[static_cast<size_t>(i)] +
                    t * nodes[static_cast<size_t>(i + 1)]);
    }
  }
  return out;
}

void ClampInto(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
               std::vector<Eigen::VectorXd>* nodes) {
  for (Eigen::VectorXd& q : *nodes) q = q.cwiseMax(lower).cwiseMin(upper);
}

bool Inside(const std::vector<Eigen::VectorXd>& nodes, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper) {
  for (const Eigen::VectorXd& q : nodes) {
    if (!((q.array() >= lower.array()).all() && (q.array() <= upper.array()).all())) return false;
  }
  return true;
}

double MaxAbs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>();
}

bool SameGeodesic(const TwoPointResult& a, const TwoPointResult& b, double same_length,
                  double same_v0) {
  if (a.wrap != b.wrap) return false;
  if (!(std::abs(a.length - b.length) <= same_length * std::max(a.length, b.length))) return false;
  const double scale = 1.0 + std::max(MaxAbs(a.v0), MaxAbs(b.v0));
  return MaxAbs(a.v0 - b.v0) <= same_v0 * scale;
}

bool IsStop(TwoPointOutcome outcome) {
  return outcome == TwoPointOutcome::kCancelled || outcome == TwoPointOutcome::kDeadline;
}

// Eigenvectors of a symmetric matrix, smallest eigenvalue first (unit Euclidean length, sign
// fixed so that the largest component is positive: deterministic).
std::vector<Eigen::VectorXd> CheapDirections(const Eigen::MatrixXd& g) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(g);
  std::vector<Eigen::VectorXd> out;
  for (Eigen::Index j = 0; j < g.rows(); ++j) {
    Eigen::VectorXd e = es.eigenvectors().col(j);
    Eigen::Index big = 0;
    e.cwiseAbs().maxCoeff(&big);
    if (e[big] < 0) e = -e;
    out.push_back(e);
  }
  return out;
}

class Search {
 public:
  explicit Search(const SearchInput& in)
      : in_(in),
        p_(in.problem),
        s_(in.settings),
        n_(in.metric.dim()),
        params_(Params(in.settings.search, in.metric.dim())),
        executor_(in.control.executor != nullptr ? in.control.executor : &serial_),
        silent_{in.control.stop, {}, nullptr} {
    report_.mode = s_.search;
    report_.seed = s_.search_seed;
    can_polish_ = s_.polish && p_.vias.empty() && in.metric.max_order() >= 2;
    coarse_nodes_ = p_.vias.empty() ? std::min(p_.nodes, params_.coarse_nodes) : p_.nodes;
  }

  std::optional<TwoPointResult> Run();

 private:
  // Runs the discrete solves of `starts` at the coarse N (or the full N with full settings).
  std::vector<TwoPointResult> SolveAll(const std::vector<Start>& starts, bool full);
  // Stop check over a round's results: the first stopped one, in index order.
  const TwoPointResult* Stopped(const std::vector<TwoPointResult>& results) const;
  void SetUpImages();
  Image MakeImage(const Wrap& wrap) const;
  // Appends the other images of the enumeration, in bound order.
  void EnumerateOthers(double limit);
  std::vector<Start> HomeStarts();
  std::vector<Start> ImageStarts(const std::vector<int>& images, const TwoPointResult& best_coarse,
                                 int best_image);
  std::vector<Eigen::VectorXd> Bumped(const Eigen::VectorXd& target, const Eigen::VectorXd& dir,
                                      double amplitude) const;
  // Polishes (or solves at full N) the selected coarse minima.
  std::vector<Candidate> Refine(const std::vector<std::pair<int, const TwoPointResult*>>& picks,
                                const std::vector<const char*>& kinds);
  // Newton shooting from a fan around each seed: the new verified geodesics (not in `known`).
  std::vector<Candidate> Fan(const std::vector<const Candidate*>& seeds,
                             const std::vector<const Candidate*>& known);
  // Damped Newton shooting with the loose Jacobian shots alone: the v0 whose end point is
  // within kScreenResidual of the target, or nothing.
  std::optional<Eigen::VectorXd> ScreenByShooting(const Eigen::VectorXd& q0,
                                                  const Eigen::VectorXd& target, Eigen::VectorXd v,
                                                  StopReason* stopped) const;
  void Progress();
  TwoPointResult Finish(std::vector<Candidate> candidates);
  double SpeedSq(const Eigen::VectorXd& v) const { return v.dot(g0_ * v); }
  void Account(const TwoPointResult& r) {
    iterations_ += r.iterations;
    timings_.newton_s += r.timings.newton_s;
    timings_.ipopt_s += r.timings.ipopt_s;
    timings_.ipopt_wait_s += r.timings.ipopt_wait_s;
    timings_.metric_s += r.timings.metric_s;
    timings_.polish_s += r.timings.polish_s;
    if (r.outcome == TwoPointOutcome::kConverged && r.energy < best_energy_)
      best_energy_ = r.energy;
  }

  const SearchInput& in_;
  const TwoPointProblem& p_;
  const TwoPointSettings& s_;
  const int n_;
  const ModeParams params_;
  SerialExecutor serial_;
  const Executor* executor_;
  const SolveControl silent_;
  bool can_polish_ = false;
  int coarse_nodes_ = 16;
  Eigen::MatrixXd g0_;
  std::vector<Image> images_;  ///< [0] is the home image; the rest in bound order
  LengthBound bound_;
  bool wrap_usable_ = false;
  std::vector<int> periodic_joints_;
  std::vector<bool> periodic_;
  Wrap nearest_;
  Eigen::VectorXd nearest_target_;  ///< q1 at the nearest image, reduced without cancellation
  double tail_bound_ = kNaN;        ///< bound for every image beyond the enumeration
  std::mt19937_64 rng_;
  TwoPointSearchReport report_;
  int iterations_ = 0;
  double best_energy_ = kInf;
  TwoPointTimings timings_;
};

std::vector<TwoPointResult> Search::SolveAll(const std::vector<Start>& starts, bool full) {
  std::vector<TwoPointResult> out(starts.size());
  TwoPointProblem problem = p_;
  problem.sampling.reset();
  TwoPointSettings settings = s_;
  settings.search = TwoPointSearch::kLocal;
  if (!full) {
    problem.nodes = coarse_nodes_;
    settings.polish = false;
    settings.tolerance = std::max(s_.tolerance, kCoarseTolerance);
    settings.max_iterations = std::min(s_.max_iterations, kCoarseMaxIterations);
  }
  executor_->ParallelFor(static_cast<int>(starts.size()), [&](int i) {
    const Start& start = starts[static_cast<size_t>(i)];
    const Image& image = images_[static_cast<size_t>(start.image)];
    TwoPointProblem mine = problem;
    mine.initial_guess = start.guess;
    if (!mine.initial_guess.empty()) {
      mine.initial_guess = Resample(mine.initial_guess, mine.nodes);
      mine.initial_guess.front() = p_.q0;
      mine.initial_guess.back() = image.target;
      for (const ViaPoint& via : mine.vias) {
        mine.initial_guess[static_cast<size_t>(via.node)] = via.q;
      }
    }
    TwoPointResult r = in_.solve_target(mine, settings, image.target, silent_);
    r.q1_target = image.target;
    r.wrap = image.wrap;
    out[static_cast<size_t>(i)] = std::move(r);
  });
  report_.starts += static_cast<int>(starts.size());
  for (const TwoPointResult& r : out) Account(r);
  return out;
}

const TwoPointResult* Search::Stopped(const std::vector<TwoPointResult>& results) const {
  for (const TwoPointResult& r : results) {
    if (IsStop(r.outcome)) return &r;
  }
  return nullptr;
}

void Search::Progress() {
  if (!in_.control.progress) return;
  in_.control.progress(
      SolverProgress{iterations_, std::isfinite(best_energy_) ? best_energy_ : kNaN, 0.0, 0.0});
}

std::vector<Eigen::VectorXd> Search::Bumped(const Eigen::VectorXd& target,
                                            const Eigen::VectorXd& dir, double amplitude) const {
  std::vector<Eigen::VectorXd> nodes = Line(p_.q0, target, coarse_nodes_);
  for (int k = 1; k < coarse_nodes_; ++k) {
    const double s = static_cast<double>(k) / coarse_nodes_;
    nodes[static_cast<size_t>(k)] += amplitude * std::sin(std::numbers::pi * s) * dir;
  }
  ClampInto(in_.lower, in_.upper, &nodes);
  return nodes;
}

void Search::SetUpImages() {
  const JointLimits* limits = p_.limits ? &*p_.limits : nullptr;
  wrap_usable_ = s_.try_wraparound && limits != nullptr && p_.vias.empty();
  periodic_.assign(static_cast<size_t>(n_), false);
  if (wrap_usable_) {
    for (int i = 0; i < n_; ++i) {
      if (limits->IsPeriodic(i)) {
        periodic_joints_.push_back(i);
        periodic_[static_cast<size_t>(i)] = true;
      }
    }
  }
  nearest_target_ = p_.q1;
  nearest_ = wrap_usable_ ? NearestWrap(p_, &nearest_target_) : Wrap(static_cast<size_t>(n_), 0);
  // Home: the nearest image, or q1 itself when the caller's initial guess ends there.
  images_.push_back(
      MakeImage(p_.initial_guess.empty() ? nearest_ : Wrap(static_cast<size_t>(n_), 0)));
  if (!periodic_joints_.empty()) {
    bound_ = ComputeLengthBound(in_.metric, periodic_, in_.lower, in_.upper);
    report_.bound_factor = bound_.available ? bound_.t : 0.0;
  }
}

Image Search::MakeImage(const Wrap& wrap) const {
  Image image;
  image.wrap = wrap;
  // Offsets from the nearest image are small integers: no huge angle enters the arithmetic.
  image.target = p_.q1;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    if (wrap[k] == 0) continue;
    image.target[i] = nearest_target_[i] + kTwoPi * static_cast<double>(wrap[k] - nearest_[k]);
  }
  const Eigen::VectorXd delta = image.target - p_.q0;
  image.bound = bound_.Of(delta);
  image.euclid = delta.norm();
  return image;
}

void Search::EnumerateOthers(double limit) {
  if (periodic_joints_.empty()) return;
  // Shells |k − nearest|_∞ <= r. With a bound: up to the first r whose tail bound (every image
  // beyond it) reaches the limit; without one only the 3^p − 1 neighbours (nearest first).
  const int p = static_cast<int>(periodic_joints_.size());
  const double near_norm = bound_.Of(MakeImage(nearest_).target - p_.q0);
  const auto tail = [&](int r) { return kTwoPi * r * bound_.min_gain - near_norm; };
  int shell = 1;
  if (bound_.available) {
    while (shell < kMaxShell && !(tail(shell + 1) >= limit)) ++shell;
  }
  while (shell > 1) {
    long count = 1;
    for (int j = 0; j < p; ++j) count *= 2 * shell + 1;
    if (count <= kMaxEnumerated) break;
    --shell;
  }
  std::vector<Image> others;
  std::vector<int> offset(static_cast<size_t>(p), -shell);
  for (;;) {
    Wrap wrap = nearest_;
    for (int j = 0; j < p; ++j) {
      wrap[static_cast<size_t>(periodic_joints_[static_cast<size_t>(j)])] +=
          offset[static_cast<size_t>(j)];
    }
    if (wrap != images_[0].wrap) others.push_back(MakeImage(wrap));
    int j = 0;
    while (j < p && ++offset[static_cast<size_t>(j)] > shell)
      offset[static_cast<size_t>(j++)] = -shell;
    if (j == p) break;
  }
  std::stable_sort(others.begin(), others.end(), [](const Image& a, const Image& b) {
    return a.bound != b.bound ? a.bound < b.bound : a.euclid < b.euclid;
  });
  for (Image& image : others) images_.push_back(std::move(image));
  if (bound_.available) tail_bound_ = std::max(0.0, tail(shell + 1));
}

std::vector<Start> Search::HomeStarts() {
  std::vector<Start> starts;
  const Image& home = images_[0];
  starts.push_back({0, p_.initial_guess.empty() ? "straight" : "guess", p_.initial_guess});
  if (!p_.initial_guess.empty())
    starts.push_back({0, "straight", Line(p_.q0, home.target, coarse_nodes_)});
  if (p_.vias.empty()) {
    MetricEval eval;
    eval.Resize(n_, 0);
    in_.metric.Evaluate(0.5 * (p_.q0 + home.target), 0, &eval);
    const std::vector<Eigen::VectorXd> dirs = CheapDirections(eval.g);
    for (int j = 0; j < std::min(params_.bump_directions, n_); ++j) {
      for (double a : params_.bump_amplitudes) {
        for (double sign : {1.0, -1.0}) {
          starts.push_back(
              {0, "bump", Bumped(home.target, dirs[static_cast<size_t>(j)], sign * a)});
        }
      }
    }
    std::normal_distribution<double> normal;
    for (int r = 0; r < params_.random_bumps; ++r) {
      Eigen::VectorXd dir(n_);
      for (int i = 0; i < n_; ++i) dir[i] = normal(rng_);
      dir.normalize();
      const double a =
          params_.bump_amplitudes[static_cast<size_t>(r) % params_.bump_amplitudes.size()];
      starts.push_back({0, "random", Bumped(home.target, dir, a)});
    }
  }
  return starts;
}

std::vector<Start> Search::ImageStarts(const std::vector<int>& images,
                                       const TwoPointResult& best_coarse, int best_image) {
  std::vector<Start> starts;
  const Eigen::VectorXd& from = images_[static_cast<size_t>(best_image)].target;
  for (int idx : images) {
    const Image& image = images_[static_cast<size_t>(idx)];
    // The best path so far, moved onto this image.
    std::vector<Eigen::VectorXd> moved = Resample(best_coarse.nodes, coarse_nodes_);
    const Eigen::VectorXd shift = image.target - from;
    for (int k = 0; k <= coarse_nodes_; ++k) {
      moved[static_cast<size_t>(k)] += (static_cast<double>(k) / coarse_nodes_) * shift;
    }
    ClampInto(in_.lower, in_.upper, &moved);
    starts.push_back({idx, "neighbour", std::move(moved)});
    if (params_.image_straight) starts.push_back({idx, "image", {}});
    if (params_.image_bumps > 0) {
      MetricEval eval;
      eval.Resize(n_, 0);
      in_.metric.Evaluate(0.5 * (p_.q0 + image.target), 0, &eval);
      const std::vector<Eigen::VectorXd> dirs = CheapDirections(eval.g);
      for (int j = 0; j < params_.image_bumps; ++j) {
        for (double sign : {1.0, -1.0}) {
          starts.push_back(
              {idx, "image", Bumped(image.target, dirs[static_cast<size_t>(j)], sign)});
        }
      }
    }
  }
  return starts;
}

std::vector<Candidate> Search::Refine(
    const std::vector<std::pair<int, const TwoPointResult*>>& picks,
    const std::vector<const char*>& kinds) {
  std::vector<Candidate> out(picks.size());
  TwoPointProblem full = p_;
  full.sampling.reset();
  TwoPointSettings settings = s_;
  settings.search = TwoPointSearch::kLocal;
  executor_->ParallelFor(static_cast<int>(picks.size()), [&](int i) {
    const auto& [image_index, coarse] = picks[static_cast<size_t>(i)];
    const Image& image = images_[static_cast<size_t>(image_index)];
    Candidate& c = out[static_cast<size_t>(i)];
    c.image = image_index;
    c.kind = kinds[static_cast<size_t>(i)];
    if (can_polish_ && !coarse->constrained) {
      // Newton shooting straight from the coarse v0; the full pipeline where that fails.
      const auto t0 = Clock::now();
      PolishResult polish = PolishByShooting(in_.metric, p_.q0, image.target, coarse->v0,
                                             s_.polish_tolerance, p_.nodes, in_.control.stop);
      const double seconds = Seconds(t0, Clock::now());
      if (polish.stop_reason != StopReason::kNone) {
        c.result = *coarse;
        c.result.outcome = OutcomeFromStop(polish.stop_reason);
        c.result.message = "polish stopped: " + polish.message;
        return;
      }
      if (polish.succeeded && Inside(polish.nodes, in_.lower, in_.upper)) {
        TwoPointResult r = *coarse;
        r.iterations = 0;
        r.timings = {};
        r.timings.polish_s = seconds;
        r.nodes = std::move(polish.nodes);
        r.nodes.front() = p_.q0;
        r.nodes.back() = image.target;
        r.v0 = polish.v0;
        r.polished = r.polish_succeeded = true;
        r.polish_iterations = polish.iterations;
        r.endpoint_residual = polish.residual;
        r.discretization_error = kNaN;
        const double speed_sq = SpeedSq(r.v0);
        r.length = std::sqrt(speed_sq);
        r.energy = 0.5 * speed_sq;
        c.result = std::move(r);
        c.verified = true;
        return;
      }
    }
    TwoPointProblem mine = full;
    mine.initial_guess = Resample(coarse->nodes, full.nodes);
    mine.initial_guess.front() = p_.q0;
    mine.initial_guess.back() = image.target;
    c.result = in_.solve_target(mine, settings, image.target, silent_);
    c.result.q1_target = image.target;
    c.result.wrap = image.wrap;
    c.verified = c.result.polish_succeeded;
  });
  report_.polished += static_cast<int>(picks.size());
  for (const Candidate& c : out) Account(c.result);
  return out;
}

std::vector<Candidate> Search::Fan(const std::vector<const Candidate*>& seeds,
                                   const std::vector<const Candidate*>& known) {
  struct Shot {
    int seed;
    Eigen::VectorXd v0;
  };
  std::vector<Shot> shots;
  std::normal_distribution<double> normal;
  for (size_t si = 0; si < seeds.size(); ++si) {
    const Eigen::VectorXd& v0 = seeds[si]->result.v0;
    const double speed = std::sqrt(SpeedSq(v0));
    if (!(speed > 0.0)) continue;
    const Eigen::VectorXd u0 = v0 / speed;
    // g(q0)-orthonormal directions orthogonal to u0: Gram–Schmidt on the coordinate axes, the
    // ones least parallel to u0 first.
    std::vector<Eigen::VectorXd> basis;
    std::vector<std::pair<double, int>> order;
    for (int i = 0; i < n_; ++i)
      order.push_back({std::abs(u0.dot(g0_.col(i))) / std::sqrt(g0_(i, i)), i});
    std::stable_sort(order.begin(), order.end());
    for (const auto& [unused, i] : order) {
      Eigen::VectorXd w = Eigen::VectorXd::Unit(n_, i);
      w -= u0.dot(g0_ * w) * u0;
      for (const Eigen::VectorXd& b : basis) w -= b.dot(g0_ * w) * b;
      const double norm = std::sqrt(std::max(0.0, SpeedSq(w)));
      if (norm > 1e-8 && static_cast<int>(basis.size()) < n_ - 1) basis.push_back(w / norm);
    }
    std::vector<Eigen::VectorXd> dirs;
    for (int j = 0; j < std::min(params_.fan_directions, static_cast<int>(basis.size())); ++j) {
      dirs.push_back(basis[static_cast<size_t>(j)]);
      dirs.push_back(-basis[static_cast<size_t>(j)]);
    }
    for (int r = 0; r < params_.fan_random && !basis.empty(); ++r) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(n_);
      for (const Eigen::VectorXd& b : basis) w += normal(rng_) * b;
      const double norm = std::sqrt(std::max(0.0, SpeedSq(w)));
      if (norm > 1e-12) dirs.push_back(w / norm);
    }
    for (double theta : params_.fan_angles) {
      for (const Eigen::VectorXd& w : dirs) {
        shots.push_back(
            {static_cast<int>(si), speed * (std::cos(theta) * u0 + std::sin(theta) * w)});
      }
    }
  }
  // Phase 1: damped Newton shooting at the Jacobian shots' accuracy only, to where each
  // direction leads.
  struct Screened {
    bool stopped = false;
    std::optional<Eigen::VectorXd> v0;
  };
  std::vector<Screened> screened(shots.size());
  executor_->ParallelFor(static_cast<int>(shots.size()), [&](int i) {
    const Shot& shot = shots[static_cast<size_t>(i)];
    const Image& image = images_[static_cast<size_t>(seeds[static_cast<size_t>(shot.seed)]->image)];
    StopReason stop = StopReason::kNone;
    screened[static_cast<size_t>(i)].v0 = ScreenByShooting(p_.q0, image.target, shot.v0, &stop);
    screened[static_cast<size_t>(i)].stopped = stop != StopReason::kNone;
  });
  report_.starts += static_cast<int>(shots.size());
  // Phase 2: the polish of every end point not known yet.
  std::vector<int> fresh;
  for (size_t i = 0; i < shots.size(); ++i) {
    if (screened[i].stopped) {
      Candidate c;
      c.result.outcome = TwoPointOutcome::kCancelled;
      if (in_.control.stop != nullptr && in_.control.stop->Check() == StopReason::kDeadline) {
        c.result.outcome = TwoPointOutcome::kDeadline;
      }
      c.result.message = "fan shot stopped";
      return {std::move(c)};
    }
    if (!screened[i].v0) continue;
    const int image = seeds[static_cast<size_t>(shots[i].seed)]->image;
    const Eigen::VectorXd& v = *screened[i].v0;
    const auto near = [&](const Eigen::VectorXd& w) {
      return MaxAbs(v - w) <= kScreenSameV0 * (1.0 + std::max(MaxAbs(v), MaxAbs(w)));
    };
    bool seen = false;
    for (const Candidate* k : known) seen = seen || (k->image == image && near(k->result.v0));
    for (int j : fresh) {
      seen =
          seen || (seeds[static_cast<size_t>(shots[static_cast<size_t>(j)].seed)]->image == image &&
                   near(*screened[static_cast<size_t>(j)].v0));
    }
    if (!seen) fresh.push_back(static_cast<int>(i));
  }
  std::vector<Candidate> out(fresh.size());
  std::vector<char> stopped(fresh.size(), 0);
  executor_->ParallelFor(static_cast<int>(fresh.size()), [&](int f) {
    const Shot& shot = shots[static_cast<size_t>(fresh[static_cast<size_t>(f)])];
    const Candidate& seed = *seeds[static_cast<size_t>(shot.seed)];
    const Image& image = images_[static_cast<size_t>(seed.image)];
    Candidate& c = out[static_cast<size_t>(f)];
    c.image = seed.image;
    c.kind = "fan";
    const auto t0 = Clock::now();
    PolishResult polish =
        PolishByShooting(in_.metric, p_.q0, image.target,
                         *screened[static_cast<size_t>(fresh[static_cast<size_t>(f)])].v0,
                         s_.polish_tolerance, p_.nodes, in_.control.stop);
    if (polish.stop_reason != StopReason::kNone) {
      stopped[static_cast<size_t>(f)] = 1;
      c.result.outcome = OutcomeFromStop(polish.stop_reason);
      c.result.message = "fan shot stopped: " + polish.message;
      return;
    }
    if (!polish.succeeded || !Inside(polish.nodes, in_.lower, in_.upper)) return;
    TwoPointResult r = seed.result;
    r.iterations = 0;
    r.timings = {};
    r.timings.polish_s = Seconds(t0, Clock::now());
    r.nodes = std::move(polish.nodes);
    r.nodes.front() = p_.q0;
    r.nodes.back() = image.target;
    r.v0 = polish.v0;
    r.polish_iterations = polish.iterations;
    r.endpoint_residual = polish.residual;
    const double speed_sq = SpeedSq(r.v0);
    r.length = std::sqrt(speed_sq);
    r.energy = 0.5 * speed_sq;
    r.outcome = TwoPointOutcome::kConverged;
    c.result = std::move(r);
    c.verified = true;
  });
  report_.polished += static_cast<int>(fresh.size());
  std::vector<Candidate> kept;
  for (size_t i = 0; i < out.size(); ++i) {
    if (stopped[i] || out[i].verified) {
      if (out[i].verified) Account(out[i].result);
      kept.push_back(std::move(out[i]));
    }
  }
  return kept;
}

std::optional<Eigen::VectorXd> Search::ScreenByShooting(const Eigen::VectorXd& q0,
                                                        const Eigen::VectorXd& target,
                                                        Eigen::VectorXd v,
                                                        StopReason* stopped) const {
  double previous = kInf;
  Eigen::VectorXd last_v = v, last_step;
  for (int it = 0, halvings = 0; it < params_.fan_iterations;) {
    const ShotResult shot =
        ShootGeodesic(in_.metric, q0, v, kScreenRtol, true, in_.control.stop, 0);
    if (shot.stopped != StopReason::kNone) {
      *stopped = shot.stopped;
      return std::nullopt;
    }
    const double norm = shot.ok ? MaxAbs(shot.q_end - target) : kInf;
    if (!(norm < previous)) {
      // Worse (or off the metric's domain): halve the last step.
      if (last_step.size() == 0 || ++halvings > kScreenHalvings) return std::nullopt;
      last_step *= 0.5;
      v = last_v + last_step;
      continue;
    }
    if (norm <= kScreenResidual) return v;
    halvings = 0;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(shot.jacobian);
    const Eigen::VectorXd step = -lu.solve(shot.q_end - target);
    if (!step.allFinite() || !(std::abs(lu.determinant()) > 1e-300)) return std::nullopt;
    previous = norm;
    last_v = v;
    last_step = step;
    v += step;
    ++it;
  }
  return std::nullopt;
}

TwoPointResult Search::Finish(std::vector<Candidate> candidates) {
  // Distinct in the order found (a geodesic keeps the start that found it first), then shortest
  // first; equal lengths keep that order.
  std::vector<const Candidate*> distinct;
  for (const Candidate& c : candidates) {
    bool seen = false;
    for (const Candidate* d : distinct) {
      seen = seen || SameGeodesic(c.result, d->result, kSameLength, kSameV0);
    }
    if (!seen) distinct.push_back(&c);
  }
  std::stable_sort(distinct.begin(), distinct.end(), [](const Candidate* a, const Candidate* b) {
    return a->result.length < b->result.length;
  });
  report_.geodesics_found = static_cast<int>(distinct.size());
  for (const Candidate* c : distinct) {
    if (static_cast<int>(report_.geodesics.size()) >= TwoPointSearchReport::kMaxReported) break;
    FoundGeodesic f;
    f.length = c->result.length;
    f.wrap = c->result.wrap;
    f.q1_target = c->result.q1_target;
    f.v0 = c->result.v0;
    f.verified = c->verified;
    f.endpoint_residual = c->verified ? c->result.endpoint_residual : kNaN;
    f.start = c->kind;
    report_.geodesics.push_back(std::move(f));
  }
  TwoPointResult answer = distinct.front()->result;
  answer.iterations = iterations_;
  const double setup_s = answer.timings.setup_s;
  answer.timings = timings_;
  answer.timings.setup_s = setup_s;
  return answer;
}

std::optional<TwoPointResult> Search::Run() {
  rng_.seed(s_.search_seed);
  MetricEval eval;
  eval.Resize(n_, 0);
  in_.metric.Evaluate(p_.q0, 0, &eval);
  g0_ = eval.g;
  SetUpImages();
  // An image whose target the metric is not definite at cannot be solved towards.
  GeometryWorkspace ws;
  const auto definite = [&](const Image& image) {
    return image.target == p_.q1 || CheckPositiveDefinite(in_.metric, image.target, "q1", &ws).ok();
  };
  if (!definite(images_[0])) return std::nullopt;

  // Round 1: the home image.
  const std::vector<Start> home_starts = HomeStarts();
  std::vector<TwoPointResult> coarse = SolveAll(home_starts, false);
  if (const TwoPointResult* stop = Stopped(coarse)) return *stop;
  std::vector<int> coarse_image(coarse.size(), 0);
  std::vector<const char*> coarse_kind;
  for (const Start& s : home_starts) coarse_kind.push_back(s.kind);
  report_.images_searched = 1;
  Progress();

  const auto best_coarse = [&]() -> int {
    int best = -1;
    for (size_t i = 0; i < coarse.size(); ++i) {
      if (coarse[i].outcome != TwoPointOutcome::kConverged) continue;
      if (best < 0 || coarse[i].length < coarse[static_cast<size_t>(best)].length) {
        best = static_cast<int>(i);
      }
    }
    return best;
  };

  // Round 2: other images the bound cannot exclude, nearest (by bound) first.
  int best = best_coarse();
  const double limit = best >= 0 ? kCoarseMargin * coarse[static_cast<size_t>(best)].length : kInf;
  EnumerateOthers(limit);
  double missed = images_.size() > 1 ? kInf : kNaN;
  if (images_.size() > 1) {
    std::vector<int> chosen;
    int excluded = 0;
    for (size_t i = 1; i < images_.size(); ++i) {
      const bool wanted = images_[i].bound < limit &&
                          static_cast<int>(chosen.size()) < params_.max_images &&
                          definite(images_[i]);
      if (wanted) {
        chosen.push_back(static_cast<int>(i));
      } else {
        ++excluded;
        missed = std::min(missed, bound_.available ? images_[i].bound : 0.0);
      }
    }
    if (!bound_.available) missed = kNaN;
    report_.images_excluded = excluded;
    if (!chosen.empty() && best >= 0) {
      const std::vector<Start> starts = ImageStarts(chosen, coarse[static_cast<size_t>(best)],
                                                    coarse_image[static_cast<size_t>(best)]);
      std::vector<TwoPointResult> more = SolveAll(starts, false);
      if (const TwoPointResult* stop = Stopped(more)) return *stop;
      for (size_t i = 0; i < more.size(); ++i) {
        coarse.push_back(std::move(more[i]));
        coarse_image.push_back(starts[i].image);
        coarse_kind.push_back(starts[i].kind);
      }
      report_.images_searched += static_cast<int>(chosen.size());
      Progress();
    } else if (!chosen.empty()) {
      // Nothing converged at home: the others from their straight lines.
      std::vector<Start> starts;
      for (int idx : chosen) starts.push_back({idx, "image", {}});
      std::vector<TwoPointResult> more = SolveAll(starts, false);
      if (const TwoPointResult* stop = Stopped(more)) return *stop;
      for (size_t i = 0; i < more.size(); ++i) {
        coarse.push_back(std::move(more[i]));
        coarse_image.push_back(starts[i].image);
        coarse_kind.push_back(starts[i].kind);
      }
      report_.images_searched += static_cast<int>(chosen.size());
      Progress();
    }
  }
  if (bound_.available && images_.size() > 1) missed = std::min(missed, tail_bound_);
  report_.missed_lower_bound = missed;
  if (!bound_.available && wrap_usable_ && images_.size() > 1) {
    report_.note = "no length bound for the wrap-around images (" + bound_.why_not +
                   "): the nearest " + std::to_string(report_.images_searched) +
                   " images were searched";
  }

  // Round 3: refine the distinct coarse minima within the margin of the best.
  best = best_coarse();
  if (best < 0) {
    // Nothing converged: report the straight-line solve towards the home image as it ended.
    TwoPointResult r = SolveAll({Start{0, "straight", {}}}, true).front();
    r.search = report_;
    return r;
  }
  std::vector<size_t> order;
  for (size_t i = 0; i < coarse.size(); ++i) {
    if (coarse[i].outcome == TwoPointOutcome::kConverged) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return coarse[a].length < coarse[b].length; });
  std::vector<std::pair<int, const TwoPointResult*>> picks;
  std::vector<const char*> pick_kinds;
  std::vector<size_t> picked;
  const double best_length = coarse[static_cast<size_t>(best)].length;
  for (size_t i : order) {
    if (static_cast<int>(picks.size()) >= params_.polish_count) break;
    if (!(coarse[i].length <= params_.polish_margin * best_length)) break;
    bool seen = false;
    for (size_t j : picked) {
      seen = seen || SameGeodesic(coarse[i], coarse[j], kCoarseSameLength, kCoarseSameV0);
    }
    if (seen) continue;
    picked.push_back(i);
    picks.push_back({coarse_image[i], &coarse[i]});
    pick_kinds.push_back(coarse_kind[i]);
  }
  std::vector<Candidate> refined = Refine(picks, pick_kinds);
  for (const Candidate& c : refined) {
    if (IsStop(c.result.outcome)) return c.result;
  }
  Progress();
  std::vector<Candidate> candidates;
  for (Candidate& c : refined) {
    if (c.result.outcome != TwoPointOutcome::kConverged) continue;
    // A discrete answer competes only where no polish could verify one (no polish asked for,
    // vias, no second derivatives, or a joint bound active).
    if (c.verified || !can_polish_ || c.result.constrained) candidates.push_back(std::move(c));
  }

  // Round 4: Newton shooting from a fan around the best verified geodesics.
  std::vector<const Candidate*> seeds;
  {
    std::vector<const Candidate*> verified;
    for (const Candidate& c : candidates) {
      if (c.verified) verified.push_back(&c);
    }
    std::stable_sort(verified.begin(), verified.end(), [](const Candidate* a, const Candidate* b) {
      return a->result.length < b->result.length;
    });
    for (const Candidate* c : verified) {
      bool seen = false;
      for (const Candidate* d : seeds)
        seen = seen || SameGeodesic(c->result, d->result, kSameLength, kSameV0);
      if (!seen && static_cast<int>(seeds.size()) < params_.fan_seeds) seeds.push_back(c);
    }
  }
  if (!seeds.empty() && !params_.fan_angles.empty()) {
    std::vector<const Candidate*> known;
    for (const Candidate& c : candidates) {
      if (c.verified) known.push_back(&c);
    }
    std::vector<Candidate> fanned = Fan(seeds, known);
    for (Candidate& c : fanned) {
      if (IsStop(c.result.outcome)) return c.result;
      candidates.push_back(std::move(c));
    }
    Progress();
  }
  if (candidates.empty()) {
    // The coarse minima did not survive refinement: the best coarse one at full N, as it ends.
    TwoPointResult r = in_.solve_target(
        [&] {
          TwoPointProblem full = p_;
          full.sampling.reset();
          full.initial_guess = Resample(coarse[static_cast<size_t>(best)].nodes, p_.nodes);
          full.initial_guess.front() = p_.q0;
          full.initial_guess.back() =
              images_[static_cast<size_t>(coarse_image[static_cast<size_t>(best)])].target;
          return full;
        }(),
        [&] {
          TwoPointSettings s = s_;
          s.search = TwoPointSearch::kLocal;
          return s;
        }(),
        images_[static_cast<size_t>(coarse_image[static_cast<size_t>(best)])].target, silent_);
    r.q1_target = images_[static_cast<size_t>(coarse_image[static_cast<size_t>(best)])].target;
    r.wrap = images_[static_cast<size_t>(coarse_image[static_cast<size_t>(best)])].wrap;
    Account(r);
    report_.starts += 1;
    r.iterations = iterations_;
    r.search = report_;
    return r;
  }
  TwoPointResult answer = Finish(std::move(candidates));
  answer.search = report_;
  return answer;
}

}  // namespace

Wrap NearestWrap(const TwoPointProblem& p, Eigen::VectorXd* target) {
  const int n = static_cast<int>(p.q0.size());
  Wrap wrap(static_cast<size_t>(n), 0);
  *target = p.q1;
  if (!p.limits) return wrap;
  for (int i = 0; i < n; ++i) {
    if (!p.limits->IsPeriodic(i)) continue;
    // As the local search does (solve.cc, WrapCandidates): reduced modulo 2π in floating point
    // (std::remainder is exact), the target q0 + the reduced difference, k an exact int64.
    const double reduced = std::remainder(p.q1[i] - p.q0[i], kTwoPi);
    if (reduced == p.q1[i] - p.q0[i]) continue;
    (*target)[i] = p.q0[i] + reduced;
    wrap[static_cast<size_t>(i)] = std::llround(((*target)[i] - p.q1[i]) / kTwoPi);
  }
  return wrap;
}

std::optional<TwoPointResult> SearchShortest(const SearchInput& in) {
  Search search(in);
  return search.Run();
}

}  // namespace geodesic::internal
