// SpatialArm against independent truths: KDL (M, forward kinematics, Jacobians) for the four
// built-in arms and random chains with every joint type; finite differences (fourth-order
// stencils) for ∂J, ∂²J, ∂g, ∂²g and the Christoffel symbols; the paper's planar arms (closed
// forms in PlanarArm); the kinetic energy of every link from KDL's tree kinematics; and the
// recursive geodesic force against core's generic geodesic acceleration.

#include <cmath>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <kdl/treefksolverpos_recursive.hpp>

#include "core/spatial_test_util.h"
#include "core/test_util.h"
#include "geodesic/metric.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/shooting.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::KdlChain;
using testing::KdlMass;
using testing::RandomChainUrdf;
using testing::RandomConfiguration;
using testing::RelDiff;
using testing::SeededRng;
using testing::Stencil5;
using testing::ToKdl;
using testing::WeightedArmMetric;

struct ArmCase {
  std::string label;
  std::string urdf;
  std::string base;  // as KDL needs it: the root when the arm uses the default
  std::string ee;
  std::shared_ptr<const SpatialArm> arm;
};

ArmCase Builtin(const std::string& name) {
  ArmCase c;
  c.label = name;
  c.urdf = std::string(BuiltinSpatialArmUrdf(name));
  StatusOr<std::shared_ptr<const SpatialArm>> arm = BuiltinSpatialArm(name);
  EXPECT_THAT(arm, IsOk());
  if (arm.ok()) {
    c.arm = *arm;
    c.base = c.arm->base_link();
    c.ee = c.arm->end_effector_link();
  }
  return c;
}

ArmCase Random(std::uint64_t seed, int n, bool prismatic = true) {
  auto rng = SeededRng(seed);
  ArmCase c;
  c.label = "random" + std::to_string(n) + "_" + std::to_string(seed);
  c.urdf = RandomChainUrdf(rng, n, prismatic);
  c.base = "world";
  c.ee = "ee";
  UrdfOptions o;
  o.end_effector_link = "ee";
  StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(c.urdf, o);
  EXPECT_THAT(arm, IsOk());
  if (arm.ok()) c.arm = *arm;
  return c;
}

std::vector<std::string> BuiltinNames() { return BuiltinSpatialArmNames(); }

// ---------------------------------------------------------------------------------------------
// KDL agreement.

void ExpectMatchesKdl(const ArmCase& c, std::uint64_t seed, int trials) {
  ASSERT_TRUE(c.arm) << c.label;
  const KDL::Chain chain = KdlChain(c.urdf, c.base, c.ee);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), c.arm->dof()) << c.label;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  auto rng = SeededRng(seed);
  double worst_m = 0, worst_p = 0, worst_j = 0;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
    MetricEval e;
    c.arm->WeightedMetric(q, MetricWeights{0, 0, 1}, 0, &e);
    const Eigen::MatrixXd m_kdl = KdlMass(chain, q);
    const double dm = (e.g - m_kdl).cwiseAbs().maxCoeff() / m_kdl.cwiseAbs().maxCoeff();
    EXPECT_LT(dm, 1e-12) << c.label << " q = " << q.transpose();
    worst_m = std::max(worst_m, dm);

    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(ToKdl(q), frame), 0);
    const Eigen::Vector3d p_kdl(frame.p.x(), frame.p.y(), frame.p.z());
    const double dp = (c.arm->EndEffectorPosition(q) - p_kdl).norm();
    EXPECT_LT(dp, 1e-12) << c.label;
    worst_p = std::max(worst_p, dp);

    // KDL's Jacobian refers to the tip frame's origin (the end effector) in base coordinates,
    // rows (v, ω).
    KDL::Jacobian jac(chain.getNrOfJoints());
    ASSERT_GE(jac_solver.JntToJac(ToKdl(q), jac), 0);
    Eigen::Matrix3Xd jv, jw;
    c.arm->EndEffectorJacobian(q, &jv, &jw);
    const double dj = std::max((jv - jac.data.topRows<3>()).cwiseAbs().maxCoeff(),
                               (jw - jac.data.bottomRows<3>()).cwiseAbs().maxCoeff());
    EXPECT_LT(dj, 1e-12) << c.label;
    worst_j = std::max(worst_j, dj);
    // The geodesic-force path evaluates the same g.
    Eigen::MatrixXd g;
    Eigen::VectorXd r;
    c.arm->GeodesicForce(q, Eigen::VectorXd::Zero(c.arm->dof()), MetricWeights{0, 0, 1}, &g, &r);
    EXPECT_EQ(g, e.g);
    EXPECT_EQ(r, Eigen::VectorXd::Zero(c.arm->dof()));
  }
  std::cout << "[ worst    ] " << c.label << ": M rel " << worst_m << ", p " << worst_p << " m, J "
            << worst_j << std::endl;
}

class BuiltinArm : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinArm, MassMatrixKinematicsAndJacobiansMatchKdl) {
  std::uint64_t seed = 100;
  for (char ch : GetParam()) seed += static_cast<unsigned char>(ch);
  ExpectMatchesKdl(Builtin(GetParam()), seed, 25);
}

TEST_P(BuiltinArm, MassMatrixIsSymmetricPositiveDefinite) {
  const ArmCase c = Builtin(GetParam());
  ASSERT_TRUE(c.arm);
  auto rng = SeededRng(7);
  for (int t = 0; t < 25; ++t) {
    const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
    MetricEval e;
    c.arm->WeightedMetric(q, MetricWeights{0, 0, 1}, 0, &e);
    EXPECT_EQ(e.g, e.g.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(e.g);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6 * eig.eigenvalues().maxCoeff()) << c.label;
  }
}

INSTANTIATE_TEST_SUITE_P(All, BuiltinArm, ::testing::ValuesIn(BuiltinNames()));

TEST(SpatialArm, RandomChainsWithEveryJointTypeMatchKdl) {
  for (int n : {1, 2, 3, 5, 7, 9}) ExpectMatchesKdl(Random(500 + n, n), 600 + n, 10);
}

TEST(SpatialArm, SubChainFromAnInnerBaseLinkMatchesKdl) {
  UrdfOptions o;
  o.end_effector_link = "panda_hand_tcp";
  o.base_link = "panda_link3";
  ArmCase c;
  c.label = "panda from link3";
  c.urdf = std::string(BuiltinSpatialArmUrdf("panda"));
  c.base = o.base_link;
  c.ee = o.end_effector_link;
  StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(c.urdf, o);
  ASSERT_THAT(arm, IsOk());
  c.arm = *arm;
  EXPECT_EQ(c.arm->dof(), 4);
  EXPECT_EQ(c.arm->joints().front().name, "panda_joint4");
  ExpectMatchesKdl(c, 33, 20);
}

TEST(SpatialArm, PandaFingersCountInTheMassMatrix) {
  // Without the finger bodies KDL's M differs by far more than the agreement above: the test
  // above therefore proves the fingers are in.
  const ArmCase c = Builtin("panda");
  const KDL::Chain bare = KdlChain(c.urdf, c.base, c.ee, /*merge_off_chain=*/false);
  auto rng = SeededRng(8);
  const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
  MetricEval e;
  c.arm->WeightedMetric(q, MetricWeights{0, 0, 1}, 0, &e);
  EXPECT_GT(RelDiff(e.g, KdlMass(bare, q)), 1e-5);
  // Moving mass: links 1–7, the hand and both fingers (urdfdom's numbers, summed here).
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(c.urdf);
  double mass = 0;
  for (const char* l :
       {"panda_link1", "panda_link2", "panda_link3", "panda_link4", "panda_link5", "panda_link6",
        "panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    const urdf::LinkConstSharedPtr link = model->getLink(l);
    ASSERT_TRUE(link && link->inertial) << l;
    mass += link->inertial->mass;
  }
  EXPECT_NEAR(c.arm->moving_mass(), mass, 1e-14);
}

TEST(SpatialArm, Ur5eToolAtZeroIsAtThePublishedPosition) {
  // core/robots/SOURCES.md: at q = 0 tool0 is at (0.8172, 0.2329, 0.0628) in base_link.
  const ArmCase c = Builtin("ur5e");
  const Eigen::Vector3d p = c.arm->EndEffectorPosition(Eigen::VectorXd::Zero(6));
  EXPECT_NEAR(p.x(), 0.8172, 1e-9);
  EXPECT_NEAR(p.y(), 0.2329, 1e-9);
  EXPECT_NEAR(p.z(), 0.0628, 1e-9);
  const std::vector<Eigen::Vector3d> points = c.arm->ChainPoints(Eigen::VectorXd::Zero(6));
  ASSERT_EQ(points.size(), 8u);
  EXPECT_EQ(points.front(), Eigen::Vector3d::Zero());
  EXPECT_LT((points.back() - p).norm(), 1e-15);
  EXPECT_NEAR(points[1].z(), 0.1625, 1e-15);  // shoulder_pan_joint origin
}

// ---------------------------------------------------------------------------------------------
// Exact derivatives against finite differences. The fourth-order stencil at h = 1e-3 has
// truncation error h⁴/30·|f⁽⁵⁾| and rounding error about 1.5·ε·|f|/h ≈ 3e-13·|f|; for these arms
// (links under 1.5 m, so derivatives of every order stay within a few times the entries' scale)
// the two together are a few 1e-13 of the scale of the tensor compared (the worst seen is
// 2.3e-12). We assert 1e-10 of that scale: a margin of 40 over the worst case, while any wrong or
// missing term is O(1) of the scale and fails by orders of magnitude.

constexpr double kFdTol = 1e-10;

std::vector<ArmCase> DerivativeCases() {
  std::vector<ArmCase> cases;
  for (const std::string& name : BuiltinNames()) cases.push_back(Builtin(name));
  cases.push_back(Random(903, 1));
  cases.push_back(Random(904, 2));
  cases.push_back(Random(901, 4));
  cases.push_back(Random(902, 7));
  return cases;
}

TEST(SpatialArm, JacobianDerivativesMatchFiniteDifferences) {
  auto rng = SeededRng(31);
  for (const ArmCase& c : DerivativeCases()) {
    const int n = c.arm->dof();
    for (int t = 0; t < 3; ++t) {
      const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
      std::vector<Eigen::Matrix3Xd> djv, djw, d2jv, d2jw;
      c.arm->EndEffectorJacobianDerivatives(q, &djv, &djw, &d2jv, &d2jw);
      const auto jv = [&](const Eigen::VectorXd& x) {
        Eigen::Matrix3Xd v;
        c.arm->EndEffectorJacobian(x, &v, nullptr);
        return Eigen::MatrixXd(v);
      };
      const auto jw = [&](const Eigen::VectorXd& x) {
        Eigen::Matrix3Xd w;
        c.arm->EndEffectorJacobian(x, nullptr, &w);
        return Eigen::MatrixXd(w);
      };
      // Scales floored by the Jacobians' own (the stencil's rounding error is relative to
      // them): a 1-joint arm has ∂J_ω = 0 exactly.
      Eigen::Matrix3Xd jv0, jw0;
      c.arm->EndEffectorJacobian(q, &jv0, &jw0);
      double scale_v = jv0.cwiseAbs().maxCoeff(), scale_w = jw0.cwiseAbs().maxCoeff();
      double scale_v2 = scale_v, scale_w2 = scale_w;
      for (int k = 0; k < n; ++k) {
        scale_v = std::max(scale_v, djv[k].cwiseAbs().maxCoeff());
        scale_w = std::max(scale_w, djw[k].cwiseAbs().maxCoeff());
        for (int l = 0; l < n; ++l) {
          scale_v2 = std::max(scale_v2, d2jv[k * n + l].cwiseAbs().maxCoeff());
          scale_w2 = std::max(scale_w2, d2jw[k * n + l].cwiseAbs().maxCoeff());
        }
      }
      for (int k = 0; k < n; ++k) {
        EXPECT_LT((djv[k] - Stencil5(jv, q, k)).cwiseAbs().maxCoeff(), kFdTol * scale_v)
            << c.label << " k = " << k;
        EXPECT_LT((djw[k] - Stencil5(jw, q, k)).cwiseAbs().maxCoeff(), kFdTol * scale_w)
            << c.label << " k = " << k;
        for (int l = 0; l < n; ++l) {
          const auto djv_l = [&](const Eigen::VectorXd& x) {
            std::vector<Eigen::Matrix3Xd> d;
            c.arm->EndEffectorJacobianDerivatives(x, &d, nullptr, nullptr, nullptr);
            return Eigen::MatrixXd(d[l]);
          };
          const auto djw_l = [&](const Eigen::VectorXd& x) {
            std::vector<Eigen::Matrix3Xd> d;
            c.arm->EndEffectorJacobianDerivatives(x, nullptr, &d, nullptr, nullptr);
            return Eigen::MatrixXd(d[l]);
          };
          EXPECT_LT((d2jv[k * n + l] - Stencil5(djv_l, q, k)).cwiseAbs().maxCoeff(),
                    kFdTol * scale_v2)
              << c.label << " k = " << k << " l = " << l;
          EXPECT_LT((d2jw[k * n + l] - Stencil5(djw_l, q, k)).cwiseAbs().maxCoeff(),
                    kFdTol * scale_w2)
              << c.label << " k = " << k << " l = " << l;
        }
      }
    }
  }
}

// Checks dg against the stencil of g, d2g against the stencil of the exact dg, symmetry, and
// that lower orders give the same g and dg. Returns the worst relative errors seen.
void ExpectMetricDerivatives(const ArmCase& c, const MetricWeights& w, const Eigen::VectorXd& q,
                             double* worst1, double* worst2) {
  const int n = c.arm->dof();
  MetricEval e;
  c.arm->WeightedMetric(q, w, 2, &e);
  const auto g_at = [&](const Eigen::VectorXd& x) {
    MetricEval f;
    c.arm->WeightedMetric(x, w, 0, &f);
    return f.g;
  };
  // Scales floored by g's own (the stencil's rounding error is relative to the function
  // differenced): a 1-joint arm has constant M and ∂M = 0.
  double scale1 = e.g.cwiseAbs().maxCoeff(), scale2 = scale1;
  for (int k = 0; k < n; ++k) scale1 = std::max(scale1, e.dg[k].cwiseAbs().maxCoeff());
  for (const Eigen::MatrixXd& m : e.d2g) scale2 = std::max(scale2, m.cwiseAbs().maxCoeff());
  for (int k = 0; k < n; ++k) {
    const double d1 = (e.dg[k] - Stencil5(g_at, q, k)).cwiseAbs().maxCoeff() / scale1;
    EXPECT_LT(d1, kFdTol) << c.label << " k = " << k << " q = " << q.transpose();
    *worst1 = std::max(*worst1, d1);
    EXPECT_EQ(e.dg[k], e.dg[k].transpose());
    for (int l = 0; l < n; ++l) {
      const auto dg_l = [&](const Eigen::VectorXd& x) {
        MetricEval f;
        c.arm->WeightedMetric(x, w, 1, &f);
        return f.dg[l];
      };
      const double d2 = (e.d2g[k * n + l] - Stencil5(dg_l, q, k)).cwiseAbs().maxCoeff() / scale2;
      EXPECT_LT(d2, kFdTol) << c.label << " k = " << k << " l = " << l;
      *worst2 = std::max(*worst2, d2);
      EXPECT_EQ(e.d2g[k * n + l], e.d2g[l * n + k]);
      EXPECT_EQ(e.d2g[k * n + l], e.d2g[k * n + l].transpose());
    }
  }
  MetricEval lower;
  c.arm->WeightedMetric(q, w, 1, &lower);
  EXPECT_EQ(lower.g, e.g);
  for (int k = 0; k < n; ++k) EXPECT_EQ(lower.dg[k], e.dg[k]);
  c.arm->WeightedMetric(q, w, 0, &lower);
  EXPECT_EQ(lower.g, e.g);
}

TEST(SpatialArm, MetricDerivativesMatchFiniteDifferencesForEveryTerm) {
  auto rng = SeededRng(41);
  const MetricWeights weights[] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.7, 0.3, 1.9}};
  for (const ArmCase& c : DerivativeCases()) {
    for (const MetricWeights& w : weights) {
      double worst1 = 0, worst2 = 0;
      for (int t = 0; t < 3; ++t) {
        ExpectMetricDerivatives(c, w, RandomConfiguration(rng, *c.arm), &worst1, &worst2);
      }
      std::cout << "[ worst    ] " << c.label << " w = (" << w.arc_length << ", " << w.rotation
                << ", " << w.kinetic << "): dg " << worst1 << ", d2g " << worst2 << std::endl;
    }
  }
}

TEST(SpatialArm, MassMatrixDerivativeZeroPatternHolds) {
  // ∂M_jl/∂q_k = 0 for k <= min(j, l): moving joint k rigidly moves everything the pairing sees.
  const ArmCase c = Builtin("iiwa14");
  auto rng = SeededRng(43);
  const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
  const auto g_at = [&](const Eigen::VectorXd& x) {
    MetricEval f;
    c.arm->WeightedMetric(x, MetricWeights{0, 0, 1}, 0, &f);
    return f.g;
  };
  const int n = c.arm->dof();
  for (int k = 0; k < n; ++k) {
    const Eigen::MatrixXd fd = Stencil5(g_at, q, k);
    for (int j = 0; j < n; ++j) {
      for (int l = 0; l < n; ++l) {
        if (k <= std::min(j, l)) {
          EXPECT_NEAR(fd(j, l), 0.0, 1e-11) << k << j << l;
        }
      }
    }
  }
}

TEST(SpatialArm, ChristoffelSymbolsMatchFiniteDifferences) {
  auto rng = SeededRng(47);
  for (const std::string& name : BuiltinNames()) {
    const ArmCase c = Builtin(name);
    const int n = c.arm->dof();
    const WeightedArmMetric metric(c.arm, MetricWeights{0.5, 0.2, 1.0});
    for (int t = 0; t < 3; ++t) {
      const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
      StatusOr<std::vector<MatrixXd>> gamma = ChristoffelSymbols(metric, q);
      ASSERT_THAT(gamma, IsOk());
      // Independent: Γ^i_jk = ½ g^{im}(∂_j g_km + ∂_k g_jm − ∂_m g_jk) with stencil ∂g and an
      // explicit inverse.
      const auto g_at = [&](const Eigen::VectorXd& x) { return testing::EvalG(metric, x); };
      std::vector<Eigen::MatrixXd> dg(n);
      for (int k = 0; k < n; ++k) dg[k] = Stencil5(g_at, q, k);
      const Eigen::MatrixXd ginv = g_at(q).inverse();
      double scale = 0, worst = 0;
      std::vector<Eigen::MatrixXd> fd(n, Eigen::MatrixXd::Zero(n, n));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k)
            for (int m = 0; m < n; ++m)
              fd[i](j, k) += 0.5 * ginv(i, m) * (dg[j](k, m) + dg[k](j, m) - dg[m](j, k));
      for (int i = 0; i < n; ++i) scale = std::max(scale, fd[i].cwiseAbs().maxCoeff());
      for (int i = 0; i < n; ++i) {
        worst = std::max(worst, ((*gamma)[i] - fd[i]).cwiseAbs().maxCoeff() / scale);
        EXPECT_LT(((*gamma)[i] - (*gamma)[i].transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale);
      }
      // g's condition number (up to ~1e3 here) amplifies the stencil's 1e-12 error.
      EXPECT_LT(worst, 1e-8) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The geodesic force against the generic path.

TEST(SpatialArm, GeodesicForceMatchesGenericGeodesicAcceleration) {
  auto rng = SeededRng(53);
  const MetricWeights weights[] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.7, 0.3, 1.9}};
  for (const ArmCase& c : DerivativeCases()) {
    const int n = c.arm->dof();
    for (const MetricWeights& w : weights) {
      const WeightedArmMetric metric(c.arm, w);
      GeometryWorkspace ws;
      for (int t = 0; t < 5; ++t) {
        const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
        const Eigen::VectorXd qd = testing::RandomVector(rng, n, -2, 2);
        Eigen::MatrixXd g;
        Eigen::VectorXd r;
        c.arm->GeodesicForce(q, qd, w, &g, &r);
        // r from its definition with the exact ∂g.
        const MetricEval e = testing::EvalMetric(metric, q, 1);
        Eigen::VectorXd r_def = Eigen::VectorXd::Zero(n);
        for (int m = 0; m < n; ++m) {
          r_def -= e.dg[m] * qd * qd[m];
          r_def[m] += 0.5 * qd.dot(e.dg[m] * qd);
        }
        EXPECT_LT((g - e.g).cwiseAbs().maxCoeff(), 1e-14 * e.g.cwiseAbs().maxCoeff());
        EXPECT_LT((r - r_def).cwiseAbs().maxCoeff(),
                  1e-12 * std::max(1.0, r_def.cwiseAbs().maxCoeff()))
            << c.label << " w = (" << w.arc_length << ", " << w.rotation << ", " << w.kinetic
            << ")";
        if (w.kinetic == 0.0 && n > (w.arc_length != 0 ? 3 : 0) + (w.rotation != 0 ? 3 : 0)) {
          continue;  // g is rank deficient: no acceleration to compare
        }
        Eigen::VectorXd acc;
        ASSERT_TRUE(GeodesicAcceleration(metric, q, qd, &ws, &acc));
        const Eigen::VectorXd fast = g.llt().solve(r);
        EXPECT_LT((fast - acc).cwiseAbs().maxCoeff(),
                  1e-9 * std::max(1.0, acc.cwiseAbs().maxCoeff()))
            << c.label;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The paper's planar arms written as URDFs.

// Unit links along x, revolute about z, a point mass (tiny but valid inertia) at each tip, the
// end effector at the last tip.
std::string PlanarUrdf(int n) {
  std::string x = "<robot name=\"planar\"><link name=\"base\"/>";
  std::string parent = "base";
  for (int i = 0; i < n; ++i) {
    const std::string l = "link" + std::to_string(i);
    x += "<link name=\"" + l +
         "\"><inertial><origin xyz=\"1 0 0\"/><mass value=\"1\"/><inertia ixx=\"1e-16\" "
         "ixy=\"0\" ixz=\"0\" iyy=\"1e-16\" iyz=\"0\" izz=\"1e-16\"/></inertial></link>";
    x += "<joint name=\"joint" + std::to_string(i) + "\" type=\"continuous\"><parent link=\"" +
         parent + "\"/><child link=\"" + l + "\"/><origin xyz=\"" + (i == 0 ? "0" : "1") +
         " 0 0\"/><axis xyz=\"0 0 1\"/></joint>";
    parent = l;
  }
  x += "<link name=\"tip\"/><joint name=\"tip_joint\" type=\"fixed\"><parent link=\"" + parent +
       "\"/><child link=\"tip\"/><origin xyz=\"1 0 0\"/></joint></robot>";
  return x;
}

TEST(SpatialArm, PlanarUrdfArmsReproducePlanarArmMetrics) {
  auto rng = SeededRng(59);
  for (int n : {2, 3}) {
    UrdfOptions o;
    o.end_effector_link = "tip";
    StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(PlanarUrdf(n), o);
    ASSERT_THAT(arm, IsOk());
    const std::shared_ptr<const PlanarArm> planar = n == 2 ? PaperPlanar2R() : PaperPlanar3R();
    for (int t = 0; t < 20; ++t) {
      const Eigen::VectorXd q = testing::RandomVector(rng, n, -3.5, 3.5);
      for (bool kinetic : {false, true}) {
        MetricEval mine, ref;
        const MetricWeights w = kinetic ? MetricWeights{0, 0, 1} : MetricWeights{1, 0, 0};
        (*arm)->WeightedMetric(q, w, 2, &mine);
        planar->WeightedMetric(q, w, 2, &ref);
        const double scale = ref.g.cwiseAbs().maxCoeff();
        EXPECT_LT((mine.g - ref.g).cwiseAbs().maxCoeff(), 1e-13 * scale) << "q = " << q.transpose();
        for (int k = 0; k < n; ++k) {
          EXPECT_LT((mine.dg[k] - ref.dg[k]).cwiseAbs().maxCoeff(), 1e-13 * scale);
        }
        for (int k = 0; k < n * n; ++k) {
          EXPECT_LT((mine.d2g[k] - ref.d2g[k]).cwiseAbs().maxCoeff(), 1e-13 * scale);
        }
      }
      // Every joint turns about z: J_ω = (1 … 1) in its last row, so J_ωᵀJ_ω is all ones.
      MetricEval rot;
      (*arm)->WeightedMetric(q, MetricWeights{0, 1, 0}, 2, &rot);
      EXPECT_LT((rot.g - Eigen::MatrixXd::Ones(n, n)).cwiseAbs().maxCoeff(), 1e-15);
      for (const Eigen::MatrixXd& d : rot.dg) EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-15);
      for (const Eigen::MatrixXd& d : rot.d2g) EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

// The paper's three cases (Zhang & Zhou: 2R arc-length and kinetic from q0 = (π/6, 2π/3),
// q̇0 = (1, 1); 3R with c = d = 1 from q0 = 0, q̇0 = (1, 1, 1)) shot on the URDF arms and on
// PlanarArm: the same geodesics.
TEST(SpatialArm, PlanarUrdfArmsReproduceThePapersCases) {
  struct Case {
    int n;
    MetricSpec spec;
    double t_final;
  };
  const Case cases[] = {{2, MetricSpec::ArcLength(), 1.2},
                        {2, MetricSpec::Kinetic(), 3.0},
                        {3, MetricSpec::Combined(1.0, 1.0), 3.0}};
  for (const Case& c : cases) {
    UrdfOptions o;
    o.end_effector_link = "tip";
    const RobotPtr urdf_arm = *SpatialArm::FromUrdf(PlanarUrdf(c.n), o);
    const RobotPtr planar = c.n == 2 ? RobotPtr(PaperPlanar2R()) : RobotPtr(PaperPlanar3R());
    ShootingProblem problem;
    problem.q0 = Eigen::VectorXd::Zero(c.n);
    if (c.n == 2) problem.q0 << std::numbers::pi / 6, 2 * std::numbers::pi / 3;
    problem.qd0 = Eigen::VectorXd::Ones(c.n);
    problem.t_final = c.t_final;
    problem.sampling = Sampling::Count(31);
    const auto a = Shoot(**MakeRobotMetric(urdf_arm, c.spec), problem);
    const auto b = Shoot(**MakeRobotMetric(planar, c.spec), problem);
    ASSERT_THAT(a, IsOk());
    ASSERT_THAT(b, IsOk());
    ASSERT_EQ(a->outcome, ShootingOutcome::kCompleted) << a->message;
    ASSERT_EQ(a->samples.size(), b->samples.size());
    for (size_t i = 0; i < a->samples.size(); ++i) {
      EXPECT_LT((a->samples[i].q - b->samples[i].q).lpNorm<Eigen::Infinity>(), 1e-10) << i;
      EXPECT_LT((a->samples[i].ee - b->samples[i].ee).norm(), 1e-10) << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Physics: kinetic energy of every link.

TEST(SpatialArm, KineticEnergyIsTheSumOverLinksIncludingFingers) {
  // ½ q̇ᵀ M q̇ = Σ_links ½ m |ċ|² + ½ ωᵀ I_c ω, with every link's frame from KDL's tree forward
  // kinematics (all links, fingers included), velocities by fourth-order central differences in
  // time along q(t) = q + t q̇, and the inertials read by urdfdom directly.
  for (const std::string& name : {std::string("panda"), std::string("iiwa14")}) {
    const ArmCase c = Builtin(name);
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromString(c.urdf, tree));
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(c.urdf);
    KDL::TreeFkSolverPos_recursive fk(tree);
    // Tree joint order: KDL numbers the tree's joints by q_nr; map the chain joints onto it.
    std::map<std::string, int> q_nr;
    for (const auto& [seg, element] : tree.getSegments()) {
      const KDL::Segment& s = GetTreeElementSegment(element);
      if (s.getJoint().getType() != KDL::Joint::Fixed) {
        q_nr[s.getJoint().getName()] = static_cast<int>(GetTreeElementQNr(element));
      }
    }
    auto rng = SeededRng(61);
    const int n = c.arm->dof();
    double worst = 0;
    for (int t = 0; t < 5; ++t) {
      const Eigen::VectorXd q = RandomConfiguration(rng, *c.arm);
      const Eigen::VectorXd qd = testing::RandomVector(rng, n, -1.5, 1.5);
      const auto tree_q = [&](double time) {
        KDL::JntArray a(tree.getNrOfJoints());
        a.data.setZero();
        for (int i = 0; i < n; ++i) a(q_nr.at(c.arm->joints()[i].name)) = q[i] + time * qd[i];
        return a;
      };
      double energy = 0;
      const double h = 1e-3;
      for (const auto& [link_name, link] : model->links_) {
        if (!link->inertial || link->inertial->mass == 0.0 || link_name == c.base) continue;
        const urdf::Inertial& in = *link->inertial;
        // World pose of the inertial frame at time s.
        const auto pose = [&](double s) {
          KDL::Frame f;
          EXPECT_GE(fk.JntToCart(tree_q(s), f, link_name), 0);
          const KDL::Frame off(
              KDL::Rotation::Quaternion(in.origin.rotation.x, in.origin.rotation.y,
                                        in.origin.rotation.z, in.origin.rotation.w),
              KDL::Vector(in.origin.position.x, in.origin.position.y, in.origin.position.z));
          return f * off;
        };
        const auto pos = [&](double s) {
          const KDL::Frame f = pose(s);
          return Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
        };
        const auto rot = [&](double s) {
          const KDL::Frame f = pose(s);
          Eigen::Matrix3d r;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r(i, j) = f.M(i, j);
          return r;
        };
        const Eigen::Vector3d v = (pos(-2 * h) - 8 * pos(-h) + 8 * pos(h) - pos(2 * h)) / (12 * h);
        const Eigen::Matrix3d rdot =
            (rot(-2 * h) - 8 * rot(-h) + 8 * rot(h) - rot(2 * h)) / (12 * h);
        const Eigen::Matrix3d r0 = rot(0);
        const Eigen::Matrix3d skew = rdot * r0.transpose();  // [ω]× in world coordinates
        const Eigen::Vector3d omega =
            0.5 * Eigen::Vector3d(skew(2, 1) - skew(1, 2), skew(0, 2) - skew(2, 0),
                                  skew(1, 0) - skew(0, 1));
        Eigen::Matrix3d ic;
        ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        const Eigen::Matrix3d iw = r0 * ic * r0.transpose();
        energy += 0.5 * in.mass * v.squaredNorm() + 0.5 * omega.dot(iw * omega);
      }
      MetricEval e;
      c.arm->WeightedMetric(q, MetricWeights{0, 0, 1}, 0, &e);
      const double mine = 0.5 * qd.dot(e.g * qd);
      // Links fixed to the base have v = ω = 0 and contribute nothing either way.
      // The stencils leave about 2e-12 of the energy (worst seen); 1e-10 is a 50× margin.
      EXPECT_NEAR(mine, energy, 1e-10 * energy) << name << " q = " << q.transpose();
      worst = std::max(worst, std::abs(mine - energy) / energy);
    }
    std::cout << "[ worst    ] " << name << ": kinetic energy rel " << worst << std::endl;
  }
}

// ---------------------------------------------------------------------------------------------
// Concurrency: one arm shared by several threads gives bit-identical results.

TEST(SpatialArm, ConcurrentEvaluationsAreBitIdenticalToSerial) {
  const ArmCase c = Builtin("panda");
  auto rng = SeededRng(67);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 16; ++i) qs.push_back(RandomConfiguration(rng, *c.arm));
  const MetricWeights w{0.4, 0.1, 1.0};
  std::vector<MetricEval> serial(qs.size());
  for (size_t i = 0; i < qs.size(); ++i) c.arm->WeightedMetric(qs[i], w, 2, &serial[i]);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      MetricEval e;
      for (int rep = 0; rep < 20; ++rep) {
        for (size_t i = 0; i < qs.size(); ++i) {
          c.arm->WeightedMetric(qs[i], w, 2, &e);
          if (e.g != serial[i].g || e.dg != serial[i].dg || e.d2g != serial[i].d2g) {
            ++mismatches[t];
          }
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

}  // namespace
}  // namespace geodesic
