// The Riemannian surface (paper Fig. 5): the embedding is an isometry (its first fundamental
// form, by finite differences of X, equals the closed-form metric of the planar 2R), the
// arc-length surface is the flat workspace disc, a partial angle appears exactly when
// |d√g11/dσ| > 1, the drawn geodesic lies on the surface, and the server-fed path gives the
// same surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "server_test_util.h"
#include "surface_embedding.h"
#include "surface_figure.h"
#include "svg_surface.h"

namespace geodesic::cli {
namespace {

constexpr double kPi = std::numbers::pi;

// The planar 2R with point masses at the link tips: c·G + d·M, G = JᵀJ of the tip, M the
// kinetic-energy metric, and their θ2 derivatives, in closed form.
struct Planar2R {
  double l1 = 1, l2 = 1, m1 = 1, m2 = 1;
  double c = 0, d = 1;  // weights of G and M
  MetricAt At(double q2) const {
    const double co = std::cos(q2), si = std::sin(q2);
    const double g11 = l1 * l1 + l2 * l2 + 2 * l1 * l2 * co, g12 = l2 * l2 + l1 * l2 * co;
    const double g22 = l2 * l2;
    const double k11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * co;
    const double k12 = m2 * l2 * l2 + m2 * l1 * l2 * co, k22 = m2 * l2 * l2;
    return {c * g11 + d * k11,
            c * g12 + d * k12,
            c * g22 + d * k22,
            -2 * l1 * l2 * si * (c + d * m2),
            -l1 * l2 * si * (c + d * m2),
            0.0};
  }
  MetricSampler Sampler() const {
    return [*this](double q2, MetricAt* out, std::string*) {
      *out = At(q2);
      return true;
    };
  }
};

SurfaceEmbedding Build(const MetricSampler& sampler, Theta2Domain domain = {}) {
  SurfaceEmbedding s;
  std::string error;
  EXPECT_TRUE(SurfaceEmbedding::Build(sampler, domain, &s, &error)) << error;
  return s;
}

// The first fundamental form by 8th-order central differences of X, written out here rather
// than taken from the library.
std::array<double, 3> FundamentalForm(const SurfaceEmbedding& s, double q1, double q2) {
  const double h = 5e-3, w[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  Point3 d1{}, d2{};
  for (int j = 1; j <= 4; ++j) {
    Point3 a, b, c, e;
    EXPECT_TRUE(s.X(q1 + j * h, q2, &a) && s.X(q1 - j * h, q2, &b) && s.X(q1, q2 + j * h, &c) &&
                s.X(q1, q2 - j * h, &e));
    for (int i = 0; i < 3; ++i) {
      d1[i] += w[j - 1] * (a[i] - b[i]) / h;
      d2[i] += w[j - 1] * (c[i] - e[i]) / h;
    }
  }
  auto dot = [](const Point3& a, const Point3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  return {dot(d1, d1), dot(d1, d2), dot(d2, d2)};
}

// Random (θ1, θ2) on the sheets, away from their ends.
std::vector<std::array<double, 2>> RandomPoints(const SurfaceEmbedding& s, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::array<double, 2>> out;
  for (int i = 0; i < n; ++i) {
    const Sheet& sheet = s.sheets()[static_cast<size_t>(i) % s.sheets().size()];
    std::uniform_real_distribution<double> u1(-4.0, 4.0), u2(sheet.lo + 0.05, sheet.hi - 0.05);
    out.push_back({u1(rng), u2(rng)});
  }
  return out;
}

void ExpectIsometry(const SurfaceEmbedding& s, const Planar2R& arm) {
  for (const auto& [q1, q2] : RandomPoints(s, 60, 7)) {
    const std::array<double, 3> efg = FundamentalForm(s, q1, q2);
    const MetricAt g = arm.At(q2);
    EXPECT_NEAR(efg[0], g.g11, 1e-9) << "q = " << q1 << ", " << q2;
    EXPECT_NEAR(efg[1], g.g12, 1e-9) << "q = " << q1 << ", " << q2;
    EXPECT_NEAR(efg[2], g.g22, 1e-9) << "q = " << q1 << ", " << q2;
    // The library's own difference formula agrees.
    std::array<double, 3> lib;
    ASSERT_TRUE(FirstFundamentalForm(s, q1, q2, &lib, 5e-3));
    EXPECT_NEAR(lib[2], g.g22, 1e-9);
  }
}

TEST(SurfaceEmbedding, KineticIsAFullTurnIsometry) {
  const Planar2R arm;  // unit links and masses: m11 = 3 + 2 cos θ2, det = 1 + sin² θ2
  const SurfaceEmbedding s = Build(arm.Sampler());
  EXPECT_TRUE(s.full_turn());
  EXPECT_EQ(s.k(), 1.0);
  EXPECT_NEAR(s.max_slope(), 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(s.singular_points().empty());
  ASSERT_EQ(s.sheets().size(), 1u);
  ExpectIsometry(s, arm);
  // Closed forms: r = √(3 + 2 cos θ2), h(θ2) = θ2/2 − atan(tan(θ2/2)/√5)/√5 + const, and
  // z' = √(σ'² − r'²) = 1/√(3 + 2 cos θ2) > 0 (z increases).
  auto h_exact = [](double q2) {
    return q2 / 2 - std::atan(std::tan(q2 / 2) / std::sqrt(5.0)) / std::sqrt(5.0);
  };
  MeridianPoint origin, m, prev;
  ASSERT_TRUE(s.Meridian(0.0, &origin));
  ASSERT_TRUE(s.Meridian(-3.0, &prev));
  for (double q2 = -2.9; q2 < 3.0; q2 += 0.1) {
    ASSERT_TRUE(s.Meridian(q2, &m));
    EXPECT_NEAR(m.r, std::sqrt(3 + 2 * std::cos(q2)), 1e-13);
    EXPECT_NEAR(m.h - origin.h, h_exact(q2), 1e-12);
    EXPECT_GT(m.z, prev.z);
    prev = m;
  }
}

TEST(SurfaceEmbedding, CombinedMetricWithOtherLinksIsAnIsometry) {
  Planar2R arm;
  arm.l1 = 1.0;
  arm.l2 = 0.5;
  arm.m1 = 2.0;
  arm.m2 = 1.0;
  arm.c = 0.7;
  arm.d = 1.3;
  const SurfaceEmbedding s = Build(arm.Sampler());
  EXPECT_TRUE(s.full_turn());
  ExpectIsometry(s, arm);
}

TEST(SurfaceEmbedding, BoundedThetaTwoUsesChebyshev) {
  Planar2R arm;
  arm.c = 1.0;
  const SurfaceEmbedding s = Build(arm.Sampler(), {false, -2.5, 2.0});
  ASSERT_EQ(s.sheets().size(), 1u);
  EXPECT_DOUBLE_EQ(s.sheets()[0].lo, -2.5);
  EXPECT_DOUBLE_EQ(s.sheets()[0].hi, 2.0);
  ExpectIsometry(s, arm);
  MeridianPoint m;
  EXPECT_FALSE(s.Meridian(2.2, &m));  // outside the joint's range
}

TEST(SurfaceEmbedding, ArcLengthIsTheFlatWorkspaceDisc) {
  Planar2R arm;
  arm.c = 1.0;
  arm.d = 0.0;
  arm.l2 = 0.6;
  const SurfaceEmbedding s = Build(arm.Sampler());
  // |dr/dσ| = 1: z is constant; g is singular at θ2 = 0 (det = 0) and θ2 = π (only when l1 = l2
  // does g11 vanish too; here det = l1² l2² sin² θ2 vanishes at both).
  EXPECT_TRUE(s.full_turn());
  EXPECT_NEAR(s.max_slope(), 1.0, 1e-9);
  ASSERT_EQ(s.singular_points().size(), 2u);
  EXPECT_NEAR(std::abs(s.singular_points()[0]), kPi, 1e-6);
  EXPECT_NEAR(s.singular_points()[1], 0.0, 1e-6);
  ASSERT_EQ(s.sheets().size(), 2u);
  MeridianPoint m;
  EXPECT_FALSE(s.Meridian(0.004, &m));  // in a clipped band
  Point3 first;
  ASSERT_TRUE(s.X(0.0, 1.0, &first));
  std::vector<double> angle_offset(2, NAN);
  for (const auto& [q1, q2] : RandomPoints(s, 200, 11)) {
    ASSERT_TRUE(s.Meridian(q2, &m));
    const Point3 x = s.Point(q1, m);
    EXPECT_NEAR(x[2], first[2], 1e-12);
    // r is the tip's distance from the base, φ its polar angle up to a constant per sheet.
    const double ex = arm.l1 * std::cos(q1) + arm.l2 * std::cos(q1 + q2);
    const double ey = arm.l1 * std::sin(q1) + arm.l2 * std::sin(q1 + q2);
    EXPECT_NEAR(std::hypot(x[0], x[1]), std::hypot(ex, ey), 1e-12);
    const double offset = std::remainder(std::atan2(x[1], x[0]) - std::atan2(ey, ex), 2 * kPi);
    double& ref = angle_offset[static_cast<size_t>(m.sheet)];
    if (std::isnan(ref)) ref = offset;
    EXPECT_NEAR(std::remainder(offset - ref, 2 * kPi), 0.0, 1e-10);
  }
  // The unit 2R: also g11 → 0 at π.
  Planar2R unit;
  unit.c = 1.0;
  unit.d = 0.0;
  const SurfaceEmbedding u = Build(unit.Sampler());
  EXPECT_EQ(u.sheets().size(), 2u);
  ASSERT_TRUE(u.Meridian(0.5, &m));
  EXPECT_NEAR(m.r, 2 * std::cos(0.25), 1e-12);
}

// A metric no arm has (g22 small against the change of g11): |d√g11/dσ| = |sin θ2|/√0.1 > 1,
// so only a partial angle 2π/k of θ1 fits one turn.
TEST(SurfaceEmbedding, SteepMeridianNeedsAPartialAngle) {
  const MetricSampler steep = [](double q2, MetricAt* out, std::string*) {
    const double a = 2 + std::cos(q2);
    *out = {a * a, 0.0, 0.1, -2 * a * std::sin(q2), 0.0, 0.0};
    return true;
  };
  const SurfaceEmbedding s = Build(steep);
  EXPECT_FALSE(s.full_turn());
  EXPECT_NEAR(s.max_slope(), 1.0 / std::sqrt(0.1), 1e-9);
  EXPECT_NEAR(s.k(), SurfaceEmbedding::kSlopeMargin / std::sqrt(0.1), 1e-9);
  EXPECT_NEAR(s.theta1_span(), 2 * kPi / s.k(), 1e-15);
  for (const auto& [q1, q2] : RandomPoints(s, 40, 3)) {
    const std::array<double, 3> efg = FundamentalForm(s, q1, q2);
    MetricAt g;
    std::string e;
    steep(q2, &g, &e);
    EXPECT_NEAR(efg[0], g.g11, 1e-9);
    EXPECT_NEAR(efg[1], 0.0, 1e-9);
    EXPECT_NEAR(efg[2], 0.1, 1e-9);
  }
  SurfaceSvgStats stats;
  const std::string svg = RenderSurfaceSvg(s, {"steep", {}, {}, false, 0, 0}, &stats);
  EXPECT_NE(svg.find("data-note=\"partial-angle\""), std::string::npos);
  EXPECT_NE(svg.find("data-full-turn=\"false\""), std::string::npos);
  EXPECT_NEAR(stats.theta1_hi - stats.theta1_lo, s.theta1_span(), 1e-12);
  EXPECT_EQ(stats.theta1_lines, 13);  // both edges of the partial sheet
}

// |d√g11/dσ| = |sin θ2| touches 1 at ±π/2 with k = 1: z' = |cos θ2| has kinks there. The
// adaptive panels stop splitting within their budget and the embedding stays an isometry.
TEST(SurfaceEmbedding, KinkedMeridianStaysWithinThePanelBudget) {
  const MetricSampler touching = [](double q2, MetricAt* out, std::string*) {
    const double a = 2 + std::cos(q2);
    *out = {a * a, 0.0, 1.0, -2 * a * std::sin(q2), 0.0, 0.0};
    return true;
  };
  const SurfaceEmbedding s = Build(touching);
  EXPECT_TRUE(s.full_turn());
  EXPECT_NEAR(s.max_slope(), 1.0, 1e-9);
  for (const auto& [q1, q2] : RandomPoints(s, 40, 5)) {
    const std::array<double, 3> efg = FundamentalForm(s, q1, q2);
    const double a = 2 + std::cos(q2);
    EXPECT_NEAR(efg[0], a * a, 1e-9);
    EXPECT_NEAR(efg[1], 0.0, 1e-9);
    // Next to a kink the difference stencil itself straddles it: looser there.
    const double tol = std::abs(std::abs(q2) - kPi / 2) < 0.03 ? 1e-4 : 1e-9;
    EXPECT_NEAR(efg[2], 1.0, tol) << q2;
  }
  // The meridian is the circle of radius 1 around (2, 0): z = sin θ2 up to a constant.
  MeridianPoint m0, m;
  ASSERT_TRUE(s.Meridian(0.0, &m0));
  for (double q2 : {-1.2, 0.4, 1.5}) {
    ASSERT_TRUE(s.Meridian(q2, &m));
    EXPECT_NEAR(m.z - m0.z, std::sin(q2), 1e-9);
  }
}

TEST(SurfaceEmbedding, BadMetricsAreRefused) {
  SurfaceEmbedding s;
  std::string error;
  const MetricSampler failing = [](double, MetricAt*, std::string* e) {
    *e = "no server";
    return false;
  };
  EXPECT_FALSE(SurfaceEmbedding::Build(failing, {}, &s, &error));
  EXPECT_EQ(error, "no server");
  const MetricSampler wrong_derivative = [](double q2, MetricAt* out, std::string*) {
    *out = {3 + 2 * std::cos(q2), 1, 1, 0.0, 0, 0};  // ∂g11 should be -2 sin θ2
    return true;
  };
  EXPECT_FALSE(SurfaceEmbedding::Build(wrong_derivative, {}, &s, &error));
  EXPECT_NE(error.find("disagrees"), std::string::npos) << error;
  const MetricSampler nan = [](double, MetricAt* out, std::string*) {
    *out = {NAN, 0, 1, 0, 0, 0};
    return true;
  };
  EXPECT_FALSE(SurfaceEmbedding::Build(nan, {}, &s, &error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  EXPECT_FALSE(SurfaceEmbedding::Build(Planar2R{}.Sampler(), {false, 1.0, 1.0}, &s, &error));
}

// Every number in points="..." and in cx/cy/x/y attributes.
std::vector<double> SvgCoordinates(const std::string& svg) {
  std::vector<double> out;
  const std::regex attr(R"re((?:points|cx|cy|x|y)="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), attr); it != std::sregex_iterator();
       ++it) {
    std::string text = (*it)[1];
    for (char& ch : text) {
      if (ch == ',') ch = ' ';
    }
    std::istringstream in(text);
    double v;
    while (in >> v) out.push_back(v);
  }
  return out;
}

TEST(SurfaceEmbedding, DrawnGeodesicLiesOnTheSurface) {
  const Planar2R arm;
  const SurfaceEmbedding s = Build(arm.Sampler());
  // A curve that crosses the periodic seam at θ2 = π.
  std::vector<double> q1, q2;
  for (int i = 0; i <= 100; ++i) {
    q1.push_back(0.3 + 2.0 * i / 100);
    q2.push_back(2.0 + 2.5 * i / 100);
  }
  const SurfaceCurve curve = MapCurve(s, q1, q2);
  EXPECT_EQ(curve.points(), 101);
  EXPECT_EQ(curve.runs.size(), 2u);
  EXPECT_EQ(curve.dropped, 0);
  // Each 3-D point satisfies the surface of revolution's equation ρ = r(z): the meridian is
  // inverted by bisection on z (monotone here), and r there is the closed form √(3 + 2 cos θ2).
  int i = 0;
  for (const auto& run : curve.runs) {
    for (const Point3& p : run) {
      double lo = s.sheets()[0].lo, hi = s.sheets()[0].hi - 1e-12;
      for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        MeridianPoint m;
        ASSERT_TRUE(s.Meridian(mid, &m));
        (m.z < p[2] ? lo : hi) = mid;
      }
      const double theta = 0.5 * (lo + hi);
      EXPECT_NEAR(std::hypot(p[0], p[1]), std::sqrt(3 + 2 * std::cos(theta)), 1e-9);
      EXPECT_NEAR(std::remainder(theta - q2[static_cast<size_t>(i)], 2 * kPi), 0.0, 1e-9);
      ++i;
    }
  }
  SurfaceFigure figure{"geodesic", q1, q2, false, 0, 0};
  SurfaceSvgStats stats;
  const std::string svg = RenderSurfaceSvg(s, figure, &stats);
  EXPECT_EQ(stats.curve_points, 101);
  ASSERT_EQ(stats.curve_screen.size(), 101u);
  // The SVG contains every projected point in its geodesic polylines.
  std::string curve_points;
  const std::regex polyline(R"re(<polyline data-curve="geodesic"[^>]*points="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polyline);
       it != std::sregex_iterator(); ++it) {
    curve_points += std::string((*it)[1]);
  }
  for (const auto& xy : stats.curve_screen) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.2f,%.2f ", xy[0], xy[1]);
    EXPECT_NE(curve_points.find(buf), std::string::npos) << buf;
  }
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  for (double v : SvgCoordinates(svg)) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, std::max(stats.width, stats.height));
  }
}

// ---- the server-fed path: EvaluateMetric on an in-process server ----

v1::Robot Planar(const Planar2R& arm) {
  v1::Robot robot;
  robot.mutable_planar()->add_link_lengths(arm.l1);
  robot.mutable_planar()->add_link_lengths(arm.l2);
  robot.mutable_planar()->add_tip_masses(arm.m1);
  robot.mutable_planar()->add_tip_masses(arm.m2);
  return robot;
}

TEST(ServerSurface, MatchesTheClosedForms) {
  server::testing::TestServer server;
  ASSERT_TRUE(server.stub);
  const ContextPreparer prepare = [](grpc::ClientContext* context) {
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  };
  Planar2R kinetic;
  Planar2R combined;
  combined.l2 = 0.5;
  combined.m1 = 2.0;
  combined.c = 0.7;
  combined.d = 1.3;
  for (const Planar2R& arm : {kinetic, combined}) {
    v1::Metric metric;
    if (arm.c == 0) {
      metric.set_kind(v1::METRIC_KIND_KINETIC);
    } else {
      metric.set_kind(v1::METRIC_KIND_COMBINED);
      metric.set_c(arm.c);
      metric.set_d(arm.d);
    }
    SurfaceEmbedding s;
    ServerSurfaceInfo info;
    std::string error;
    ASSERT_TRUE(BuildServerSurface(*server.stub, prepare, Planar(arm), metric, &s, &info, &error))
        << error;
    EXPECT_TRUE(s.periodic());
    EXPECT_LT(info.isometry_error, 1e-10);
    EXPECT_EQ(info.isometry_points, 8);
    ExpectIsometry(s, arm);
  }
  // Not a 2-joint arm.
  v1::Robot three;
  three.set_builtin_name("planar3r");
  v1::Metric kinetic_metric;
  kinetic_metric.set_kind(v1::METRIC_KIND_KINETIC);
  SurfaceEmbedding s;
  ServerSurfaceInfo info;
  std::string error;
  EXPECT_FALSE(BuildServerSurface(*server.stub, prepare, three, kinetic_metric, &s, &info, &error));
  EXPECT_NE(error.find("2-joint"), std::string::npos) << error;
  // Bounded joints: the θ2 range is the joint's.
  v1::Robot bounded = Planar(kinetic);
  for (double v : {-3.0, -2.0}) bounded.mutable_planar()->mutable_limits()->add_lower(v);
  for (double v : {3.0, 2.5}) bounded.mutable_planar()->mutable_limits()->add_upper(v);
  ASSERT_TRUE(BuildServerSurface(*server.stub, prepare, bounded, kinetic_metric, &s, &info, &error))
      << error;
  EXPECT_FALSE(s.periodic());
  ASSERT_EQ(s.sheets().size(), 1u);
  EXPECT_DOUBLE_EQ(s.sheets()[0].lo, -2.0);
  EXPECT_DOUBLE_EQ(s.sheets()[0].hi, 2.5);
  ExpectIsometry(s, kinetic);
}

// A service whose metric depends on θ1 by `tilt` (no real arm's does), or (steep) has
// |d√g11/dσ| > 1 (no real arm's has either): the 2R's kinetic metric otherwise.
class TiltedMetricService final : public v1::GeodesicService::Service {
 public:
  explicit TiltedMetricService(double tilt, bool steep = false) : tilt_(tilt), steep_(steep) {}
  grpc::Status EvaluateMetric(grpc::ServerContext*, const v1::EvaluateMetricRequest* request,
                              v1::EvaluateMetricResponse* response) override {
    const double q1 = request->q(0), q2 = request->q(1);
    MetricAt m = Planar2R{}.At(q2);
    if (steep_) {
      const double a = 2 + std::cos(q2);
      m = {a * a, 0.0, 0.1, -2 * a * std::sin(q2), 0.0, 0.0};
    }
    m.g22 += tilt_ * std::sin(q1);
    auto fill = [](v1::Matrix* out, double a, double b, double c) {
      out->set_rows(2);
      out->set_cols(2);
      for (double v : {a, b, b, c}) out->add_data(v);
    };
    fill(response->mutable_g(), m.g11, m.g12, m.g22);
    fill(response->add_dg(), 0.0, 0.0, tilt_ * std::cos(q1));
    fill(response->add_dg(), m.d11, m.d12, m.d22);
    for (int i = 0; i < 2; ++i) {
      v1::Joint* joint = response->mutable_chain()->add_joints();
      joint->set_type(v1::JOINT_TYPE_CONTINUOUS);
      joint->set_lower(-std::numeric_limits<double>::infinity());
      joint->set_upper(std::numeric_limits<double>::infinity());
    }
    return grpc::Status::OK;
  }

 private:
  double tilt_;
  bool steep_;
};

// The fake on a loopback port with a stub to it.
struct FakeServer {
  TiltedMetricService service;
  std::unique_ptr<grpc::Server> server;
  std::unique_ptr<v1::GeodesicService::Stub> stub;
  FakeServer(double tilt, bool steep) : service(tilt, steep) {
    int port = 0;
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(&service);
    server = builder.BuildAndStart();
    stub = v1::GeodesicService::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(port),
                                                            grpc::InsecureChannelCredentials()));
  }
  ~FakeServer() {
    if (server) server->Shutdown();
  }
};

void Prepare(grpc::ClientContext* context) {
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
}

TEST(ServerSurface, RefusesAMetricThatDependsOnThetaOne) {
  for (double tilt : {0.0, 1e-3}) {
    FakeServer fake(tilt, false);
    ASSERT_TRUE(fake.server);
    SurfaceEmbedding s;
    ServerSurfaceInfo info;
    std::string error;
    const bool built =
        BuildServerSurface(*fake.stub, Prepare, v1::Robot(), v1::Metric(), &s, &info, &error);
    if (tilt == 0.0) {
      EXPECT_TRUE(built) << error;  // the fake itself is a valid metric of θ2
      ExpectIsometry(s, Planar2R{});
    } else {
      EXPECT_FALSE(built);
      EXPECT_NE(error.find("the metric depends on θ1"), std::string::npos) << error;
    }
  }
}

// The CLI's path says "Partial angle" on stdout (table format) or stderr, and in the figure.
TEST(ServerSurface, PartialAngleIsAnnounced) {
  FakeServer fake(0.0, true);
  ASSERT_TRUE(fake.server);
  const std::string path = ::testing::TempDir() + "/steep_surface.svg";
  for (bool summary : {true, false}) {
    std::ostringstream out, err;
    SurfaceFigure figure;
    figure.title = "steep";
    EXPECT_EQ(WriteSurfaceFigure(*fake.stub, Prepare, v1::Robot(), v1::Metric(), figure, path,
                                 summary, out, err),
              0)
        << err.str();
    const std::string& where = summary ? out.str() : err.str();
    EXPECT_NE(where.find("note: Partial angle: |d√g11/dσ| reaches 3.162 > 1"), std::string::npos)
        << where;
    if (summary) {
      EXPECT_NE(out.str().find("partial angle, 1 sheet(s)"), std::string::npos);
      EXPECT_NE(out.str().find("isometry check"), std::string::npos);
    }
    std::ifstream in(path);
    std::string svg, line;
    while (std::getline(in, line)) svg += line + '\n';
    EXPECT_NE(svg.find("data-note=\"partial-angle\""), std::string::npos);
  }
}

}  // namespace
}  // namespace geodesic::cli
