// The arm drawn in the trajectory figure and the animation (client/svg_plot.h, svg_animate.h),
// on trajectories built from closed-form kinematics: a planar 2R arm with unit links, and a
// made-up spatial chain.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "svg_animate.h"
#include "svg_plot.h"

namespace geodesic::cli {
namespace {

// Planar 2R, unit links, q(t) = (t, 2t) on [0, 1], n samples; with or without chain points.
Trajectory Planar2R(int n, bool chain) {
  Trajectory trajectory;
  trajectory.dof = 2;
  for (int i = 0; i < n; ++i) {
    TrajectoryPoint p;
    p.t = static_cast<double>(i) / (n - 1);
    p.q = {p.t, 2 * p.t};
    p.qd = {1, 2};
    p.speed = 1;
    const double a = p.q[0], b = p.q[0] + p.q[1];
    const std::array<double, 3> elbow = {std::cos(a), std::sin(a), 0};
    p.ee = {elbow[0] + std::cos(b), elbow[1] + std::sin(b), 0};
    if (chain) p.chain = {{0, 0, 0}, elbow, p.ee};
    trajectory.points.push_back(p);
  }
  return trajectory;
}

std::vector<const PlotSeries*> Arms(const PlotPanel& panel) {
  std::vector<const PlotSeries*> arms;
  for (const PlotSeries& s : panel.series) {
    if (s.kind == "arm") arms.push_back(&s);
  }
  return arms;
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST(EvenlySpacedIndices, FirstAndLastIncludedIncreasing) {
  const std::vector<size_t> idx = EvenlySpacedIndices(101, 8);
  ASSERT_EQ(idx.size(), 8u);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), 100u);
  for (size_t k = 1; k < idx.size(); ++k) EXPECT_GT(idx[k], idx[k - 1]);
  EXPECT_EQ(EvenlySpacedIndices(5, 8), (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(EvenlySpacedIndices(5, 1), (std::vector<size_t>{4}));
  EXPECT_TRUE(EvenlySpacedIndices(0, 8).empty());
}

// The end-effector panel draws the 2R arm at 8 times: each pose ends at its sample's end
// effector, both links are 1 long in data units, and the poses go from faint to strong.
TEST(ArmInTrajectoryFigure, Planar2RPosesEndAtTheEndEffectorWithUnitLinks) {
  const Trajectory trajectory = Planar2R(41, true);
  const std::vector<PlotPanel> panels = TrajectoryPanels(trajectory);
  const PlotPanel* path = nullptr;
  for (const PlotPanel& p : panels) {
    if (p.title == "End-effector path") path = &p;
  }
  ASSERT_NE(path, nullptr);
  const std::vector<const PlotSeries*> arms = Arms(*path);
  ASSERT_EQ(arms.size(), static_cast<size_t>(kArmPoses));
  EXPECT_EQ(ExpectedArmCount(trajectory), kArmPoses);
  const std::vector<size_t> at = EvenlySpacedIndices(trajectory.points.size(), kArmPoses);
  for (size_t k = 0; k < arms.size(); ++k) {
    const PlotSeries& arm = *arms[k];
    EXPECT_EQ(arm.pose, static_cast<int>(k));
    ASSERT_EQ(arm.x.size(), 3u);
    const TrajectoryPoint& sample = trajectory.points[at[k]];
    EXPECT_NEAR(arm.x.back(), sample.ee[0], 1e-15);
    EXPECT_NEAR(arm.y.back(), sample.ee[1], 1e-15);
    EXPECT_EQ(arm.x.front(), 0.0);
    EXPECT_EQ(arm.y.front(), 0.0);
    for (size_t j = 1; j < 3; ++j) {
      EXPECT_NEAR(std::hypot(arm.x[j] - arm.x[j - 1], arm.y[j] - arm.y[j - 1]), 1.0, 1e-14);
    }
    if (k > 0) {
      EXPECT_GT(arm.opacity, arms[k - 1]->opacity);
      EXPECT_TRUE(arm.label.empty());  // one legend entry for all poses
    }
  }
  EXPECT_FALSE(arms.front()->label.empty());
  EXPECT_DOUBLE_EQ(arms.back()->opacity, 1.0);

  const std::string svg = RenderSvg("2R", panels, 2, 600, 420, "trajectory");
  EXPECT_EQ(Count(svg, "<polyline class=\"arm\" data-pose=\""), kArmPoses);
  EXPECT_EQ(Count(svg, "<polyline class=\"curve\""), ExpectedCurveCount(trajectory));
  EXPECT_EQ(Count(svg, "data-figure=\"trajectory\""), 1);
}

TEST(ArmInTrajectoryFigure, NoChainPointsNoArm) {
  const Trajectory trajectory = Planar2R(41, false);
  for (const PlotPanel& p : TrajectoryPanels(trajectory)) EXPECT_TRUE(Arms(p).empty());
  EXPECT_EQ(ExpectedArmCount(trajectory), 0);
  EXPECT_EQ(RenderTrajectoryAnimation(trajectory, "x"), "");
  std::string error;
  EXPECT_FALSE(WriteTrajectoryAnimation(trajectory, "x", "/tmp/never-written.svg", &error));
  EXPECT_NE(error.find("chain points"), std::string::npos);
}

// A spatial arm is drawn in both projections: the side view shows z.
TEST(ArmInTrajectoryFigure, SpatialArmInBothViews) {
  Trajectory trajectory = Planar2R(5, true);  // fewer samples than poses: every sample drawn
  trajectory.spatial = true;
  for (TrajectoryPoint& p : trajectory.points) {
    for (auto& c : p.chain) c[2] = 0.5 + c[0];
    p.ee = p.chain.back();
  }
  EXPECT_EQ(ExpectedArmCount(trajectory), 10);
  int arms = 0;
  for (const PlotPanel& p : TrajectoryPanels(trajectory)) {
    const bool side = p.title.find("side") != std::string::npos;
    for (const PlotSeries* arm : Arms(p)) {
      ++arms;
      const TrajectoryPoint& sample = trajectory.points[static_cast<size_t>(arm->pose)];
      EXPECT_DOUBLE_EQ(arm->y.back(), side ? sample.ee[2] : sample.ee[1]);
    }
  }
  EXPECT_EQ(arms, 10);
}

// The animation: one moving arm per view with a value per frame, one time readout per frame,
// looping SMIL without script.
TEST(Animation, FramesArmsAndReadouts) {
  const Trajectory trajectory = Planar2R(41, true);
  const std::string svg = RenderTrajectoryAnimation(trajectory, "2R");
  EXPECT_EQ(AnimationFrameCount(trajectory), 41);
  EXPECT_EQ(Count(svg, "data-figure=\"animation\""), 1);
  EXPECT_EQ(Count(svg, "data-frames=\"41\""), 1);
  EXPECT_EQ(Count(svg, "<text class=\"time\""), 41);
  EXPECT_EQ(Count(svg, "data-pose=\"moving\""), 1);
  EXPECT_EQ(Count(svg, "repeatCount=\"indefinite\""), 42);  // the arm and 41 readouts
  EXPECT_EQ(Count(svg, "<script"), 0);
  EXPECT_NE(svg.find(">t = 0.500 s<"), std::string::npos);
  EXPECT_NE(svg.find("data-series=\"ee\""), std::string::npos);
  const size_t values = svg.find("attributeName=\"points\"");
  ASSERT_NE(values, std::string::npos);
  const size_t begin = svg.find("values=\"", values) + 8;
  const std::string list = svg.substr(begin, svg.find('"', begin) - begin);
  EXPECT_EQ(Count(list, ";"), 40);

  Trajectory spatial = trajectory;
  spatial.spatial = true;
  EXPECT_EQ(Count(RenderTrajectoryAnimation(spatial, "s"), "data-pose=\"moving\""), 2);
  AnimationOptions few;
  few.max_frames = 10;
  EXPECT_EQ(AnimationFrameCount(trajectory, few), 10);
  EXPECT_EQ(Count(RenderTrajectoryAnimation(trajectory, "2R", few), "<text class=\"time\""), 10);
}

}  // namespace
}  // namespace geodesic::cli
