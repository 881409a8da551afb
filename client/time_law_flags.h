#pragma once
// Time-optimal scaling from the command line (shoot and solve): --time-optimal with its limits,
// and how the answer's time law is shown (summary lines, the active-constraint table).

#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "geodesic/v1/geodesic.pb.h"
#include "output_format.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// --time-optimal, --max-velocity, --max-acceleration, --max-jerk, --start-path-speed,
/// --end-path-speed, --grid-intervals.
struct TimeOptimalFlags {
  bool enabled = false;
  std::string max_velocity, max_acceleration, max_jerk;  ///< per joint; empty: the robot's
  double start_path_speed = 0.0, end_path_speed = 0.0;   ///< ds/dt, 1/s
  int grid_intervals = 0;                                ///< 0: the server default
};

/// Adds the flags; returns the --time-optimal option (for `excludes` with other time laws).
CLI::Option* AddTimeOptimalFlags(CLI::App* app, TimeOptimalFlags* flags);

/// With --time-optimal: *out = the request's time_optimal from the flags (limits in deg/s etc.
/// with --degrees). Without it: *out stays empty, after checking that no flag that needs
/// --time-optimal was given. False with *error on a bad value (a usage error).
bool BuildTimeOptimal(const TimeOptimalFlags& flags, const ModelOptions& model, const CLI::App& app,
                      std::optional<geodesic::v1::TimeOptimal>* out, std::string* error);

/// Summary lines of a time law: the law and outcome; for time-optimal answers the optimum, the
/// jerk slowdown and the peak ratios to the limits.
SummaryLines TimeLawLines(const geodesic::v1::TimeLaw& law, const Trajectory& trajectory);

/// Time-optimal answers: "which limit binds where", one row per run of the path.
void WriteActiveConstraints(const geodesic::v1::TimeLaw& law, const Trajectory& trajectory,
                            std::ostream& out);

/// Copies the applied velocity and acceleration limits and the phase plane into the trajectory
/// (for the plots).
void SetTimeLawLimits(const geodesic::v1::TimeLaw& law, Trajectory* trajectory);

/// True when the time law produced no trajectory (an infeasible boundary speed etc.).
bool TimeLawFailed(const geodesic::v1::TimeLaw& law);

}  // namespace geodesic::cli
