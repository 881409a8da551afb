// SpatialArm::FromUrdf on bad input (one test per case, each made by editing a valid URDF), its
// caps on hostile input, what it reads from valid URDFs (joint types, limits, locked joints), the
// built-in arms, and UrdfCache (hits, keys, capacity, threads).

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/spatial_test_util.h"
#include "core/test_util.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/urdf_cache.h"
#include "robots/sha256_internal.h"
#include "robots/urdf_text_internal.h"

namespace geodesic {
namespace {

using ::testing::HasSubstr;
using testing::IsErrorWithField;
using testing::IsOk;

std::string Panda() { return std::string(BuiltinSpatialArmUrdf("panda")); }

UrdfOptions PandaOptions() {
  UrdfOptions o;
  o.end_effector_link = "panda_hand_tcp";
  return o;
}

// Replaces the one occurrence of `from` (the test fails if it is not exactly one).
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "ambiguous edit: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Parses with stdout and stderr captured: FromUrdf must print nothing, whatever the input.
StatusOr<std::shared_ptr<const SpatialArm>> ParseQuietly(const std::string& urdf,
                                                         const UrdfOptions& options) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(urdf, options);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  return arm;
}

// Expects kInvalidArgument on `field` with every one of `words` in the message.
void ExpectError(const std::string& urdf, const UrdfOptions& options, const std::string& field,
                 const std::vector<std::string>& words) {
  const StatusOr<std::shared_ptr<const SpatialArm>> arm = ParseQuietly(urdf, options);
  ASSERT_THAT(arm, IsErrorWithField(StatusCode::kInvalidArgument, field));
  for (const std::string& w : words) EXPECT_THAT(arm.status().message(), HasSubstr(w));
  std::cout << "[ message  ] " << arm.status().ToString() << std::endl;
}

const char kLink3Inertia[] =
    R"(<inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>)";

TEST(UrdfErrors, ValidPandaParsesSilently) {
  const StatusOr<std::shared_ptr<const SpatialArm>> arm = ParseQuietly(Panda(), PandaOptions());
  ASSERT_THAT(arm, IsOk());
  EXPECT_EQ((*arm)->dof(), 7);
  EXPECT_EQ((*arm)->name(), "panda");
}

TEST(UrdfErrors, UnparsableXml) {
  ExpectError("<robot name=\"x\"><link name=\"a\"></robot>", PandaOptions(), "urdf_xml",
              {"not a valid URDF"});
  ExpectError("not xml at all", PandaOptions(), "urdf_xml", {"not a valid URDF"});
  ExpectError("", PandaOptions(), "urdf_xml", {"not a valid URDF"});
  // Well-formed XML that is not a URDF: urdfdom's own message is quoted.
  ExpectError("<foo/>", PandaOptions(), "urdf_xml", {"robot"});
}

TEST(UrdfErrors, BadNumbersAreRejectedByUrdfdomWithTheLinkOrJointNamed) {
  // urdfdom refuses "nan"/"inf" itself; its message (quoted) names the element.
  ExpectError(Edit(Panda(), R"(<mass value="3.228604"/>)", R"(<mass value="nan"/>)"),
              PandaOptions(), "urdf_xml", {"panda_link3"});
  ExpectError(Edit(Panda(), kLink3Inertia,
                   R"(<inertia ixx="inf" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)"),
              PandaOptions(), "urdf_xml", {"panda_link3"});
  ExpectError(Edit(Panda(), R"(<origin rpy="1.5707963267948966 0 0" xyz="0.0825 0 0"/>)",
                   R"(<origin rpy="1.5707963267948966 0 0" xyz="nan 0 0"/>)"),
              PandaOptions(), "urdf_xml", {"panda_joint4"});
  ExpectError(
      Edit(Panda(), R"(lower="-3.0718" upper="-0.0698")", R"(lower="-inf" upper="-0.0698")"),
      PandaOptions(), "urdf_xml", {"panda_joint4"});
  ExpectError(Edit(Panda(), R"(<origin rpy="0 0 0" xyz="0 0 0.333"/>)",
                   R"(<origin rpy="0 0 0" xyz="0 0 0.333"/><axis xyz="0 nan 1"/>)"),
              PandaOptions(), "urdf_xml", {"panda_joint1"});
}

TEST(UrdfErrors, TooBigByBytes) {
  const std::string big = Panda() + "<!--" + std::string(10u << 20, 'x') + "-->";
  UrdfOptions o = PandaOptions();
  o.max_bytes = 1u << 20;
  // The cap's own message: the text never reached the parser (which would have named an
  // element).
  ExpectError(big, o, "urdf_xml", {"bytes", "cap is 1048576"});
  // Over the default 16 MiB cap.
  ExpectError(Panda() + "<!--" + std::string(17u << 20, 'x') + "-->", PandaOptions(), "urdf_xml",
              {"cap is 16777216 bytes"});
}

std::string LongChain(int n) {
  std::string x = "<robot name=\"long\"><link name=\"l0\"/>";
  for (int i = 1; i <= n; ++i) {
    const std::string li = std::to_string(i);
    x += "<link name=\"l" + li +
         "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" "
         "iyz=\"0\" izz=\"0.01\"/></inertial></link><joint name=\"j" +
         li + "\" type=\"continuous\"><parent link=\"l" + std::to_string(i - 1) +
         "\"/><child link=\"l" + li + "\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/></joint>";
  }
  return x + "</robot>";
}

TEST(UrdfErrors, TooManyLinksIsRefusedBeforeUrdfdomSeesTheText) {
  // 10⁵ links (about 25 MB): the byte cap would also fire, so raise it to reach the link cap.
  const std::string text = LongChain(100000);
  UrdfOptions o;
  o.end_effector_link = "l100000";
  o.max_bytes = 64u << 20;
  ExpectError(text, o, "urdf_xml", {"100001 <link> elements", "cap is 1024"});
  // A 10 MB URDF of 4·10⁴ links under the default byte cap: the link cap fires.
  const std::string ten_mb = LongChain(40000);
  EXPECT_GT(ten_mb.size(), 9u << 20);
  o.max_bytes = 16u << 20;
  ExpectError(ten_mb, o, "urdf_xml", {"<link> elements", "cap is 1024"});
}

TEST(UrdfErrors, DeeplyNestedXmlIsRefusedBeforeTinyXmlRecursesIntoIt) {
  std::string text = "<robot name=\"deep\">";
  for (int i = 0; i < 200000; ++i) text += "<a>";
  ExpectError(text, PandaOptions(), "urdf_xml", {"nested", "deep"});
  EXPECT_EQ(internal::MaxXmlDepth("<a><b/><c x='>'><!-- <d> --><![CDATA[<e>]]></c></a>"), 2);
}

TEST(UrdfLongChain, TwoThousandLinksParseWhenTheCapsAllowIt) {
  // urdfdom 3.0.1 recurses once per level of the tree, about 75 bytes of stack per level: with
  // 256 KiB of stack 3000 links parse and 4000 crash; with 8 MiB 10⁵ links still parse (in about
  // 6 s). The default cap (1024 links) needs under 80 KiB.
  const int n = 2000;
  UrdfOptions o;
  o.end_effector_link = "l" + std::to_string(n);
  o.max_links = n + 1;
  const StatusOr<std::shared_ptr<const SpatialArm>> arm = ParseQuietly(LongChain(n), o);
  ASSERT_THAT(arm, IsOk());
  ASSERT_EQ((*arm)->dof(), n);
  // Joint i's origin is 0.1 m along the previous link's x: a regular polygon when every joint
  // turns by the same angle.
  const double a = 2 * std::numbers::pi / n;
  const Eigen::Vector3d p = (*arm)->EndEffectorPosition(Eigen::VectorXd::Constant(n, a));
  // Sum of 0.1·(cos(k a), sin(k a)) for k = 0 … n−1 (the first offset is in the base frame)
  // closes the polygon: the end effector is back at the origin.
  EXPECT_LT(p.norm(), 1e-10);
  EXPECT_NEAR((*arm)->EndEffectorPosition(Eigen::VectorXd::Zero(n)).x(), 0.1 * n, 1e-9);
  o.max_links = n;  // one short: the cap error
  ExpectError(LongChain(n), o, "urdf_xml", {"cap is 2000"});
}

TEST(UrdfErrors, FloatingJointOnTheChain) {
  ExpectError(Edit(Panda(), R"(<joint name="panda_joint4" type="revolute">)",
                   R"(<joint name="panda_joint4" type="floating">)"),
              PandaOptions(), "urdf_xml", {"panda_joint4", "floating"});
}

TEST(UrdfErrors, PlanarJointOnTheChain) {
  ExpectError(Edit(Panda(), R"(<joint name="panda_joint2" type="revolute">)",
                   R"(<joint name="panda_joint2" type="planar">)"),
              PandaOptions(), "urdf_xml", {"panda_joint2", "planar"});
}

TEST(UrdfErrors, MimicJointOnTheChain) {
  ExpectError(Edit(Panda(), R"(<child link="panda_link3"/>)",
                   R"(<child link="panda_link3"/><mimic joint="panda_joint1" multiplier="2"/>)"),
              PandaOptions(), "urdf_xml", {"panda_joint3", "mimic"});
}

TEST(UrdfErrors, OffChainMimicOfAChainJoint) {
  // A finger that follows joint 7 would move with q; locking it at 0 would be wrong.
  const std::string text = Edit(
      Panda(), R"(<joint name="panda_finger_joint1" type="fixed">)",
      R"(<joint name="panda_finger_joint1" type="prismatic"><axis xyz="0 1 0"/><limit effort="20" lower="0" upper="0.04" velocity="0.2"/><mimic joint="panda_joint7"/>)");
  ExpectError(text, PandaOptions(), "urdf_xml", {"panda_finger_joint1", "panda_joint7"});
}

TEST(UrdfErrors, EndEffectorLinkMissingOrUnknown) {
  UrdfOptions o;
  ExpectError(Panda(), o, "end_effector_link", {"required"});
  o.end_effector_link = "no_such_link";
  ExpectError(Panda(), o, "end_effector_link", {"no_such_link"});
}

TEST(UrdfErrors, BaseLinkUnknown) {
  UrdfOptions o = PandaOptions();
  o.base_link = "no_such_base";
  ExpectError(Panda(), o, "base_link", {"no_such_base"});
}

TEST(UrdfErrors, NoPathFromBaseDownToEndEffector) {
  UrdfOptions o;
  o.base_link = "panda_link5";
  o.end_effector_link = "panda_link2";  // above the base
  ExpectError(Panda(), o, "end_effector_link", {"panda_link5", "panda_link2"});
  o.base_link = "panda_leftfinger";  // a sibling branch
  o.end_effector_link = "panda_hand_tcp";
  ExpectError(Panda(), o, "end_effector_link", {"panda_leftfinger", "panda_hand_tcp"});
  o.base_link = "panda_hand";  // only fixed joints in between
  ExpectError(Panda(), o, "end_effector_link", {"no movable joint"});
}

TEST(UrdfErrors, NegativeMass) {
  ExpectError(Edit(Panda(), R"(<mass value="3.228604"/>)", R"(<mass value="-3.2"/>)"),
              PandaOptions(), "urdf_xml", {"panda_link3", "negative"});
}

TEST(UrdfErrors, ZeroMassWithNonZeroInertia) {
  ExpectError(Edit(Panda(), R"(<mass value="3.228604"/>)", R"(<mass value="0"/>)"), PandaOptions(),
              "urdf_xml", {"panda_link3", "mass is 0"});
}

TEST(UrdfErrors, InertiaNotPositiveSemidefinite) {
  ExpectError(Edit(Panda(), kLink3Inertia,
                   R"(<inertia ixx="0.03" ixy="0.05" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>)"),
              PandaOptions(), "urdf_xml", {"panda_link3", "positive semidefinite"});
}

TEST(UrdfErrors, InertiaViolatesTriangleInequality) {
  ExpectError(Edit(Panda(), kLink3Inertia,
                   R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03"/>)"),
              PandaOptions(), "urdf_xml", {"panda_link3", "triangle inequality"});
}

TEST(UrdfErrors, ZeroLengthAxis) {
  ExpectError(Edit(Panda(), R"(<origin rpy="0 0 0" xyz="0 0 0.333"/>)",
                   R"(<origin rpy="0 0 0" xyz="0 0 0.333"/><axis xyz="0 0 0"/>)"),
              PandaOptions(), "urdf_xml", {"panda_joint1", "zero length"});
}

TEST(UrdfErrors, LowerLimitAboveUpper) {
  ExpectError(
      Edit(Panda(), R"(lower="-3.0718" upper="-0.0698")", R"(lower="-0.0698" upper="-3.0718")"),
      PandaOptions(), "urdf_xml", {"panda_joint4", "exceeds upper"});
}

TEST(UrdfErrors, LinkWithTwoParentJoints) {
  // base -> l1 -> l2 plus a second joint base -> l2: not a tree. urdfdom accepts it (the later
  // joint overwrites l2's parent), so FromUrdf must refuse it itself, naming the link and both
  // joints (it was INTERNAL "end effector is not on the last chain body").
  const std::string text = R"(<robot name="loop">
  <link name="base"/><link name="l1"/><link name="l2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="base"/><child link="l2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  UrdfOptions o;
  o.end_effector_link = "l2";
  ExpectError(text, o, "urdf_xml", {"link 'l2'", "two parent joints", "'j2'", "'j3'"});
}

// ---------------------------------------------------------------------------------------------
// What FromUrdf reads.

TEST(UrdfModel, NonUnitAxesAreNormalized) {
  const std::string scaled = Edit(Panda(), R"(<origin rpy="0 0 0" xyz="0 0 0.333"/>)",
                                  R"(<origin rpy="0 0 0" xyz="0 0 0.333"/><axis xyz="0 0 3.5"/>)");
  const StatusOr<std::shared_ptr<const SpatialArm>> a = ParseQuietly(scaled, PandaOptions());
  const StatusOr<std::shared_ptr<const SpatialArm>> b = ParseQuietly(Panda(), PandaOptions());
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, -0.3);
  MetricEval ea, eb;
  (*a)->WeightedMetric(q, MetricWeights{1, 1, 1}, 1, &ea);
  (*b)->WeightedMetric(q, MetricWeights{1, 1, 1}, 1, &eb);
  EXPECT_LT((ea.g - eb.g).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ea.dg[3] - eb.dg[3]).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(UrdfModel, JointTypesLimitsAndLockedJoints) {
  const std::string text = R"(<robot name="mixed">
    <link name="base"/>
    <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <link name="side"><inertial><mass value="0.5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <link name="tip"/>
    <joint name="rev" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="-1.5" upper="2" effort="30" velocity="0"/></joint>
    <joint name="cont" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/></joint>
    <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
      <limit lower="-0.1" upper="0.25" effort="100" velocity="0.5"/></joint>
    <joint name="wrist_side" type="continuous"><parent link="b"/><child link="side"/><origin xyz="0 0.2 0"/><axis xyz="1 0 0"/></joint>
    <joint name="tip_joint" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
  </robot>)";
  UrdfOptions o;
  o.end_effector_link = "tip";
  o.name = "my arm";
  const StatusOr<std::shared_ptr<const SpatialArm>> arm = ParseQuietly(text, o);
  ASSERT_THAT(arm, IsOk());
  const SpatialArm& s = **arm;
  EXPECT_EQ(s.name(), "my arm");
  EXPECT_EQ(s.base_link(), "base");
  EXPECT_EQ(s.end_effector_link(), "tip");
  ASSERT_EQ(s.dof(), 3);
  EXPECT_EQ(s.joints()[0].name, "rev");
  EXPECT_EQ(s.joints()[0].type, JointType::kRevolute);
  EXPECT_EQ(s.joints()[0].lower, -1.5);
  EXPECT_EQ(s.joints()[0].upper, 2.0);
  EXPECT_EQ(s.joints()[0].max_velocity, std::numeric_limits<double>::infinity());  // velocity 0
  EXPECT_EQ(s.joints()[0].max_effort, 30.0);
  EXPECT_EQ(s.joints()[1].type, JointType::kContinuous);
  EXPECT_EQ(s.joints()[1].lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.joints()[1].upper, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.joints()[1].max_velocity, std::numeric_limits<double>::infinity());  // no <limit>
  EXPECT_EQ(s.joints()[2].type, JointType::kPrismatic);
  EXPECT_EQ(s.joints()[2].lower, -0.1);
  EXPECT_EQ(s.joints()[2].upper, 0.25);
  EXPECT_EQ(s.joints()[2].max_velocity, 0.5);
  EXPECT_EQ(s.locked_joints(), std::vector<std::string>{"wrist_side"});
  EXPECT_THAT(s.limits().Validate(3), IsOk());
  EXPECT_EQ(s.limits().periodic, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(s.limits().lower[0], -1.5);
  EXPECT_EQ(s.limits().upper[2], 0.25);
  EXPECT_FALSE(s.limits().IsBounded(1));
  // The side body (locked at 0) moves with joint "cont": it is in body 1.
  EXPECT_DOUBLE_EQ(s.body_inertia(1).mass, 1.5);
  EXPECT_DOUBLE_EQ(s.moving_mass(), 3.5);
  // Prismatic along x at the end: the end effector moves by q_2 along the arm.
  const Eigen::Vector3d p0 = s.EndEffectorPosition(Eigen::Vector3d(0, 0, 0));
  const Eigen::Vector3d p1 = s.EndEffectorPosition(Eigen::Vector3d(0, 0, 0.2));
  EXPECT_LT((p0 - Eigen::Vector3d(0.7, 0, 0)).norm(), 1e-15);
  EXPECT_LT((p1 - Eigen::Vector3d(0.9, 0, 0)).norm(), 1e-15);
  // Against KDL, with the locked side body merged by KDL's arithmetic.
  const KDL::Chain chain = testing::KdlChain(text, "base", "tip");
  const Eigen::Vector3d q(0.4, -1.1, 0.15);
  MetricEval e;
  s.WeightedMetric(q, MetricWeights{0, 0, 1}, 0, &e);
  EXPECT_LT(testing::RelDiff(e.g, testing::KdlMass(chain, q)), 1e-14);
}

TEST(UrdfModel, MassOnlyLinksAboveOrFixedToTheBaseDoNotCount) {
  // Panda with base_link = panda_link1: panda_link0 (above) and link1 (the base itself) drop out.
  UrdfOptions o = PandaOptions();
  o.base_link = "panda_link1";
  const StatusOr<std::shared_ptr<const SpatialArm>> sub = ParseQuietly(Panda(), o);
  const StatusOr<std::shared_ptr<const SpatialArm>> full = ParseQuietly(Panda(), PandaOptions());
  ASSERT_THAT(sub, IsOk());
  ASSERT_THAT(full, IsOk());
  EXPECT_EQ((*sub)->dof(), 6);
  EXPECT_NEAR((*full)->moving_mass() - (*sub)->moving_mass(), 4.970684, 1e-12);  // link1
}

// ---------------------------------------------------------------------------------------------
// Built-in arms.

TEST(BuiltinArms, NamesDofsAndEndEffectors) {
  EXPECT_EQ(BuiltinSpatialArmNames(), (std::vector<std::string>{"ur5e", "ur5", "panda", "iiwa14"}));
  const std::vector<std::pair<std::string, int>> expected = {
      {"ur5e", 6}, {"ur5", 6}, {"panda", 7}, {"iiwa14", 7}};
  for (const auto& [name, dof] : expected) {
    const StatusOr<std::shared_ptr<const SpatialArm>> arm = BuiltinSpatialArm(name);
    ASSERT_THAT(arm, IsOk()) << name;
    EXPECT_EQ((*arm)->dof(), dof);
    EXPECT_EQ((*arm)->name(), name);
    EXPECT_TRUE((*arm)->locked_joints().empty()) << name;
    // Parsed once: the same object every time.
    EXPECT_EQ(BuiltinSpatialArm(name)->get(), arm->get());
    EXPECT_FALSE(BuiltinSpatialArmUrdf(name).empty());
  }
  EXPECT_EQ((*BuiltinSpatialArm("panda"))->end_effector_link(), "panda_hand_tcp");
  EXPECT_EQ((*BuiltinSpatialArm("iiwa14"))->end_effector_link(), "iiwa_link_ee");
  EXPECT_EQ((*BuiltinSpatialArm("ur5"))->joints()[0].max_velocity, 3.15);
  EXPECT_EQ((*BuiltinSpatialArm("panda"))->joints()[3].upper, -0.0698);
  EXPECT_THAT(BuiltinSpatialArm("kuka"), IsErrorWithField(StatusCode::kInvalidArgument, "name"));
  EXPECT_THAT(BuiltinSpatialArm("kuka").status().message(), HasSubstr("ur5e, ur5, panda, iiwa14"));
  EXPECT_TRUE(BuiltinSpatialArmUrdf("kuka").empty());
}

// ---------------------------------------------------------------------------------------------
// SHA-256 and the cache.

std::string Hex(const internal::Sha256Digest& d) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : d) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

TEST(Sha256, FipsTestVectors) {
  // FIPS 180-2 appendix B and the empty message.
  EXPECT_EQ(Hex(internal::Sha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Hex(internal::Sha256("")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Hex(internal::Sha256("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Hex(internal::Sha256(std::string(1000000, 'a'))),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the padding boundary (55, 56, 64 bytes) differ from each other.
  EXPECT_NE(Hex(internal::Sha256(std::string(55, 'a'))),
            Hex(internal::Sha256(std::string(56, 'a'))));
  EXPECT_EQ(Hex(internal::Sha256(std::string(64, 'a'))),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(UrdfCache, HitReturnsTheSameObjectWithoutParsing) {
  UrdfCache cache(8, 64u << 20);
  const StatusOr<std::shared_ptr<const SpatialArm>> a = cache.Get(Panda(), PandaOptions());
  ASSERT_THAT(a, IsOk());
  EXPECT_EQ(cache.stats().misses, 1);
  EXPECT_EQ(cache.stats().hits, 0);
  const StatusOr<std::shared_ptr<const SpatialArm>> b = cache.Get(Panda(), PandaOptions());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ(a->get(), b->get());
  EXPECT_EQ(cache.stats().misses, 1);
  EXPECT_EQ(cache.stats().hits, 1);
  EXPECT_EQ(cache.stats().entries, 1u);
  // A different end effector, base or name is a different entry.
  UrdfOptions o = PandaOptions();
  o.end_effector_link = "panda_link7";
  const StatusOr<std::shared_ptr<const SpatialArm>> c = cache.Get(Panda(), o);
  ASSERT_THAT(c, IsOk());
  EXPECT_NE(c->get(), a->get());
  o = PandaOptions();
  o.base_link = "panda_link1";
  ASSERT_THAT(cache.Get(Panda(), o), IsOk());
  EXPECT_EQ(cache.stats().misses, 3);
  EXPECT_EQ(cache.stats().entries, 3u);
  // One changed byte in the text: a miss.
  ASSERT_THAT(cache.Get(Panda() + " ", PandaOptions()), IsOk());
  EXPECT_EQ(cache.stats().misses, 4);
  // Errors are returned, not cached.
  UrdfOptions bad = PandaOptions();
  bad.end_effector_link = "nope";
  EXPECT_THAT(cache.Get(Panda(), bad),
              IsErrorWithField(StatusCode::kInvalidArgument, "end_effector_link"));
  EXPECT_THAT(cache.Get(Panda(), bad),
              IsErrorWithField(StatusCode::kInvalidArgument, "end_effector_link"));
  EXPECT_EQ(cache.stats().entries, 4u);
  // Caps hold on hits too.
  UrdfOptions small = PandaOptions();
  small.max_links = 3;
  EXPECT_THAT(cache.Get(Panda(), small),
              IsErrorWithField(StatusCode::kInvalidArgument, "urdf_xml"));
  small = PandaOptions();
  small.max_bytes = 100;
  EXPECT_THAT(cache.Get(Panda(), small),
              IsErrorWithField(StatusCode::kInvalidArgument, "urdf_xml"));
}

TEST(UrdfCache, CapacityInEntriesAndBytesIsRespectedLeastRecentlyUsedFirst) {
  UrdfCache cache(2, 64u << 20);
  const std::string t1 = Panda(), t2 = Panda() + " ", t3 = Panda() + "  ";
  const std::shared_ptr<const SpatialArm> a1 = *cache.Get(t1, PandaOptions());
  ASSERT_THAT(cache.Get(t2, PandaOptions()), IsOk());
  ASSERT_THAT(cache.Get(t1, PandaOptions()), IsOk());  // t1 is now the most recent
  ASSERT_THAT(cache.Get(t3, PandaOptions()), IsOk());  // evicts t2
  EXPECT_EQ(cache.stats().entries, 2u);
  EXPECT_EQ(cache.stats().evictions, 1);
  const long misses = cache.stats().misses;
  EXPECT_EQ(cache.Get(t1, PandaOptions())->get(), a1.get());  // still there
  EXPECT_EQ(cache.stats().misses, misses);
  ASSERT_THAT(cache.Get(t2, PandaOptions()), IsOk());  // was evicted: parses again
  EXPECT_EQ(cache.stats().misses, misses + 1);

  // Bytes: room for about two Panda texts.
  UrdfCache small(100, 2 * Panda().size() + 4000);
  for (int i = 0; i < 5; ++i)
    ASSERT_THAT(small.Get(Panda() + std::string(i, ' '), PandaOptions()), IsOk());
  EXPECT_LE(small.stats().bytes, 2 * Panda().size() + 4000);
  EXPECT_LE(small.stats().entries, 2u);
  EXPECT_GE(small.stats().entries, 1u);
  // An entry larger than the whole budget is returned but not kept.
  UrdfCache tiny(100, 1000);
  ASSERT_THAT(tiny.Get(Panda(), PandaOptions()), IsOk());
  EXPECT_EQ(tiny.stats().entries, 0u);
  EXPECT_EQ(tiny.stats().bytes, 0u);
}

TEST(UrdfCache, ConcurrentGetsAreSafeAndShareEntries) {
  UrdfCache cache(3, 64u << 20);
  std::vector<std::string> texts;
  for (int i = 0; i < 5; ++i) texts.push_back(Panda() + std::string(i, ' '));
  std::vector<std::thread> threads;
  std::vector<int> failures(6, 0);
  for (int t = 0; t < 6; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 40; ++rep) {
        const std::string& text = texts[static_cast<size_t>((rep * 7 + t) % 5)];
        const StatusOr<std::shared_ptr<const SpatialArm>> arm = cache.Get(text, PandaOptions());
        if (!arm.ok() || (*arm)->dof() != 7) ++failures[t];
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int f : failures) EXPECT_EQ(f, 0);
  const UrdfCache::Stats s = cache.stats();
  EXPECT_EQ(s.hits + s.misses, 240);
  EXPECT_LE(s.entries, 3u);
}

}  // namespace
}  // namespace geodesic
