#include "surface_figure.h"

#include <algorithm>
#include <cmath>
#include <ostream>

#include "output_format.h"
#include "rpc_error.h"
#include "svg_util.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

// One EvaluateMetric call at q.
bool Evaluate(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
              const v1::Robot& robot, const v1::Metric& metric, double q1, double q2,
              v1::EvaluateMetricResponse* response, ServerSurfaceInfo* info, std::string* error) {
  v1::EvaluateMetricRequest request;
  *request.mutable_robot() = robot;
  *request.mutable_metric() = metric;
  request.add_q(q1);
  request.add_q(q2);
  request.set_include_derivatives(true);
  grpc::ClientContext context;
  prepare(&context);
  info->status = stub.EvaluateMetric(&context, request, response);
  if (!info->status.ok()) {
    *error = "EvaluateMetric failed: " + info->status.error_message();
    return false;
  }
  if (response->g().rows() != 2 || response->g().cols() != 2 || response->g().data_size() != 4 ||
      response->dg_size() != 2) {
    *error = "the surface needs a 2-joint arm; this one has " +
             std::to_string(response->g().rows()) + " joints";
    return false;
  }
  return true;
}

MetricAt ToMetricAt(const v1::EvaluateMetricResponse& r) {
  const v1::Matrix& g = r.g();
  const v1::Matrix& d = r.dg(1);
  return {g.data(0), g.data(1), g.data(3), d.data(0), d.data(1), d.data(3)};
}

// g must not depend on θ1: the same g at several θ1, and ∂g/∂θ1 = 0.
bool CheckThetaOneIndependence(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                               const v1::Robot& robot, const v1::Metric& metric,
                               ServerSurfaceInfo* info, std::string* error) {
  for (double q2 : {0.3, 1.7, -2.2}) {
    v1::EvaluateMetricResponse reference;
    if (!Evaluate(stub, prepare, robot, metric, 0.0, q2, &reference, info, error)) return false;
    double scale = 0.0;
    for (double v : reference.g().data()) scale = std::max(scale, std::abs(v));
    for (double q1 : {0.0, 1.1, 2.5, -2.0}) {
      v1::EvaluateMetricResponse r;
      if (!Evaluate(stub, prepare, robot, metric, q1, q2, &r, info, error)) return false;
      double worst = 0.0;
      for (int i = 0; i < 4; ++i) {
        worst = std::max(
            {worst, std::abs(r.g().data(i) - reference.g().data(i)), std::abs(r.dg(0).data(i))});
      }
      if (worst > 1e-12 * std::max(scale, 1e-300)) {
        *error = "the metric depends on θ1 (g or ∂g/∂θ1 changes by " + FormatNumber(worst, 3) +
                 " at q = (" + FormatNumber(q1, 3) + ", " + FormatNumber(q2, 3) +
                 ")): the surface of revolution needs a metric of θ2 only";
        return false;
      }
    }
  }
  return true;
}

// The first fundamental form against the server's g at points between the sampling nodes.
bool CheckIsometry(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                   const v1::Robot& robot, const v1::Metric& metric,
                   const SurfaceEmbedding& surface, ServerSurfaceInfo* info, std::string* error) {
  constexpr int kPoints = 8;
  constexpr double kGolden = 0.6180339887498949;
  for (int i = 0; i < kPoints; ++i) {
    const Sheet& sheet = surface.sheets()[static_cast<size_t>(i) % surface.sheets().size()];
    const double margin = 0.1 * (sheet.hi - sheet.lo);
    const double u = std::fmod(0.31 + kGolden * (i + 1), 1.0);
    const double q2 = sheet.lo + margin + u * (sheet.hi - sheet.lo - 2 * margin);
    const double q1 = -2.0 + 0.7 * i;
    std::array<double, 3> efg;
    if (!FirstFundamentalForm(surface, q1, q2, &efg, 1e-3 * (sheet.hi - sheet.lo))) continue;
    v1::EvaluateMetricResponse r;
    if (!Evaluate(stub, prepare, robot, metric, q1, q2, &r, info, error)) return false;
    const MetricAt g = ToMetricAt(r);
    const double scale = std::max({std::abs(g.g11), std::abs(g.g12), std::abs(g.g22)});
    const double e =
        std::max({std::abs(efg[0] - g.g11), std::abs(efg[1] - g.g12), std::abs(efg[2] - g.g22)}) /
        scale;
    info->isometry_error = std::max(info->isometry_error, e);
    ++info->isometry_points;
  }
  return true;
}

}  // namespace

bool BuildServerSurface(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                        const v1::Robot& robot, const v1::Metric& metric, SurfaceEmbedding* surface,
                        ServerSurfaceInfo* info, std::string* error) {
  v1::EvaluateMetricResponse first;
  if (!Evaluate(stub, prepare, robot, metric, 0.0, 0.0, &first, info, error)) {
    // The server names the joint count when q has the wrong size: "q: expected 3 entries".
    const std::string& message = info->status.error_message();
    const size_t at = message.find("q: expected ");
    if (info->status.error_code() == grpc::StatusCode::INVALID_ARGUMENT && at == 0) {
      *error = "the surface needs a 2-joint arm; this one has " +
               message.substr(12, message.find(' ', 12) - 12) + " joints";
      info->status = grpc::Status::OK;
    }
    return false;
  }
  info->description = first.description();
  if (!CheckThetaOneIndependence(stub, prepare, robot, metric, info, error)) return false;
  Theta2Domain domain;
  if (first.chain().joints_size() == 2) {
    const v1::Joint& joint = first.chain().joints(1);
    domain.periodic = joint.type() == v1::JOINT_TYPE_CONTINUOUS;
    domain.lower = joint.lower();
    domain.upper = joint.upper();
    if (!domain.periodic && !(std::isfinite(domain.lower) && std::isfinite(domain.upper))) {
      *error = "joint 2 (" + joint.name() + ") is neither periodic nor bounded";
      return false;
    }
  }
  const MetricSampler sampler = [&](double q2, MetricAt* out, std::string* e) {
    v1::EvaluateMetricResponse r;
    if (!Evaluate(stub, prepare, robot, metric, 0.0, q2, &r, info, e)) return false;
    *out = ToMetricAt(r);
    return true;
  };
  if (!SurfaceEmbedding::Build(sampler, domain, surface, error)) return false;
  return CheckIsometry(stub, prepare, robot, metric, *surface, info, error);
}

int WriteSurfaceFigure(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                       const v1::Robot& robot, const v1::Metric& metric,
                       const SurfaceFigure& figure, const std::string& path, bool summary,
                       std::ostream& out, std::ostream& err) {
  SurfaceEmbedding surface;
  ServerSurfaceInfo info;
  std::string error;
  if (!BuildServerSurface(stub, prepare, robot, metric, &surface, &info, &error)) {
    if (!info.status.ok()) {
      PrintRpcError(info.status, "EvaluateMetric (surface)", err);
      return ExitCodeFor(info.status, true);
    }
    err << "error: --surface/--plot-surface: " << error << '\n';
    return kExitUsage;
  }
  SurfaceSvgStats stats;
  const std::string svg = RenderSurfaceSvg(surface, figure, &stats);
  if (!WriteTextFile(path, svg, &error)) {
    err << "error: " << error << '\n';
    return kExitOutputError;
  }
  if (!surface.full_turn()) {
    for (const auto& [tag, text] : SurfaceNotes(surface, stats.theta1_lo, stats.theta1_hi)) {
      if (tag == "partial-angle") (summary ? out : err) << "note: " << text << '\n';
    }
  }
  if (!summary) return kExitOk;
  out << "surface written to " << path << " (k " << FormatNumber(surface.k(), 6) << ", "
      << (surface.full_turn() ? "full turn" : "partial angle") << ", " << surface.sheets().size()
      << " sheet(s), " << stats.facets << " facets, " << stats.theta1_lines << " θ1 lines, "
      << stats.theta2_lines << " θ2 lines";
  if (!figure.curve_theta1.empty()) out << ", geodesic " << stats.curve_points << " samples";
  if (stats.curve_dropped > 0) out << " (" << stats.curve_dropped << " in clipped bands)";
  out << ")\n";
  out << "surface isometry check: max |I - g|/|g| = " << FormatNumber(info.isometry_error, 3)
      << " at " << info.isometry_points << " points (server g between the " << surface.evaluations()
      << " sampled θ2)\n";
  if (!surface.singular_points().empty()) {
    out << "surface: g singular at θ2 =";
    for (double s : surface.singular_points())
      out << ' ' << FormatNumber(std::abs(s) < 5e-5 ? 0.0 : s, 6);
    out << " (bands of ±" << SurfaceEmbedding::kBand << " rad clipped)\n";
  }
  return kExitOk;
}

}  // namespace geodesic::cli
