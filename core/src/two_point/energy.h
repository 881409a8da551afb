#pragma once
// The discrete curve energy of the two-point solver (midpoint rule) with its exact gradient and
// block-tridiagonal Hessian. Independent of Ipopt so that it can be tested on its own.
//
// Nodes q_0 .. q_N (N segments, h = 1/N) of dimension n. With d_k = q_{k+1} - q_k and
// m_k = (q_k + q_{k+1}) / 2, the energy is
//   E = 1/(2h) Σ_k d_kᵀ g(m_k) d_k,
// a second-order approximation of ½ ∫₀¹ q'ᵀ g q' ds.
//
// Per segment e(a, b) = 1/(2h) dᵀ g(m) d with d = b - a, m = (a + b)/2. With A_ij = (∂_j g d)_i
// and D_ij = dᵀ ∂_i∂_j g d:
//   ∂e/∂b = (g d)/h + c/(4h), ∂e/∂a = -(g d)/h + c/(4h), c_i = dᵀ ∂_i g d,
//   ∂²e/∂b∂b = [g + ½(A + Aᵀ) + D/8]/h, ∂²e/∂a∂a = [g - ½(A + Aᵀ) + D/8]/h,
//   ∂²e/∂b_i∂a_j = [-g + ½(A - Aᵀ) + D/8]_ij / h.

#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"

namespace geodesic::internal {

/// Per-segment second derivatives of the energy, the blocks of the block-tridiagonal Hessian.
/// Views into one contiguous buffer owned by DiscreteEnergy (no allocation per segment).
struct SegmentHessian {
  using Block = Eigen::Map<Eigen::MatrixXd>;
  Block aa, bb, ba;  ///< ∂²e/∂a∂a, ∂²e/∂b∂b, ∂²e/∂b∂a (rows b, columns a)
};

/// Evaluates the discrete energy of a node set. One pass over the segments evaluates the metric
/// at each midpoint once, to the highest order asked for so far, and accumulates the energy,
/// length, gradient and (order 2) Hessian blocks from it; f, ∇f and ∇²f at the same nodes share
/// that pass. Storage is allocated once, in the constructor. Not thread-safe (one per solve).
class DiscreteEnergy {
 public:
  DiscreteEnergy(const Metric& metric, int segments);

  int segments() const { return segments_; }
  int dim() const { return n_; }

  /// Sets the nodes (segments()+1 configurations, stacked: node k is x.segment(k*n, n)).
  void SetNodes(const Eigen::Ref<const Eigen::VectorXd>& x);

  /// Runs the pass at this derivative order now (0: energy and length, 1: + gradient,
  /// 2: + Hessian), so that a caller who will need all of them pays for one metric evaluation
  /// per segment.
  void Prefetch(int order) { Ensure(order); }

  double Energy();
  /// Discrete length Σ_k √(d_kᵀ g(m_k) d_k) (midpoint rule).
  double Length();
  /// Gradient with respect to all nodes, size (segments()+1)·n.
  void Gradient(Eigen::VectorXd* grad);
  /// Hessian blocks of every segment.
  const std::vector<SegmentHessian>& Hessian();

  long metric_evaluations() const { return metric_evaluations_; }

 private:
  void Ensure(int order);

  const Metric& metric_;
  int n_;
  int segments_;
  double h_;
  Eigen::VectorXd x_;
  int evaluated_order_ = -1;
  double energy_ = 0.0, length_ = 0.0;
  Eigen::VectorXd grad_;
  std::vector<double> hessian_storage_;  ///< 3 n×n blocks per segment, allocated on first use
  std::vector<SegmentHessian> hessian_;
  MetricEval eval_;
  Eigen::VectorXd mid_, d_, gd_, c_;
  Eigen::MatrixXd a_, dmat_, sym_;
  long metric_evaluations_ = 0;
};

}  // namespace geodesic::internal
