#pragma once
// Human-readable tables and machine-readable CSV for trajectories and summaries.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "trajectory_data.h"

namespace geodesic::cli {

/// CSV with header "t,q.<joint>...,qd.<joint>...,qdd.<joint>...,x,y,z,speed" (joints by name in
/// the order of q; t s, q rad or m, qd rad/s or m/s, qdd rad/s² or m/s², x y z m, speed = metric
/// speed), one row per sample, every number with 17 significant digits so that a reader recovers
/// the doubles exactly.
void WriteTrajectoryCsv(const Trajectory& trajectory, std::ostream& out);

/// JSON shaped like ROS's trajectory_msgs/JointTrajectory: {"joint_names": [...], "points":
/// [{"positions", "velocities", "accelerations", "time_from_start": {"sec", "nanosec"}}, ...]},
/// one point per sample, numbers with 17 significant digits (a non-finite one, which no answer
/// carries, is written as null). time_from_start is t split into whole seconds and nanoseconds
/// rounded to the nearest one.
void WriteJointTrajectoryJson(const Trajectory& trajectory, std::ostream& out);

/// An aligned table of at most max_rows samples (evenly spaced, always first and last), with
/// units in the header. max_rows <= 0 prints every sample.
void WriteTrajectoryTable(const Trajectory& trajectory, int max_rows, std::ostream& out);

/// "key: value" lines with the keys padded to one width.
using SummaryLines = std::vector<std::pair<std::string, std::string>>;
void WriteSummary(const SummaryLines& lines, std::ostream& out);

/// Formats a double with `digits` significant digits ("%.*g"); NaN prints as "nan".
std::string FormatNumber(double value, int digits = 10);
/// "(0.5236, 2.094)" with `digits` significant digits.
std::string FormatVector(const std::vector<double>& values, int digits = 6);

}  // namespace geodesic::cli
