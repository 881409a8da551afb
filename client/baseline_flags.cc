#include "baseline_flags.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace geodesic::cli {

namespace v1 = geodesic::v1;

v1::BaselineKind BaselineFlag::ToProto() const {
  if (kind == "joint") return v1::BASELINE_KIND_JOINT;
  if (kind == "pinv") return v1::BASELINE_KIND_PINV;
  if (kind == "all") return v1::BASELINE_KIND_ALL;
  return v1::BASELINE_KIND_UNSPECIFIED;
}

void AddBaselineFlag(CLI::App* app, BaselineFlag* flag) {
  app->add_option("--baseline", flag->kind,
                  "Baselines to compare against: joint (joint interpolation, paper Fig. 3b; the "
                  "default), pinv (the end effector on the straight line at constant speed with "
                  "the kinetic-energy-minimizing pseudo-inverse rates, the Lagrange method of "
                  "Fig. 9b) or all")
      ->check(CLI::IsMember({"joint", "pinv", "all"}));
}

void AppendBaselineComparison(const v1::Baseline* joint, const v1::PinvBaseline* pinv,
                              double geodesic_length, SummaryLines* lines) {
  std::vector<std::pair<double, std::string>> ranked = {{geodesic_length, "geodesic"}};
  if (joint) ranked.emplace_back(joint->length(), "joint interpolation");
  if (pinv) {
    const bool completed = pinv->outcome() == v1::PINV_BASELINE_OUTCOME_COMPLETED;
    if (completed) {
      lines->push_back({"pinv baseline length",
                        FormatNumber(pinv->length(), 12) + " (end effector on the line, " +
                            "least kinetic energy; max line error " +
                            FormatNumber(pinv->max_line_error(), 3) + " m)"});
      lines->push_back({"pinv baseline energy",
                        FormatNumber(pinv->energy(), 12) + " (½ ∫ q'ᵀ g q' ds, s in [0, 1])"});
      lines->push_back({"pinv end from q1", FormatNumber(pinv->end_distance(), 6) +
                                                " rad (‖q_pinv(1) − q1‖, joint space)"});
      ranked.emplace_back(pinv->length(), "pinv");
    } else {
      lines->push_back({"pinv baseline", "not available: " +
                                             v1::PinvBaselineOutcome_Name(pinv->outcome())
                                                 .substr(22) +  // strip "PINV_BASELINE_OUTCOME_"
                                             ": " +
                                             pinv->message()});
    }
  }
  std::erase_if(ranked, [](const auto& r) { return !std::isfinite(r.first); });
  if (ranked.size() < 2) return;
  std::stable_sort(ranked.begin(), ranked.end());
  std::string order;
  for (const auto& [length, name] : ranked) {
    order += (order.empty() ? "" : " < ") + name + " " + FormatNumber(length, 8);
  }
  lines->push_back({"shortest under the metric", ranked.front().second + " (" + order + ")"});
}

void SetBaselinePaths(const BaselineFlag& flag, const v1::Baseline& joint,
                      const v1::PinvBaseline& pinv, Trajectory* trajectory) {
  if (flag.joint()) {
    for (const v1::Point3& p : joint.ee_path())
      trajectory->baseline_ee.push_back({p.x(), p.y(), p.z()});
  }
  // A pinv baseline stopped at its start (a singular start) has one point: nothing to draw.
  if (flag.pinv() && pinv.ee_path_size() >= 2) {
    for (const v1::Point3& p : pinv.ee_path()) trajectory->pinv_ee.push_back({p.x(), p.y(), p.z()});
  }
}

}  // namespace geodesic::cli
