#include "two_point/energy.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace geodesic::internal {

DiscreteEnergy::DiscreteEnergy(const Metric& metric, int segments)
    : metric_(metric), n_(metric.dim()), segments_(segments), h_(1.0 / segments) {
  eval_.Resize(n_, std::min(2, metric.max_order()));
  grad_.resize((segments_ + 1) * n_);
  mid_.resize(n_);
  d_.resize(n_);
  gd_.resize(n_);
  c_.resize(n_);
  a_.resize(n_, n_);
  dmat_.resize(n_, n_);
  sym_.resize(n_, n_);
}

void DiscreteEnergy::SetNodes(const Eigen::Ref<const Eigen::VectorXd>& x) {
  x_ = x;
  evaluated_order_ = -1;
}

void DiscreteEnergy::Ensure(int order) {
  if (evaluated_order_ >= order) return;
  GEODESIC_DCHECK(order <= metric_.max_order(),
                  "the energy's derivatives need the metric's derivatives of the same order");
  GEODESIC_DCHECK(x_.size() == (segments_ + 1) * n_, "SetNodes() before evaluating");
  if (order == 2 && hessian_.empty()) {
    const size_t block = static_cast<size_t>(n_) * n_;
    hessian_storage_.resize(3 * block * segments_);
    hessian_.reserve(segments_);
    for (size_t k = 0; k < static_cast<size_t>(segments_); ++k) {
      double* p = hessian_storage_.data() + 3 * block * k;
      hessian_.push_back({SegmentHessian::Block(p, n_, n_),
                          SegmentHessian::Block(p + block, n_, n_),
                          SegmentHessian::Block(p + 2 * block, n_, n_)});
    }
  }
  double energy = 0.0, length = 0.0;
  if (order >= 1) grad_.setZero();
  for (int k = 0; k < segments_; ++k) {
    mid_ = 0.5 * (x_.segment(k * n_, n_) + x_.segment((k + 1) * n_, n_));
    d_ = x_.segment((k + 1) * n_, n_) - x_.segment(k * n_, n_);
    metric_.Evaluate(mid_, order, &eval_);
    gd_.noalias() = eval_.g * d_;
    const double dgd = d_.dot(gd_);
    energy += dgd;
    length += std::sqrt(std::max(0.0, dgd));
    if (order < 1) continue;
    // ∂e/∂b = (g d)/h + c/(4h), ∂e/∂a = −(g d)/h + c/(4h), c_i = dᵀ ∂_i g d.
    for (int i = 0; i < n_; ++i) c_[i] = d_.dot(eval_.dg[static_cast<size_t>(i)] * d_);
    grad_.segment(k * n_, n_) += (-gd_ + 0.25 * c_) / h_;
    grad_.segment((k + 1) * n_, n_) += (gd_ + 0.25 * c_) / h_;
    if (order < 2) continue;
    for (int j = 0; j < n_; ++j) a_.col(j).noalias() = eval_.dg[static_cast<size_t>(j)] * d_;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j <= i; ++j) {
        dmat_(i, j) = d_.dot(eval_.d2g[static_cast<size_t>(i * n_ + j)] * d_);
        dmat_(j, i) = dmat_(i, j);
      }
    }
    SegmentHessian& s = hessian_[static_cast<size_t>(k)];
    sym_ = 0.5 * (a_ + a_.transpose());
    s.bb = (eval_.g + sym_ + 0.125 * dmat_) / h_;
    s.aa = (eval_.g - sym_ + 0.125 * dmat_) / h_;
    s.ba = (-eval_.g + 0.5 * (a_ - a_.transpose()) + 0.125 * dmat_) / h_;
  }
  energy_ = 0.5 * energy / h_;
  length_ = length;
  metric_evaluations_ += segments_;
  evaluated_order_ = order;
}

double DiscreteEnergy::Energy() {
  Ensure(0);
  return energy_;
}

double DiscreteEnergy::Length() {
  Ensure(0);
  return length_;
}

void DiscreteEnergy::Gradient(Eigen::VectorXd* grad) {
  Ensure(1);
  *grad = grad_;
}

const std::vector<SegmentHessian>& DiscreteEnergy::Hessian() {
  Ensure(2);
  return hessian_;
}

}  // namespace geodesic::internal
