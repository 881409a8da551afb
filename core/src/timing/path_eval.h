#pragma once
// Evaluation of a GeometricPath with reusable buffers, including q''' (the path's own, or central
// differences of its q'').

#include <Eigen/Core>

#include "geodesic/time_optimal.h"

namespace geodesic::internal {

/// Step in s of the q''' differences: error h²/6·|q⁽⁵⁾| from truncation plus ~eps/h·|q''| from
/// rounding, both ~1e-11 relative for paths with a few oscillations on [0, 1].
inline constexpr double kThirdDerivativeStep = 1e-5;

class PathDerivatives {
 public:
  explicit PathDerivatives(const GeometricPath& path)
      : path_(path),
        dq_(path.dim()),
        ddq_(path.dim()),
        dddq_(path.dim()),
        plus_(path.dim()),
        minus_(path.dim()) {}

  /// q' and q'' at s ∈ [0, 1] (and q into *q when not null).
  void Evaluate(double s, Eigen::VectorXd* q = nullptr) { path_.Evaluate(s, q, &dq_, &ddq_); }

  /// q''' at s, after Evaluate(s) (the differences reuse q''(s) at the ends of [0, 1]).
  void EvaluateThird(double s) {
    if (path_.EvaluateThirdDerivative(s, &dddq_)) return;
    const double h = kThirdDerivativeStep;
    if (s - h >= 0.0 && s + h <= 1.0) {
      path_.Evaluate(s + h, nullptr, nullptr, &plus_);
      path_.Evaluate(s - h, nullptr, nullptr, &minus_);
      dddq_ = (plus_ - minus_) / (2.0 * h);
    } else if (s + 2.0 * h <= 1.0) {  // one-sided, second order
      path_.Evaluate(s + h, nullptr, nullptr, &plus_);
      path_.Evaluate(s + 2.0 * h, nullptr, nullptr, &minus_);
      dddq_ = (-3.0 * ddq_ + 4.0 * plus_ - minus_) / (2.0 * h);
    } else {
      path_.Evaluate(s - h, nullptr, nullptr, &plus_);
      path_.Evaluate(s - 2.0 * h, nullptr, nullptr, &minus_);
      dddq_ = (3.0 * ddq_ - 4.0 * plus_ + minus_) / (2.0 * h);
    }
  }

  const Eigen::VectorXd& dq() const { return dq_; }
  const Eigen::VectorXd& ddq() const { return ddq_; }
  const Eigen::VectorXd& dddq() const { return dddq_; }

 private:
  const GeometricPath& path_;
  Eigen::VectorXd dq_, ddq_, dddq_, plus_, minus_;
};

}  // namespace geodesic::internal
