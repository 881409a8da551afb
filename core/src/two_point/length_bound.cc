#include "two_point/length_bound.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace geodesic::internal {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxGriddedJoints = 3;
// Cells per gridded joint, by the number of gridded joints (about 500 cells at most).
constexpr int kCellsPerJoint[kMaxGriddedJoints + 1] = {1, 32, 16, 8};
constexpr double kRemainderSafety = 1.5;
constexpr int kProbePoints = 4;
// Cells are split until their bound reaches this share of the best possible (the smallest
// λ_min seen), at most this many times.
constexpr double kSplitTarget = 0.8;
constexpr int kMaxSplits = 4;

// Smallest eigenvalue of a small symmetric matrix.
double SmallestEigenvalue(const Eigen::MatrixXd& m) {
  if (m.rows() == 1) return m(0, 0);
  if (m.rows() == 2) {
    const double mean = 0.5 * (m(0, 0) + m(1, 1));
    const double half = 0.5 * (m(0, 0) - m(1, 1));
    return mean - std::hypot(half, m(0, 1));
  }
  if (m.rows() == 3) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(Eigen::Matrix3d(m), Eigen::EigenvaluesOnly);
    return es.eigenvalues()[0];
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

// A deterministic point of the box for the dependence probes (a fixed low-discrepancy pattern).
Eigen::VectorXd ProbePoint(int p, const std::vector<double>& lo, const std::vector<double>& width) {
  const int n = static_cast<int>(lo.size());
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) {
    const double frac = std::fmod(0.1234 + 0.6180339887 * (p + 1) * (i + 1.3), 1.0);
    q[i] = lo[static_cast<size_t>(i)] + frac * width[static_cast<size_t>(i)];
  }
  return q;
}

}  // namespace

double LengthBound::Of(const Eigen::VectorXd& delta) const {
  if (!available) return 0.0;
  return std::sqrt(std::max(0.0, delta.dot(a * delta)));
}

LengthBound ComputeLengthBound(const Metric& metric, const std::vector<bool>& periodic,
                               const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  LengthBound out;
  const int n = metric.dim();
  if (metric.max_order() < 2) {
    out.why_not = "the metric has no exact second derivatives";
    return out;
  }
  std::vector<double> lo(static_cast<size_t>(n)), width(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const size_t ii = static_cast<size_t>(i);
    if (periodic[ii]) {
      lo[ii] = 0.0;
      width[ii] = kTwoPi;
    } else if (std::isfinite(lower[i]) && std::isfinite(upper[i])) {
      lo[ii] = lower[i];
      width[ii] = upper[i] - lower[i];
    } else {
      out.why_not = "joint " + std::to_string(i) + " is neither periodic nor bounded";
      return out;
    }
  }

  // Joints g depends on.
  MetricEval eval;
  eval.Resize(n, 2);
  std::vector<int> gridded;
  {
    std::vector<bool> depends(static_cast<size_t>(n), false);
    for (int p = 0; p < kProbePoints; ++p) {
      metric.Evaluate(ProbePoint(p, lo, width), 1, &eval);
      const double scale = 1e-12 * (1.0 + eval.g.cwiseAbs().maxCoeff());
      for (int k = 0; k < n; ++k) {
        if (eval.dg[static_cast<size_t>(k)].cwiseAbs().maxCoeff() > scale) {
          depends[static_cast<size_t>(k)] = true;
        }
      }
    }
    for (int k = 0; k < n; ++k) {
      if (depends[static_cast<size_t>(k)]) gridded.push_back(k);
    }
  }
  const int d = static_cast<int>(gridded.size());
  if (d > kMaxGriddedJoints) {
    out.why_not = "the metric depends on " + std::to_string(d) + " joints (a grid over more than " +
                  std::to_string(kMaxGriddedJoints) + " costs more than the search)";
    return out;
  }
  const int per_joint = kCellsPerJoint[d];
  int cells = 1;
  for (int j = 0; j < d; ++j) cells *= per_joint;
  std::vector<double> half(static_cast<size_t>(d));
  for (int j = 0; j < d; ++j) {
    half[static_cast<size_t>(j)] =
        0.5 * width[static_cast<size_t>(gridded[static_cast<size_t>(j)])] / per_joint;
  }

  // Pass 1: g, ∂g and ∂²g at every cell centre (joints g does not depend on at the box's start).
  struct Cell {
    Eigen::VectorXd q;
    Eigen::MatrixXd g;
    std::vector<Eigen::MatrixXd> dg;   // gridded joints only
    std::vector<Eigen::MatrixXd> d2g;  // j * d + l
  };
  std::vector<Cell> grid(static_cast<size_t>(cells));
  Eigen::MatrixXd inverse_sum = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd q(n);
  for (int c = 0; c < cells; ++c) {
    for (int i = 0; i < n; ++i) q[i] = lo[static_cast<size_t>(i)];
    int rest = c;
    for (int j = 0; j < d; ++j) {
      const int idx = rest % per_joint;
      rest /= per_joint;
      const size_t jj = static_cast<size_t>(j);
      q[gridded[jj]] = lo[static_cast<size_t>(gridded[jj])] + (2 * idx + 1) * half[jj];
    }
    metric.Evaluate(q, d > 0 ? 2 : 0, &eval);
    Cell& cell = grid[static_cast<size_t>(c)];
    cell.q = q;
    cell.g = eval.g;
    for (int j = 0; j < d; ++j) {
      cell.dg.push_back(eval.dg[static_cast<size_t>(gridded[static_cast<size_t>(j)])]);
      for (int l = 0; l < d; ++l) {
        cell.d2g.push_back(eval.d2g[static_cast<size_t>(gridded[static_cast<size_t>(j)] * n +
                                                        gridded[static_cast<size_t>(l)])]);
      }
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(eval.g);
    if (llt.info() != Eigen::Success || !(CholeskyRcond(llt) > 1e-12)) {
      out.why_not = "the metric is (nearly) singular in the box";
      return out;
    }
    inverse_sum += llt.solve(Eigen::MatrixXd::Identity(n, n));
  }
  const Eigen::MatrixXd h = (inverse_sum / cells).inverse();
  const Eigen::LLT<Eigen::MatrixXd> h_llt(h);
  if (h_llt.info() != Eigen::Success) {
    out.why_not = "the harmonic mean of the metric is not positive definite";
    return out;
  }
  const Eigen::MatrixXd li = h_llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  const auto scaled = [&li](const Eigen::MatrixXd& m) -> Eigen::MatrixXd {
    return li * m * li.transpose();
  };

  // The Taylor remainder of each cell, with the second derivatives' supremum over the cell
  // estimated from the cell and its neighbours (across the period on periodic joints).
  std::vector<std::vector<double>> second(static_cast<size_t>(cells));
  for (int c = 0; c < cells; ++c) {
    second[static_cast<size_t>(c)].resize(static_cast<size_t>(d * d));
    for (int jl = 0; jl < d * d; ++jl) {
      second[static_cast<size_t>(c)][static_cast<size_t>(jl)] =
          scaled(grid[static_cast<size_t>(c)].d2g[static_cast<size_t>(jl)]).norm();
    }
  }
  std::vector<int> stride(static_cast<size_t>(d), 1);
  for (int j = 1; j < d; ++j)
    stride[static_cast<size_t>(j)] = stride[static_cast<size_t>(j - 1)] * per_joint;
  std::vector<std::vector<double>> sups(static_cast<size_t>(cells));
  int neighbourhood = 1;
  for (int j = 0; j < d; ++j) neighbourhood *= 3;
  for (int c = 0; c < cells; ++c) {
    std::vector<double> sup(static_cast<size_t>(d * d), 0.0);
    for (int nb = 0; nb < neighbourhood; ++nb) {
      int other = 0;
      bool valid = true;
      int code = nb;
      for (int j = 0; j < d; ++j) {
        const int step = code % 3 - 1;
        code /= 3;
        const int idx = (c / stride[static_cast<size_t>(j)]) % per_joint;
        int moved = idx + step;
        if (periodic[static_cast<size_t>(gridded[static_cast<size_t>(j)])]) {
          moved = (moved + per_joint) % per_joint;
        } else if (moved < 0 || moved >= per_joint) {
          valid = false;
        }
        other += moved * stride[static_cast<size_t>(j)];
      }
      if (!valid) continue;
      for (int jl = 0; jl < d * d; ++jl) {
        sup[static_cast<size_t>(jl)] =
            std::max(sup[static_cast<size_t>(jl)],
                     second[static_cast<size_t>(other)][static_cast<size_t>(jl)]);
      }
    }
    sups[static_cast<size_t>(c)] = std::move(sup);
  }

  // Pass 2: per cell, the linear model's minimum over its vertices minus the remainder. A cell
  // whose bound falls well below the smallest λ_min seen at any centre (an upper bound on t) is
  // split in 2^d (the remainder shrinks 4× per split), down to kMaxSplits levels.
  double upper_t = std::numeric_limits<double>::infinity();
  for (const Cell& cell : grid) upper_t = std::min(upper_t, SmallestEigenvalue(scaled(cell.g)));
  const double wanted = kSplitTarget * upper_t;
  MetricEval sub;
  sub.Resize(n, 1);
  const std::function<double(const Eigen::VectorXd&, const Eigen::MatrixXd&,
                             const std::vector<Eigen::MatrixXd>&, const std::vector<double>&,
                             const std::vector<double>&, int)>
      cell_bound = [&](const Eigen::VectorXd& centre, const Eigen::MatrixXd& g,
                       const std::vector<Eigen::MatrixXd>& dg, const std::vector<double>& hw,
                       const std::vector<double>& sup, int depth) -> double {
    const Eigen::MatrixXd c0 = scaled(g);
    std::vector<Eigen::MatrixXd> slopes(static_cast<size_t>(d));
    for (int j = 0; j < d; ++j) {
      slopes[static_cast<size_t>(j)] =
          hw[static_cast<size_t>(j)] * scaled(dg[static_cast<size_t>(j)]);
    }
    double lin = std::numeric_limits<double>::infinity();
    for (int vertex = 0; vertex < (1 << d); ++vertex) {
      Eigen::MatrixXd m = c0;
      for (int j = 0; j < d; ++j) {
        if ((vertex >> j) & 1) {
          m += slopes[static_cast<size_t>(j)];
        } else {
          m -= slopes[static_cast<size_t>(j)];
        }
      }
      lin = std::min(lin, SmallestEigenvalue(m));
    }
    double remainder = 0.0;
    for (int j = 0; j < d; ++j) {
      for (int l = 0; l < d; ++l) {
        remainder += 0.5 * hw[static_cast<size_t>(j)] * hw[static_cast<size_t>(l)] *
                     kRemainderSafety * sup[static_cast<size_t>(j * d + l)];
      }
    }
    const double bound = lin - remainder;
    if (bound >= wanted || depth >= kMaxSplits) return bound;
    std::vector<double> child_hw = hw;
    for (double& x : child_hw) x *= 0.5;
    double worst = std::numeric_limits<double>::infinity();
    for (int child = 0; child < (1 << d); ++child) {
      Eigen::VectorXd qc = centre;
      for (int j = 0; j < d; ++j) {
        qc[gridded[static_cast<size_t>(j)]] +=
            ((child >> j) & 1 ? 1.0 : -1.0) * child_hw[static_cast<size_t>(j)];
      }
      metric.Evaluate(qc, 1, &sub);
      std::vector<Eigen::MatrixXd> child_dg;
      for (int j = 0; j < d; ++j)
        child_dg.push_back(sub.dg[static_cast<size_t>(gridded[static_cast<size_t>(j)])]);
      const Eigen::MatrixXd child_g = sub.g;
      worst = std::min(worst, cell_bound(qc, child_g, child_dg, child_hw, sup, depth + 1));
    }
    return worst;
  };
  double t = std::numeric_limits<double>::infinity();
  for (int c = 0; c < cells; ++c) {
    const Cell& cell = grid[static_cast<size_t>(c)];
    t = std::min(t, cell_bound(cell.q, cell.g, cell.dg, half, sups[static_cast<size_t>(c)], 0));
  }
  if (!(t > 0.0)) {
    out.why_not = "the metric degenerates in the box (no positive lower bound)";
    return out;
  }
  out.available = true;
  out.t = t;
  out.a = t * h;
  out.min_gain = std::sqrt(std::max(0.0, SmallestEigenvalue(out.a)));
  return out;
}

}  // namespace geodesic::internal
