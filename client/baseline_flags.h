#pragma once
// Baselines from the command line (shoot and solve): --baseline joint|pinv|all, and how the
// answer's baselines are shown (summary lines comparing lengths under the metric, the
// end-effector paths drawn in the figure).

#include <string>

#include <CLI/CLI.hpp>

#include "geodesic/v1/geodesic.pb.h"
#include "output_format.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// --baseline: "" (not given: each command's old behaviour), "joint", "pinv" or "all".
struct BaselineFlag {
  std::string kind;
  bool given() const { return !kind.empty(); }
  bool joint() const { return kind.empty() || kind == "joint" || kind == "all"; }
  bool pinv() const { return kind == "pinv" || kind == "all"; }
  geodesic::v1::BaselineKind ToProto() const;
};

/// Adds --baseline to shoot or solve.
void AddBaselineFlag(CLI::App* app, BaselineFlag* flag);

/// Summary lines of the pseudo-inverse baseline (length, energy, end distance from q1, or why it
/// stopped) and which path is shortest under the metric: the geodesic (length
/// `geodesic_length`), the joint interpolation (when `joint` is set) and the pinv baseline (when
/// completed). Non-finite lengths are left out of the ranking.
void AppendBaselineComparison(const geodesic::v1::Baseline* joint,
                              const geodesic::v1::PinvBaseline* pinv, double geodesic_length,
                              SummaryLines* lines);

/// Copies the baselines' end-effector paths the flag asks for into the figure's trajectory.
void SetBaselinePaths(const BaselineFlag& flag, const geodesic::v1::Baseline& joint,
                      const geodesic::v1::PinvBaseline& pinv, Trajectory* trajectory);

}  // namespace geodesic::cli
