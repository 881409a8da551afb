// The 3-D view's page writer on its own (no server): the template's markers, the inlined files,
// the page's JSON read back to the last bit, escaping, the scene/geometry/clearance messages, and
// scene files. The page in a browser: view_in_chromium_test.py.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "proto_output.h"
#include "scene_file.h"
#include "view_assets.h"
#include "view_page.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;
using google::protobuf::Struct;
using google::protobuf::Value;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A 2-joint spatial trajectory whose numbers are hard to print: thirds, tiny, huge, subnormal,
// negative zero and one NaN (not finite: null).
Trajectory Awkward() {
  Trajectory tr;
  tr.dof = 2;
  tr.joint_names = {"shoulder", "slider"};
  tr.joint_units = {"rad", "m"};
  tr.spatial = true;
  const double values[] = {
      1.0 / 3.0, 0.1, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, 123456789.123456789, -2.5e-17};
  for (int k = 0; k < 4; ++k) {
    TrajectoryPoint p;
    p.t = values[k] * (k + 1);
    p.q = {values[(k + 1) % 8], values[(k + 2) % 8]};
    p.qd = {values[(k + 3) % 8], values[(k + 4) % 8]};
    p.qdd = {values[(k + 5) % 8], k == 2 ? std::nan("") : values[(k + 6) % 8]};
    p.ee = {values[(k + 7) % 8], 0.25, -1.0};
    p.speed = std::sqrt(2.0) + k;
    p.chain = {{0, 0, 0}, {0, 0, 0.3}, {values[k], 0.2, 0.1 * k}};
    p.body_poses = {{0, 0, 0, 1, 0, 0, 0}, {0.1, 0.2, 0.3, std::sqrt(0.5), 0, std::sqrt(0.5), 0}};
    tr.points.push_back(p);
  }
  tr.baseline_ee = {{0.5, 0.25, 1.0 / 7.0}, {0.6, 0.3, 0.2}};
  return tr;
}

ViewAnswer Answer() {
  ViewAnswer a;
  a.kind = "solve";
  a.robot = "toy</script><script>alert(1)</script>\"\\";
  a.metric.set_kind(v1::METRIC_KIND_COMBINED);
  a.metric.set_c(0.5);
  a.metric.set_d(2.0);
  a.outcome = "CONVERGED";
  a.length = 1.0 / 3.0;
  a.duration = 2.0;
  return a;
}

Struct Parse(const std::string& json) {
  Struct s;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &s);
  EXPECT_TRUE(status.ok()) << status.message() << "\n" << json.substr(0, 400);
  return s;
}

const Value& At(const Value& v, int i) { return v.list_value().values(i); }
const Value& Field(const Struct& s, const std::string& key) { return s.fields().at(key); }
const Value& Field(const Value& v, const std::string& key) {
  return v.struct_value().fields().at(key);
}

// The JSON value reads back as the double, bit for bit (null for a non-finite one).
void ExpectSame(const Value& v, double expected, const std::string& where) {
  if (!std::isfinite(expected)) {
    EXPECT_EQ(v.kind_case(), Value::kNullValue) << where;
    return;
  }
  ASSERT_EQ(v.kind_case(), Value::kNumberValue) << where;
  EXPECT_EQ(v.number_value(), expected) << where;
  EXPECT_EQ(std::signbit(v.number_value()), std::signbit(expected)) << where;
}

TEST(ViewAssets, TemplateHasEachMarkerOnceAndTheFilesAreEmbedded) {
  const std::string page(view_assets::Find("page"));
  for (const char* marker :
       {"@@GEODESIC_VIEW_DATA@@", "@@GEODESIC_VIEW_THREE@@", "@@GEODESIC_VIEW_SCRIPT@@"}) {
    EXPECT_EQ(Count(page, marker), 1u) << marker;
  }
  EXPECT_LT(page.find("@@GEODESIC_VIEW_DATA@@"), page.find("@@GEODESIC_VIEW_THREE@@"));
  EXPECT_LT(page.find("@@GEODESIC_VIEW_THREE@@"), page.find("@@GEODESIC_VIEW_SCRIPT@@"));
  const std::string three(view_assets::Find("three"));
  EXPECT_GT(three.size(), 600'000u);
  EXPECT_NE(three.find("REVISION"), std::string::npos);
  EXPECT_NE(three.find("\"170\""), std::string::npos);  // three@0.170.0
  EXPECT_NE(std::string(view_assets::Find("viewer")).find("geodesic.view/1"), std::string::npos);
  EXPECT_TRUE(view_assets::Find("nothing").empty());
  // Inlined into <script> elements: none may end its element early or open another.
  for (const char* name : {"three", "viewer"}) {
    const std::string text(view_assets::Find(name));
    for (const char* bad : {"</script", "<!--", "<script"}) {
      EXPECT_EQ(text.find(bad), std::string::npos) << name << " contains " << bad;
    }
  }
}

TEST(ViewPage, FillsTheTemplateWithTheDataThreeAndTheViewer) {
  const Trajectory tr = Awkward();
  const std::string html = RenderViewPage(tr, Answer());
  EXPECT_EQ(Count(html, "@@GEODESIC_VIEW"), 0u);
  EXPECT_EQ(Count(html, "</script>"), 3u);  // the robot name's "</script>" is escaped
  EXPECT_NE(html.find(std::string(view_assets::Find("three"))), std::string::npos);
  EXPECT_NE(html.find(std::string(view_assets::Find("viewer"))), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"geodesic-view-data\">";
  const size_t begin = html.find(open) + open.size();
  const std::string json = html.substr(begin, html.find("</script>", begin) - begin);
  EXPECT_EQ(json, ViewPageJson(tr, Answer()));
}

TEST(ViewPage, JsonReadsBackEveryDoubleExactly) {
  const Trajectory tr = Awkward();
  const Struct page = Parse(ViewPageJson(tr, Answer()));
  EXPECT_EQ(Field(page, "schema").string_value(), "geodesic.view/1");
  const Value& s = Field(page, "samples");
  for (int k = 0; k < 4; ++k) {
    const TrajectoryPoint& p = tr.points[static_cast<size_t>(k)];
    const std::string at = "sample " + std::to_string(k);
    ExpectSame(At(Field(s, "t"), k), p.t, at + " t");
    for (int j = 0; j < 2; ++j) {
      const auto uj = static_cast<size_t>(j);
      ExpectSame(At(At(Field(s, "q"), k), j), p.q[uj], at + " q");
      ExpectSame(At(At(Field(s, "qd"), k), j), p.qd[uj], at + " qd");
      ExpectSame(At(At(Field(s, "qdd"), k), j), p.qdd[uj], at + " qdd");
    }
    for (int i = 0; i < 3; ++i) {
      ExpectSame(At(At(Field(s, "ee"), k), i), p.ee[static_cast<size_t>(i)], at + " ee");
      ExpectSame(At(At(At(Field(s, "chain"), k), 2), i), p.chain[2][static_cast<size_t>(i)],
                 at + " chain");
    }
    for (int i = 0; i < 7; ++i) {
      ExpectSame(At(At(At(Field(s, "body_poses"), k), 1), i),
                 p.body_poses[1][static_cast<size_t>(i)], at + " body pose");
    }
    ExpectSame(At(Field(s, "speed"), k), p.speed, at + " speed");
  }
  ExpectSame(At(At(Field(page, "baseline_ee"), 0), 2), 1.0 / 7.0, "baseline");
  const Value& answer = Field(page, "answer");
  EXPECT_EQ(Field(answer, "robot").string_value(), Answer().robot);  // escaped, read back
  EXPECT_EQ(Field(Field(answer, "metric"), "kind").string_value(), "combined");
  ExpectSame(Field(Field(answer, "metric"), "c"), 0.5, "c");
  ExpectSame(Field(answer, "length"), 1.0 / 3.0, "length");
  const Value& joints = Field(page, "joints");
  EXPECT_EQ(Field(At(joints, 1), "name").string_value(), "slider");
  EXPECT_EQ(Field(At(joints, 1), "unit").string_value(), "m");
  EXPECT_TRUE(Field(page, "spatial").bool_value());
  for (const char* absent : {"scene", "geometry", "clearance"}) {
    EXPECT_EQ(Field(page, absent).kind_case(), Value::kNullValue) << absent;
  }
}

TEST(ViewPage, SceneGeometryAndClearanceGoInAsProtoJsonWithFieldNames) {
  ViewAnswer a = Answer();
  a.scene.emplace();
  v1::Obstacle* box = a.scene->add_obstacles();
  box->set_id("shelf<1>");
  box->mutable_box()->mutable_center()->set_x(0.5);
  for (double h : {0.1, 0.2, 1.0 / 3.0}) box->mutable_box()->add_half_extents(h);
  a.scene->set_margin(0.02);
  a.geometry.emplace();
  a.geometry->add_bodies("base");
  v1::RobotGeometryInfo::Sphere* sphere = a.geometry->add_spheres();
  sphere->set_link("link1");
  sphere->set_body(0);
  sphere->mutable_center()->set_z(0.1);
  sphere->set_radius(0.05);
  a.clearance.emplace();
  a.clearance->set_min_distance(std::numeric_limits<double>::infinity());
  a.clearance->set_obstacle_id("shelf<1>");
  a.clearance->set_configurations_checked(12345);
  const std::string json = ViewPageJson(Awkward(), a);
  EXPECT_EQ(json.find('<'), std::string::npos);
  const Struct page = Parse(json);
  const Value& obstacle = At(Field(Field(page, "scene"), "obstacles"), 0);
  EXPECT_EQ(Field(obstacle, "id").string_value(), "shelf<1>");
  ExpectSame(At(Field(Field(obstacle, "box"), "half_extents"), 2), 1.0 / 3.0, "half extent");
  ExpectSame(Field(Field(page, "scene"), "margin"), 0.02, "margin");
  const Value& s = At(Field(Field(page, "geometry"), "spheres"), 0);
  EXPECT_EQ(Field(s, "link").string_value(), "link1");
  ExpectSame(Field(Field(s, "center"), "z"), 0.1, "sphere centre");
  const Value& c = Field(page, "clearance");
  EXPECT_EQ(Field(c, "min_distance").string_value(), "Infinity");  // proto JSON's spelling
  EXPECT_EQ(Field(c, "obstacle_id").string_value(), "shelf<1>");
  EXPECT_EQ(Field(c, "configurations_checked").string_value(), "12345");  // int64: a string
}

TEST(ViewPage, BodyPosesFromSamplesWithTheIdentityForAnUnsetOrientation) {
  v1::SampleBatch batch;
  v1::Sample* s = batch.add_samples();
  s->add_q(0.0);
  v1::Pose* base = s->add_body_poses();
  base->mutable_position()->set_z(0.5);
  v1::Pose* turned = s->add_body_poses();
  turned->mutable_orientation()->set_w(0.0);
  turned->mutable_orientation()->set_z(1.0);
  Trajectory tr;
  AppendSamples(batch, &tr);
  ASSERT_EQ(tr.points.size(), 1u);
  const std::array<double, 7> identity_at = {0, 0, 0.5, 1, 0, 0, 0};
  const std::array<double, 7> half_turn = {0, 0, 0, 0, 0, 0, 1};
  EXPECT_EQ(tr.points[0].body_poses.at(0), identity_at);
  EXPECT_EQ(tr.points[0].body_poses.at(1), half_turn);
}

TEST(ViewPage, AnswersOfShotsAndSolves) {
  Trajectory tr;
  TrajectoryPoint p;
  p.speed = 1.5;
  tr.points.push_back(p);
  v1::ShootSummary shot;
  shot.set_outcome(v1::SHOOT_OUTCOME_SINGULARITY);
  shot.set_t_reached(0.75);
  shot.mutable_chain()->set_robot("panda");
  v1::Metric metric;
  metric.set_kind(v1::METRIC_KIND_KINETIC);
  ViewAnswer a = ShootViewAnswer(shot, metric, tr);
  EXPECT_EQ(a.kind, "shoot");
  EXPECT_EQ(a.robot, "panda");
  EXPECT_EQ(a.outcome, "SINGULARITY");
  EXPECT_EQ(a.length, 1.5 * 0.75);
  EXPECT_EQ(a.duration, 0.75);
  shot.mutable_time_law()->set_law("time_optimal");
  shot.mutable_time_law()->set_duration(3.25);
  a = ShootViewAnswer(shot, metric, tr);
  EXPECT_TRUE(std::isnan(a.length));  // retimed: no constant speed
  EXPECT_EQ(a.duration, 3.25);

  v1::TwoPointSummary solve;
  solve.set_outcome(v1::TWO_POINT_OUTCOME_ITERATION_LIMIT);
  solve.set_length(2.5);
  solve.set_duration(4.0);
  a = SolveViewAnswer(solve, metric);
  EXPECT_EQ(a.kind, "solve");
  EXPECT_EQ(a.outcome, "ITERATION_LIMIT");
  EXPECT_EQ(a.length, 2.5);
  EXPECT_EQ(a.duration, 4.0);
}

TEST(ViewPage, WriteAndReport) {
  const std::string path = ::testing::TempDir() + "view_page_test.html";
  std::ostringstream out, err;
  ASSERT_TRUE(WriteViewAndReport(Awkward(), Answer(), path, true, out, err)) << err.str();
  EXPECT_EQ(out.str().rfind("view written to " + path + " (4 samples, ", 0), 0u) << out.str();
  std::ifstream in(path, std::ios::binary);
  std::stringstream written;
  written << in.rdbuf();
  EXPECT_EQ(written.str(), RenderViewPage(Awkward(), Answer()));
  std::remove(path.c_str());

  Trajectory no_chain = Awkward();
  for (TrajectoryPoint& p : no_chain.points) p.chain.clear();
  EXPECT_FALSE(WriteViewAndReport(no_chain, Answer(), path, true, out, err));
  EXPECT_NE(err.str().find("carry no chain points"), std::string::npos) << err.str();
  err.str("");
  EXPECT_FALSE(WriteViewAndReport(Awkward(), Answer(), "/nonexistent-dir/v.html", true, out, err));
  EXPECT_NE(err.str().find("cannot write /nonexistent-dir/v.html"), std::string::npos) << err.str();
}

// --- scene files -----------------------------------------------------------------------------

std::string SceneError(const std::string& json) {
  const std::string path = ::testing::TempDir() + "view_page_scene.json";
  std::ofstream(path) << json;
  v1::Scene scene;
  std::string error;
  const bool ok = ReadSceneFile(path, &scene, &error);
  std::remove(path.c_str());
  if (ok) return "ok";
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  return error.substr(path.size() + 2);
}

TEST(SceneFile, ReadsEveryShapeInEitherSpelling) {
  EXPECT_EQ(SceneError(R"({"obstacles": [
      {"id": "shelf", "box": {"center": {"x": 0.5}, "halfExtents": [0.1, 0.2, 0.3],
                              "orientation": {"w": 0.6, "z": 0.8}}},
      {"id": "ball", "sphere": {"center": {"z": 1}, "radius": 0.1}},
      {"id": "pole", "capsule": {"a": {}, "b": {"z": 1}, "radius": 0.05}},
      {"id": "floor", "half_space": {"point": {}, "normal": {"z": 2}}}], "margin": 0.01})"),
            "ok");
}

TEST(SceneFile, NamesTheOffendingField) {
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "a", "sphere": {"radius": 0.1}},
      {"id": "b", "box": {"half_extents": [0.1, -0.2, 0.3]}}]})"),
            "obstacles[1].box.half_extents[1] = -0.2: must be finite and > 0");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "a", "box": {"half_extents": [0.1, 0.2]}}]})"),
            "obstacles[0].box.half_extents: expected 3 entries, got 2");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "a", "sphere": {"radius": "NaN"}}]})"),
            "obstacles[0].sphere.radius = nan: must be finite and > 0");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "a", "sphere": {"radius": 1}},
      {"id": "a", "sphere": {"radius": 1}}]})"),
            "obstacles[1].id: 'a' is not unique in the scene");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "a"}]})"),
            "obstacles[0]: needs a shape: sphere, box, capsule or half_space");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"sphere": {"radius": 1}}]})"),
            "obstacles[0].id: must be 1 to 128 bytes long");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "f", "half_space": {"normal": {}}}]})"),
            "obstacles[0].half_space.normal: must be longer than 1e-9");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "c", "capsule": {"a": {"x": "Infinity"},
      "radius": 1}}]})"),
            "obstacles[0].capsule.a.x = inf: must be finite");
  EXPECT_EQ(SceneError(R"({"obstacles": [{"id": "b", "box": {"half_extents": [1, 1, 1],
      "orientation": {"w": 0.5}}}]})"),
            "obstacles[0].box.orientation: norm 0.5 must be within 1e-6 of 1");
  EXPECT_EQ(SceneError(R"({"margin": -1})"), "margin = -1: must be finite and >= 0");
  EXPECT_NE(SceneError(R"({"obstacle": []})").find("not a geodesic.v1.Scene in JSON"),
            std::string::npos);
  EXPECT_NE(SceneError("{").find("not a geodesic.v1.Scene in JSON"), std::string::npos);
  v1::Scene scene;
  std::string error;
  EXPECT_FALSE(ReadSceneFile("/nonexistent-dir/scene.json", &scene, &error));
  EXPECT_EQ(error, "--scene: cannot read /nonexistent-dir/scene.json");
}

}  // namespace
}  // namespace geodesic::cli
