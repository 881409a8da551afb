#include "time_law_flags.h"

#include <iomanip>
#include <vector>

#include "vector_parse.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

const char* KindName(v1::ConstraintKind kind) {
  switch (kind) {
    case v1::CONSTRAINT_KIND_VELOCITY:
      return "velocity";
    case v1::CONSTRAINT_KIND_ACCELERATION:
      return "acceleration";
    case v1::CONSTRAINT_KIND_JERK:
      return "jerk";
    default:
      return "none";
  }
}

std::string Peak(double ratio, int joint, const Trajectory& trajectory) {
  if (joint < 0) return "n/a";
  return FormatNumber(ratio, 10) + " (" + trajectory.JointName(joint) + ")";
}

}  // namespace

CLI::Option* AddTimeOptimalFlags(CLI::App* app, TimeOptimalFlags* flags) {
  CLI::Option* on = app->add_flag(
      "--time-optimal", flags->enabled,
      "Time scaling: as fast as the joint limits allow, rest to rest unless --start-path-speed "
      "/ --end-path-speed (TOPP-RA reachability on a grid in the path parameter)");
  const std::string per_joint = ", one per joint, comma-separated";
  app->add_option("--max-velocity", flags->max_velocity,
                  "With --time-optimal: joint speed limits, rad/s (deg/s with --degrees)" +
                      per_joint + "; default: the robot's URDF limits");
  app->add_option("--max-acceleration", flags->max_acceleration,
                  "With --time-optimal: joint acceleration limits, rad/s² (deg/s² with "
                  "--degrees)" +
                      per_joint + "; default: the maker's figures where the robot has them");
  app->add_option("--max-jerk", flags->max_jerk,
                  "With --time-optimal: joint jerk limits, rad/s³ (deg/s³ with --degrees)" +
                      per_joint + "; default: none");
  app->add_option("--start-path-speed", flags->start_path_speed,
                  "With --time-optimal: ds/dt at the start, 1/s (s in [0, 1] along the path)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--end-path-speed", flags->end_path_speed,
                  "With --time-optimal: ds/dt at the end, 1/s")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--grid-intervals", flags->grid_intervals,
                  "With --time-optimal: intervals of the grid in s, 2..1e6 (default 1000)")
      ->check(CLI::Range(2, 1000000));
  return on;
}

bool BuildTimeOptimal(const TimeOptimalFlags& flags, const ModelOptions& model, const CLI::App& app,
                      std::optional<v1::TimeOptimal>* out, std::string* error) {
  static const char* const kDependent[] = {"--max-velocity",   "--max-acceleration",
                                           "--max-jerk",       "--start-path-speed",
                                           "--end-path-speed", "--grid-intervals"};
  if (!flags.enabled) {
    for (const char* flag : kDependent) {
      if (app.count(flag) > 0) {
        *error = std::string(flag) + " needs --time-optimal";
        return false;
      }
    }
    return true;
  }
  v1::TimeOptimal* to = &out->emplace();
  const auto limits = [&](const std::string& text, const char* flag,
                          google::protobuf::RepeatedField<double>* field) {
    if (text.empty()) return true;
    std::optional<std::vector<double>> v = ParseVector(text, flag, model.degrees, error);
    if (!v) return false;
    field->Add(v->begin(), v->end());
    return true;
  };
  if (!limits(flags.max_velocity, "--max-velocity", to->mutable_max_velocity()) ||
      !limits(flags.max_acceleration, "--max-acceleration", to->mutable_max_acceleration()) ||
      !limits(flags.max_jerk, "--max-jerk", to->mutable_max_jerk())) {
    return false;
  }
  to->set_start_path_speed(flags.start_path_speed);
  to->set_end_path_speed(flags.end_path_speed);
  to->set_grid_intervals(flags.grid_intervals);
  // A plot draws the phase plane.
  const CLI::Option* plot = app.get_option_no_throw("--plot");
  to->set_include_phase_plane(plot != nullptr && plot->count() > 0);
  return true;
}

bool TimeLawFailed(const v1::TimeLaw& law) {
  return law.outcome() != v1::TIME_LAW_OUTCOME_UNSPECIFIED &&
         law.outcome() != v1::TIME_LAW_OUTCOME_OK &&
         law.outcome() != v1::TIME_LAW_OUTCOME_JERK_LIMITED;
}

SummaryLines TimeLawLines(const v1::TimeLaw& law, const Trajectory& trajectory) {
  SummaryLines lines;
  if (law.law().empty()) return lines;
  std::string outcome = v1::TimeLawOutcome_Name(law.outcome());
  if (outcome.rfind("TIME_LAW_OUTCOME_", 0) == 0) outcome = outcome.substr(17);
  lines.push_back({"time law", law.law() + ", " + outcome});
  if (!law.message().empty()) lines.push_back({"time law message", law.message()});
  if (law.law() != "time_optimal") return lines;
  if (law.jerk_slowdown() > 0.0) {
    lines.push_back({"optimum", FormatNumber(law.optimal_duration(), 10) +
                                    " s within velocity and acceleration limits; jerk slowdown " +
                                    FormatNumber(law.jerk_slowdown(), 6) + "x"});
  }
  lines.push_back({"grid", std::to_string(law.grid_intervals()) + " intervals in s"});
  lines.push_back(
      {"peak |qd|/v", Peak(law.peak_velocity_ratio(), law.peak_velocity_joint(), trajectory)});
  lines.push_back({"peak |qdd|/a",
                   Peak(law.peak_acceleration_ratio(), law.peak_acceleration_joint(), trajectory)});
  if (law.max_jerk_size() > 0) {
    lines.push_back(
        {"peak |qddd|/j", Peak(law.peak_jerk_ratio(), law.peak_jerk_joint(), trajectory)});
  }
  return lines;
}

void WriteActiveConstraints(const v1::TimeLaw& law, const Trajectory& trajectory,
                            std::ostream& out) {
  if (law.active_size() == 0) return;
  out << "active limits (which limit binds where along the path):\n";
  out << std::setw(12) << "s from" << std::setw(12) << "s to" << std::setw(12) << "t from [s]"
      << std::setw(12) << "t to [s]"
      << "  limit\n";
  for (const v1::ActiveConstraint& a : law.active()) {
    out << std::setw(12) << FormatNumber(a.s0(), 5) << std::setw(12) << FormatNumber(a.s1(), 5)
        << std::setw(12) << FormatNumber(a.t0(), 5) << std::setw(12) << FormatNumber(a.t1(), 5)
        << "  " << KindName(a.kind());
    if (a.joint() >= 0) out << " of " << trajectory.JointName(a.joint());
    out << '\n';
  }
}

void SetTimeLawLimits(const v1::TimeLaw& law, Trajectory* trajectory) {
  trajectory->max_velocity.assign(law.max_velocity().begin(), law.max_velocity().end());
  trajectory->max_acceleration.assign(law.max_acceleration().begin(), law.max_acceleration().end());
  const v1::PhasePlane& phase = law.phase_plane();
  PhasePlaneData& to = trajectory->phase_plane;
  to.s.assign(phase.s().begin(), phase.s().end());
  to.sdot.assign(phase.sdot().begin(), phase.sdot().end());
  to.grid_s.assign(phase.grid_s().begin(), phase.grid_s().end());
  to.velocity_limit.assign(phase.velocity_limit().begin(), phase.velocity_limit().end());
  to.controllable_limit.assign(phase.controllable_limit().begin(),
                               phase.controllable_limit().end());
}

}  // namespace geodesic::cli
