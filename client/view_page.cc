#include "view_page.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string_view>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "svg_util.h"
#include "view_assets.h"

namespace geodesic::cli {

namespace v1 = geodesic::v1;

std::string_view view_assets::Find(std::string_view name) {
  for (int i = 0; i < kEmbeddedFileCount; ++i) {
    if (name == kEmbeddedFiles[i].name) return kEmbeddedFiles[i].text();
  }
  return {};
}

namespace {

// The template's markers, each filled once, in this order (as geodesic_client/view.py does).
constexpr std::array<std::string_view, 3> kMarkers = {
    "@@GEODESIC_VIEW_DATA@@", "@@GEODESIC_VIEW_THREE@@", "@@GEODESIC_VIEW_SCRIPT@@"};

// Shortest decimal that reads back as the same double; null when not finite (JSON has no NaN).
void Number(double v, std::string* out) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  if (v == 0.0 && std::signbit(v)) {
    *out += "-0.0";  // read back as a double with its sign (a bare -0 may read as the integer 0)
    return;
  }
  std::array<char, 32> buffer{};
  const std::to_chars_result r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  out->append(buffer.data(), r.ptr);
}

void String(std::string_view s, std::string* out) {
  *out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      *out += '\\';
      *out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      std::array<char, 8> escaped{};
      std::snprintf(escaped.data(), escaped.size(), "\\u%04x", static_cast<unsigned>(c));
      *out += escaped.data();
    } else {
      *out += c;
    }
  }
  *out += '"';
}

// "[a,b,...]" with each(i, out) writing element i.
template <class Each>
void Array(size_t n, std::string* out, const Each& each) {
  *out += '[';
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) *out += ',';
    each(i, out);
  }
  *out += ']';
}

template <size_t N>
void Numbers(const std::array<double, N>& values, std::string* out) {
  Array(N, out, [&](size_t i, std::string* o) { Number(values[i], o); });
}

// A row of `width` numbers: `values`, padded with null when it is shorter (e.g. no qdd).
void Row(const std::vector<double>& values, size_t width, std::string* out) {
  Array(std::max(width, values.size()), out,
        [&](size_t i, std::string* o) { Number(i < values.size() ? values[i] : std::nan(""), o); });
}

void Key(std::string_view key, std::string* out) {
  if (out->back() != '{') *out += ',';
  String(key, out);
  *out += ':';
}

template <class M>
void Message(const std::optional<M>& message, std::string* out) {
  if (!message) {
    *out += "null";
    return;
  }
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = false;
  options.preserve_proto_field_names = true;
  std::string text;
  if (!google::protobuf::util::MessageToJsonString(*message, &text, options).ok()) {
    text = "null";  // only for invalid UTF-8 in a string; the page then goes without it
  }
  *out += text;
}

std::string MetricKind(v1::MetricKind kind) {
  switch (kind) {
    case v1::METRIC_KIND_ARC_LENGTH:
      return "arc-length";
    case v1::METRIC_KIND_KINETIC:
      return "kinetic";
    case v1::METRIC_KIND_COMBINED:
      return "combined";
    case v1::METRIC_KIND_POSE:
      return "pose";
    default:
      return "";
  }
}

void WriteAnswer(const ViewAnswer& a, std::string* out) {
  *out += '{';
  Key("kind", out);
  String(a.kind, out);
  Key("robot", out);
  String(a.robot, out);
  Key("metric", out);
  *out += '{';
  Key("kind", out);
  String(MetricKind(a.metric.kind()), out);
  Key("c", out);
  Number(a.metric.c(), out);
  Key("d", out);
  Number(a.metric.d(), out);
  Key("rho", out);
  Number(a.metric.rho(), out);
  *out += '}';
  Key("outcome", out);
  String(a.outcome, out);
  Key("length", out);
  Number(a.length, out);
  Key("duration", out);
  Number(a.duration, out);
  *out += '}';
}

void WriteSamples(const Trajectory& tr, std::string* out) {
  const std::vector<TrajectoryPoint>& p = tr.points;
  const size_t n = p.size();
  const size_t dof = static_cast<size_t>(std::max(tr.dof, 0));
  *out += '{';
  Key("t", out);
  Array(n, out, [&](size_t k, std::string* o) { Number(p[k].t, o); });
  Key("q", out);
  Array(n, out, [&](size_t k, std::string* o) { Row(p[k].q, dof, o); });
  Key("qd", out);
  Array(n, out, [&](size_t k, std::string* o) { Row(p[k].qd, dof, o); });
  Key("qdd", out);
  Array(n, out, [&](size_t k, std::string* o) { Row(p[k].qdd, dof, o); });
  Key("ee", out);
  Array(n, out, [&](size_t k, std::string* o) { Numbers(p[k].ee, o); });
  Key("speed", out);
  Array(n, out, [&](size_t k, std::string* o) { Number(p[k].speed, o); });
  Key("chain", out);
  Array(n, out, [&](size_t k, std::string* o) {
    Array(p[k].chain.size(), o, [&](size_t i, std::string* oo) { Numbers(p[k].chain[i], oo); });
  });
  Key("body_poses", out);
  Array(n, out, [&](size_t k, std::string* o) {
    Array(p[k].body_poses.size(), o,
          [&](size_t i, std::string* oo) { Numbers(p[k].body_poses[i], oo); });
  });
  *out += '}';
}

}  // namespace

ViewAnswer ShootViewAnswer(const v1::ShootSummary& summary, const v1::Metric& metric,
                           const Trajectory& trajectory) {
  ViewAnswer a;
  a.kind = "shoot";
  a.robot = summary.chain().robot();
  a.metric = metric;
  a.outcome =
      v1::ShootOutcome_Name(summary.outcome()).substr(std::string_view("SHOOT_OUTCOME_").size());
  const bool retimed = !summary.time_law().law().empty();
  a.duration = retimed ? summary.time_law().duration() : summary.t_reached();
  // A geodesic in its own time keeps its metric speed: length = speed × time (as the summary).
  if (!retimed && !trajectory.points.empty()) {
    a.length = trajectory.points.front().speed * summary.t_reached();
  }
  return a;
}

ViewAnswer SolveViewAnswer(const v1::TwoPointSummary& summary, const v1::Metric& metric) {
  ViewAnswer a;
  a.kind = "solve";
  a.robot = summary.chain().robot();
  a.metric = metric;
  a.outcome = v1::TwoPointOutcome_Name(summary.outcome())
                  .substr(std::string_view("TWO_POINT_OUTCOME_").size());
  a.length = summary.length();
  a.duration = summary.duration();
  return a;
}

std::string ViewPageJson(const Trajectory& trajectory, const ViewAnswer& answer) {
  std::string out = "{";
  Key("schema", &out);
  String("geodesic.view/1", &out);
  Key("answer", &out);
  WriteAnswer(answer, &out);
  Key("joints", &out);
  Array(static_cast<size_t>(std::max(trajectory.dof, 0)), &out, [&](size_t j, std::string* o) {
    *o += '{';
    Key("name", o);
    String(trajectory.JointName(static_cast<int>(j)), o);
    Key("unit", o);
    String(trajectory.JointUnit(static_cast<int>(j)), o);
    *o += '}';
  });
  Key("spatial", &out);
  out += trajectory.spatial ? "true" : "false";
  Key("samples", &out);
  WriteSamples(trajectory, &out);
  Key("baseline_ee", &out);
  Array(trajectory.baseline_ee.size(), &out,
        [&](size_t i, std::string* o) { Numbers(trajectory.baseline_ee[i], o); });
  Key("scene", &out);
  Message(answer.scene, &out);
  Key("geometry", &out);
  Message(answer.geometry, &out);
  Key("clearance", &out);
  Message(answer.clearance, &out);
  out += '}';
  // '<' only occurs inside JSON strings, where \u003c reads the same: no "</script>" inside.
  std::string escaped;
  escaped.reserve(out.size());
  for (const char c : out) {
    if (c == '<') {
      escaped += "\\u003c";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

std::string RenderViewPage(const Trajectory& trajectory, const ViewAnswer& answer) {
  const std::array<std::string, 3> parts = {ViewPageJson(trajectory, answer),
                                            std::string(view_assets::Find("three")),
                                            std::string(view_assets::Find("viewer"))};
  std::string_view rest = view_assets::Find("page");
  std::string page;
  page.reserve(rest.size() + parts[0].size() + parts[1].size() + parts[2].size());
  for (size_t i = 0; i < kMarkers.size(); ++i) {
    const size_t at = rest.find(kMarkers[i]);
    if (at == std::string_view::npos) return "";  // a damaged template (the unit test checks it)
    page += rest.substr(0, at);
    page += parts[i];
    rest.remove_prefix(at + kMarkers[i].size());
  }
  page += rest;
  return page;
}

bool WriteViewAndReport(const Trajectory& trajectory, const ViewAnswer& answer,
                        const std::string& path, bool report, std::ostream& out,
                        std::ostream& err) {
  if (!trajectory.has_chain()) {
    err << "error: cannot write the view " << path
        << ": the samples carry no chain points (the server did not send them)\n";
    return false;
  }
  const std::string page = RenderViewPage(trajectory, answer);
  std::string error = page.empty() ? "the embedded page template lacks its markers" : "";
  if (!error.empty() || !WriteTextFile(path, page, &error)) {
    err << "error: " << error << '\n';
    return false;
  }
  if (report) {
    out << "view written to " << path << " (" << trajectory.points.size() << " samples, "
        << (page.size() + 512) / 1024 << " KiB)\n";
  }
  return true;
}

}  // namespace geodesic::cli
