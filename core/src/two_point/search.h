#pragma once
// The multi-start search of the two-point solver (TwoPointSearch::kMultiStart, kExhaustive); the
// design is described in search.cc. It drives the per-target pipeline of solve.cc (discrete solve,
// polish, measurement) through a function, so that the pipeline stays in one place.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geodesic/two_point.h"

namespace geodesic::internal {

/// The per-target pipeline of solve.cc for a variant of the problem: the discrete solve from
/// problem.initial_guess (or the straight line) towards `target`, the polish when the settings
/// ask for it and it can run, and the measurement of the answer. Thread-safe.
using TargetSolveFn =
    std::function<TwoPointResult(const TwoPointProblem& problem, const TwoPointSettings& settings,
                                 const Eigen::VectorXd& target, const SolveControl& control)>;

struct SearchInput {
  const Metric& metric;
  const TwoPointProblem& problem;
  const TwoPointSettings& settings;
  const Eigen::VectorXd& lower;  ///< per-joint bounds, ±inf when unbounded
  const Eigen::VectorXd& upper;
  const SolveControl& control;
  TargetSolveFn solve_target;
};

/// The shortest geodesic the search finds, with result.search filled in (and q1_target, wrap).
/// A stopped search returns the stopped solve (outcome kCancelled or kDeadline); a search in
/// which nothing converged returns the straight-line solve towards the nearest image with its
/// outcome. nullopt when the metric is definite at no image of q1 that was tried.
std::optional<TwoPointResult> SearchShortest(const SearchInput& in);

/// k per joint: an image q1 + 2πk of the goal.
using Wrap = std::vector<std::int64_t>;

/// The nearest image of q1 per periodic joint (k with |q1 + 2πk − q0| <= π), 0 elsewhere; and
/// *target = that image, computed as q0 + (q1 − q0 reduced modulo 2π), without cancellation for
/// a huge q1.
Wrap NearestWrap(const TwoPointProblem& problem, Eigen::VectorXd* target);

}  // namespace geodesic::internal
