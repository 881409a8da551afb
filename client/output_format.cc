#include "output_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>

namespace geodesic::cli {
namespace {

// values[i], or NaN where the answer carried fewer entries.
double Entry(const std::vector<double>& values, int i) {
  return static_cast<size_t>(i) < values.size() ? values[static_cast<size_t>(i)]
                                                : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::string FormatNumber(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, value);
  return buf;
}

std::string FormatVector(const std::vector<double>& values, int digits) {
  std::string out = "(";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(values[i], digits);
  }
  return out + ")";
}

void WriteTrajectoryCsv(const Trajectory& trajectory, std::ostream& out) {
  const int n = trajectory.dof;
  out << "t";
  for (int i = 0; i < n; ++i) out << ",q." << trajectory.JointName(i);
  for (int i = 0; i < n; ++i) out << ",qd." << trajectory.JointName(i);
  for (int i = 0; i < n; ++i) out << ",qdd." << trajectory.JointName(i);
  out << ",x,y,z,speed\n";
  for (const TrajectoryPoint& p : trajectory.points) {
    out << FormatNumber(p.t, 17);
    for (int i = 0; i < n; ++i) out << ',' << FormatNumber(p.q[i], 17);
    for (int i = 0; i < n; ++i) out << ',' << FormatNumber(p.qd[i], 17);
    for (int i = 0; i < n; ++i) out << ',' << FormatNumber(Entry(p.qdd, i), 17);
    for (double x : p.ee) out << ',' << FormatNumber(x, 17);
    out << ',' << FormatNumber(p.speed, 17) << '\n';
  }
}

namespace {

// JSON has no NaN or infinity.
std::string JsonNumber(double x) { return std::isfinite(x) ? FormatNumber(x, 17) : "null"; }

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + '"';
}

void JsonArray(const std::vector<double>& values, int n, std::ostream& out) {
  out << '[';
  for (int i = 0; i < n; ++i) out << (i > 0 ? ", " : "") << JsonNumber(Entry(values, i));
  out << ']';
}

}  // namespace

void WriteJointTrajectoryJson(const Trajectory& trajectory, std::ostream& out) {
  const int n = trajectory.dof;
  out << "{\n  \"joint_names\": [";
  for (int i = 0; i < n; ++i) out << (i > 0 ? ", " : "") << JsonString(trajectory.JointName(i));
  out << "],\n  \"points\": [";
  bool first = true;
  for (const TrajectoryPoint& p : trajectory.points) {
    out << (first ? "\n" : ",\n") << "    {\"positions\": ";
    first = false;
    JsonArray(p.q, n, out);
    out << ", \"velocities\": ";
    JsonArray(p.qd, n, out);
    out << ", \"accelerations\": ";
    JsonArray(p.qdd, n, out);
    // builtin_interfaces/Duration: sec (int32) and nanosec (uint32, < 1e9).
    const double whole = std::floor(p.t);
    long long sec = static_cast<long long>(whole);
    long long nanosec = std::llround((p.t - whole) * 1e9);
    if (nanosec >= 1'000'000'000) {
      ++sec;
      nanosec -= 1'000'000'000;
    }
    out << ", \"time_from_start\": {\"sec\": " << sec << ", \"nanosec\": " << nanosec << "}}";
  }
  out << (first ? "]\n}\n" : "\n  ]\n}\n");
}

void WriteTrajectoryTable(const Trajectory& trajectory, int max_rows, std::ostream& out) {
  const int n = trajectory.dof;
  const size_t count = trajectory.points.size();
  if (count == 0) {
    out << "(no samples)\n";
    return;
  }
  std::vector<size_t> rows;
  if (max_rows <= 0 || count <= static_cast<size_t>(max_rows)) {
    for (size_t i = 0; i < count; ++i) rows.push_back(i);
  } else {
    const size_t m = static_cast<size_t>(std::max(max_rows, 2));
    for (size_t k = 0; k < m; ++k) rows.push_back(k * (count - 1) / (m - 1));
  }
  std::vector<std::string> header = {"t [s]"};
  for (int i = 0; i < n; ++i) {
    header.push_back("q." + trajectory.JointName(i) + " [" + trajectory.JointUnit(i) + "]");
  }
  for (int i = 0; i < n; ++i) {
    header.push_back("qd." + trajectory.JointName(i) + " [" + trajectory.JointUnit(i) + "/s]");
  }
  const bool ee = trajectory.has_end_effector();
  if (ee) {
    header.push_back("x [m]");
    header.push_back("y [m]");
    header.push_back("z [m]");
  }
  header.push_back("speed");
  int width = 13;
  for (const std::string& h : header) width = std::max(width, static_cast<int>(h.size()) + 2);
  const int kWidth = width;
  for (const std::string& h : header) out << std::setw(kWidth) << h;
  out << '\n';
  for (size_t r : rows) {
    const TrajectoryPoint& p = trajectory.points[r];
    out << std::setw(kWidth) << FormatNumber(p.t, 6);
    for (int i = 0; i < n; ++i) out << std::setw(kWidth) << FormatNumber(p.q[i], 7);
    for (int i = 0; i < n; ++i) out << std::setw(kWidth) << FormatNumber(p.qd[i], 7);
    if (ee) {
      for (double x : p.ee) out << std::setw(kWidth) << FormatNumber(x, 7);
    }
    out << std::setw(kWidth) << FormatNumber(p.speed, 8) << '\n';
  }
  if (rows.size() < count) {
    out << "(" << rows.size() << " of " << count
        << " samples shown; --rows 0 shows all, --format csv writes all)\n";
  }
}

void WriteSummary(const SummaryLines& lines, std::ostream& out) {
  size_t width = 0;
  for (const auto& [key, value] : lines) width = std::max(width, key.size());
  for (const auto& [key, value] : lines) {
    out << std::left << std::setw(static_cast<int>(width) + 1) << (key + ":") << ' ' << value
        << std::right << '\n';
  }
}

}  // namespace geodesic::cli
