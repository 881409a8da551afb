#pragma once
// Helpers for the SpatialArm tests: KDL chains built from the same URDF text (an independent
// implementation of kinematics and dynamics), a random-URDF generator exercising every joint
// type, fixed and off-chain bodies, a Metric adapter, random configurations within limits and
// higher-order finite differences.

#include <cmath>
#include <functional>
#include <iomanip>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "geodesic/metric.h"
#include "geodesic/spatial_arm.h"

namespace geodesic::testing {

/// The KDL chain from base to tip of the URDF, parsed by kdl_parser. With `merge_off_chain`, the
/// inertias of every tree segment hanging off a chain segment (fingers, sensors, locked joints'
/// subtrees at q = 0) are added to that chain segment with KDL's own RigidBodyInertia arithmetic
/// (a KDL chain holds only the chain's segments). Fails the test (and returns an empty chain)
/// when KDL cannot parse the URDF.
inline KDL::Chain KdlChain(const std::string& urdf, const std::string& base, const std::string& tip,
                           bool merge_off_chain = true) {
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromString(urdf, tree)) {
    ADD_FAILURE() << "kdl_parser could not parse the URDF";
    return chain;
  }
  if (!tree.getChain(base, tip, chain)) {
    ADD_FAILURE() << "KDL has no chain " << base << " -> " << tip;
    return chain;
  }
  if (!merge_off_chain) return chain;
  std::set<std::string> on_chain{base};
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i)
    on_chain.insert(chain.getSegment(i).getName());
  const KDL::SegmentMap& segments = tree.getSegments();
  // Inertia of a segment's whole subtree, in that segment's tip frame, with every joint at 0.
  std::function<KDL::RigidBodyInertia(const KDL::SegmentMap::const_iterator&)> subtree =
      [&](const KDL::SegmentMap::const_iterator& it) {
        KDL::RigidBodyInertia total = GetTreeElementSegment(it->second).getInertia();
        for (const KDL::SegmentMap::const_iterator& child : GetTreeElementChildren(it->second)) {
          const KDL::Segment& s = GetTreeElementSegment(child->second);
          total = total + s.pose(0.0) * subtree(child);
        }
        return total;
      };
  KDL::Chain merged;
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
    const KDL::Segment& s = chain.getSegment(i);
    const auto it = segments.find(s.getName());
    KDL::RigidBodyInertia inertia = s.getInertia();
    for (const KDL::SegmentMap::const_iterator& child : GetTreeElementChildren(it->second)) {
      if (on_chain.count(child->first)) continue;
      inertia = inertia + GetTreeElementSegment(child->second).pose(0.0) * subtree(child);
    }
    merged.addSegment(KDL::Segment(s.getName(), s.getJoint(), s.getFrameToTip(), inertia));
  }
  return merged;
}

inline KDL::JntArray ToKdl(const Eigen::VectorXd& q) {
  KDL::JntArray out(static_cast<unsigned>(q.size()));
  out.data = q;
  return out;
}

/// KDL's joint-space inertia matrix with zero gravity.
inline Eigen::MatrixXd KdlMass(const KDL::Chain& chain, const Eigen::VectorXd& q) {
  KDL::ChainDynParam dyn(chain, KDL::Vector::Zero());
  KDL::JntSpaceInertiaMatrix h(chain.getNrOfJoints());
  EXPECT_EQ(dyn.JntToMass(ToKdl(q), h), 0);
  return h.data;
}

/// g(q) = w·(…) of a SpatialArm as a Metric, for core's generic geometry (Christoffel symbols,
/// geodesic acceleration).
class WeightedArmMetric final : public Metric {
 public:
  WeightedArmMetric(std::shared_ptr<const SpatialArm> arm, MetricWeights w)
      : arm_(std::move(arm)), w_(w) {}
  int dim() const override { return arm_->dof(); }
  std::string Describe() const override { return "weighted metric of " + arm_->name(); }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    arm_->WeightedMetric(q, w_, order, out);
  }

 private:
  std::shared_ptr<const SpatialArm> arm_;
  MetricWeights w_;
};

/// A configuration drawn uniformly within the joint limits; [−π, π] for continuous joints.
inline Eigen::VectorXd RandomConfiguration(std::mt19937_64& rng, const SpatialArm& arm) {
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const JointInfo& j = arm.joints()[i];
    const double lo = std::isfinite(j.lower) ? j.lower : -std::numbers::pi;
    const double hi = std::isfinite(j.upper) ? j.upper : std::numbers::pi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// Fourth-order central difference of a matrix-valued function along q_k:
/// [f(q−2h) − 8f(q−h) + 8f(q+h) − f(q+2h)] / 12h. Truncation error h⁴/30·|f⁽⁵⁾|, rounding about
/// 1.5·ε·|f|/h: with h = 1e-3 and O(1) derivatives, about 3e-13 relative.
inline Eigen::MatrixXd Stencil5(const std::function<Eigen::MatrixXd(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& q, int k, double h = 1e-3) {
  auto at = [&](double t) {
    Eigen::VectorXd x = q;
    x[k] += t;
    return f(x);
  };
  return (at(-2 * h) - 8.0 * at(-h) + 8.0 * at(h) - at(2 * h)) / (12.0 * h);
}

/// Max-abs difference over max(tiny, max-abs of b): relative to the scale of the whole object.
inline double RelDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

/// Random URDF of a spatial chain with `n` movable joints exercising what FromUrdf handles:
/// revolute, continuous and prismatic joints with random origins and non-unit axes, full random
/// inertias (rotated inertial frames), fixed links inside the chain, off-chain fixed bodies and
/// off-chain movable joints (locked at 0) with their own subtrees, a massless end-effector frame
/// and a root above base_link that must not count. Link names: "world" (root), "base", chain
/// links "l0".."l{n-1}", end effector "ee".
inline std::string RandomChainUrdf(std::mt19937_64& rng, int n, bool allow_prismatic = true) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::ostringstream x;
  x << std::setprecision(17);
  auto vec = [&](double scale) {
    std::ostringstream s;
    s << std::setprecision(17) << scale * u(rng) << " " << scale * u(rng) << " " << scale * u(rng);
    return s.str();
  };
  auto inertial = [&]() {
    // A box's moments (always satisfy the triangle inequality), rotated by a random R.
    const double m = 0.2 + 2.8 * (0.5 + 0.5 * u(rng));
    const double a = 0.05 + 0.3 * (0.5 + 0.5 * u(rng)), b = 0.05 + 0.3 * (0.5 + 0.5 * u(rng)),
                 c = 0.05 + 0.3 * (0.5 + 0.5 * u(rng));
    const Eigen::Vector3d d(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12,
                            m * (a * a + b * b) / 12);
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Matrix3d i = r * d.asDiagonal() * r.transpose();
    std::ostringstream s;
    s << std::setprecision(17) << "<inertial><origin xyz=\"" << vec(0.2) << "\" rpy=\"" << vec(3.0)
      << "\"/><mass value=\"" << m << "\"/><inertia ixx=\"" << i(0, 0) << "\" ixy=\"" << i(0, 1)
      << "\" ixz=\"" << i(0, 2) << "\" iyy=\"" << i(1, 1) << "\" iyz=\"" << i(1, 2) << "\" izz=\""
      << i(2, 2) << "\"/></inertial>";
    return s.str();
  };
  auto origin = [&]() { return "<origin xyz=\"" + vec(0.3) + "\" rpy=\"" + vec(3.0) + "\"/>"; };
  x << "<robot name=\"random\">\n";
  x << "<link name=\"world\">" << inertial() << "</link>\n";
  x << "<link name=\"base\">" << inertial() << "</link>\n";
  x << "<joint name=\"world_base\" type=\"fixed\"><parent link=\"world\"/><child link=\"base\"/>"
    << origin() << "</joint>\n";
  std::string parent = "base";
  for (int i = 0; i < n; ++i) {
    const std::string li = "l" + std::to_string(i);
    // Sometimes a fixed intermediate link with its own inertia inside the chain.
    if (u(rng) > 0.3) {
      const std::string f = "f" + std::to_string(i);
      x << "<link name=\"" << f << "\">" << inertial() << "</link>\n";
      x << "<joint name=\"fixed_" << f << "\" type=\"fixed\"><parent link=\"" << parent
        << "\"/><child link=\"" << f << "\"/>" << origin() << "</joint>\n";
      parent = f;
    }
    const double t = u(rng);
    const char* type =
        (allow_prismatic && t > 0.5) ? "prismatic" : (t < -0.5 ? "continuous" : "revolute");
    const double norm = 0.5 + 0.75 * (1.0 + u(rng));
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis *= norm / axis.norm();
    x << "<link name=\"" << li << "\">" << inertial() << "</link>\n";
    x << "<joint name=\"j" << i << "\" type=\"" << type << "\"><parent link=\"" << parent
      << "\"/><child link=\"" << li << "\"/>" << origin() << "<axis xyz=\"" << axis.x() << " "
      << axis.y() << " " << axis.z() << "\"/>";
    if (std::string(type) == "prismatic") {
      x << "<limit lower=\"-0.3\" upper=\"0.4\" effort=\"50\" velocity=\"0.5\"/>";
    } else if (std::string(type) == "revolute") {
      x << "<limit lower=\"-2.5\" upper=\"2.2\" effort=\"80\" velocity=\"2\"/>";
    }
    x << "</joint>\n";
    // Off-chain bodies: a fixed one and a movable (locked) one with a child of its own.
    if (u(rng) > 0.0) {
      x << "<link name=\"side" << i << "\">" << inertial() << "</link>\n";
      x << "<joint name=\"side_j" << i << "\" type=\"fixed\"><parent link=\"" << li
        << "\"/><child link=\"side" << i << "\"/>" << origin() << "</joint>\n";
    }
    if (u(rng) > 0.3) {
      x << "<link name=\"locked" << i << "\">" << inertial() << "</link>\n";
      x << "<joint name=\"locked_j" << i << "\" type=\"revolute\"><parent link=\"" << li
        << "\"/><child link=\"locked" << i << "\"/>" << origin()
        << "<axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
        << "</joint>\n";
      x << "<link name=\"locked_child" << i << "\">" << inertial() << "</link>\n";
      x << "<joint name=\"locked_child_j" << i << "\" type=\"fixed\"><parent link=\"locked" << i
        << "\"/><child link=\"locked_child" << i << "\"/>" << origin() << "</joint>\n";
    }
    parent = li;
  }
  x << "<link name=\"ee\"/>\n";
  x << "<joint name=\"ee_joint\" type=\"fixed\"><parent link=\"" << parent
    << "\"/><child link=\"ee\"/>" << origin() << "</joint>\n";
  x << "</robot>\n";
  return x.str();
}

}  // namespace geodesic::testing
