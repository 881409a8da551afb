#include "two_point_energy_internal.h"

#include <cmath>

namespace geodesic::internal {

DiscreteEnergy::DiscreteEnergy(const Metric& metric, int segments)
    : metric_(metric),
      n_(metric.dim()),
      segments_(segments),
      h_(1.0 / segments),
      evals_(static_cast<size_t>(segments)),
      hessian_(static_cast<size_t>(segments)) {
  mid_.resize(n_);
  d_.resize(n_);
  gd_.resize(n_);
  c_.resize(n_);
  a_.resize(n_, n_);
  dmat_.resize(n_, n_);
}

void DiscreteEnergy::SetNodes(const Eigen::Ref<const Eigen::VectorXd>& x) {
  x_ = x;
  evaluated_order_ = -1;
  hessian_valid_ = false;
}

void DiscreteEnergy::Ensure(int order) {
  if (evaluated_order_ >= order) return;
  for (int k = 0; k < segments_; ++k) {
    mid_ = 0.5 * (x_.segment(k * n_, n_) + x_.segment((k + 1) * n_, n_));
    evals_[k].Resize(n_, order);
    metric_.Evaluate(mid_, order, &evals_[k]);
  }
  metric_evaluations_ += segments_;
  evaluated_order_ = order;
}

double DiscreteEnergy::Energy() {
  Ensure(0);
  double sum = 0.0;
  for (int k = 0; k < segments_; ++k) {
    d_ = x_.segment((k + 1) * n_, n_) - x_.segment(k * n_, n_);
    sum += d_.dot(evals_[k].g * d_);
  }
  return 0.5 * sum / h_;
}

double DiscreteEnergy::Length() {
  Ensure(0);
  double sum = 0.0;
  for (int k = 0; k < segments_; ++k) {
    d_ = x_.segment((k + 1) * n_, n_) - x_.segment(k * n_, n_);
    sum += std::sqrt(std::max(0.0, d_.dot(evals_[k].g * d_)));
  }
  return sum;
}

void DiscreteEnergy::Gradient(Eigen::VectorXd* grad) {
  Ensure(1);
  grad->setZero((segments_ + 1) * n_);
  for (int k = 0; k < segments_; ++k) {
    const MetricEval& e = evals_[k];
    d_ = x_.segment((k + 1) * n_, n_) - x_.segment(k * n_, n_);
    gd_.noalias() = e.g * d_;
    for (int i = 0; i < n_; ++i) c_[i] = d_.dot(e.dg[i] * d_);
    grad->segment(k * n_, n_) += (-gd_ + 0.25 * c_) / h_;
    grad->segment((k + 1) * n_, n_) += (gd_ + 0.25 * c_) / h_;
  }
}

const std::vector<SegmentHessian>& DiscreteEnergy::Hessian() {
  if (hessian_valid_) return hessian_;
  Ensure(2);
  for (int k = 0; k < segments_; ++k) {
    const MetricEval& e = evals_[k];
    d_ = x_.segment((k + 1) * n_, n_) - x_.segment(k * n_, n_);
    for (int j = 0; j < n_; ++j) a_.col(j).noalias() = e.dg[j] * d_;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j <= i; ++j) {
        dmat_(i, j) = d_.dot(e.d2g[i * n_ + j] * d_);
        dmat_(j, i) = dmat_(i, j);
      }
    }
    SegmentHessian& s = hessian_[k];
    const Eigen::MatrixXd sym = 0.5 * (a_ + a_.transpose());
    s.bb = (e.g + sym + 0.125 * dmat_) / h_;
    s.aa = (e.g - sym + 0.125 * dmat_) / h_;
    s.ba = (-e.g + 0.5 * (a_ - a_.transpose()) + 0.125 * dmat_) / h_;
  }
  hessian_valid_ = true;
  return hessian_;
}

}  // namespace geodesic::internal
