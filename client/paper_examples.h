#pragma once
// The paper's three examples (Zhang & Zhou, "robot geodesics", /work/shared/paper), reachable
// from the CLI with one flag (--example a|b|c) so that a newcomer reproduces them without typing
// numbers.

#include <string>
#include <string_view>
#include <vector>

namespace geodesic::cli {

struct PaperExample {
  std::string id;           ///< "a", "b", "c"
  std::string title;        ///< one line, for --help and the summary
  std::string robot;        ///< built-in robot name
  std::string metric;       ///< "arc-length", "kinetic" or "combined"
  double c = 1.0, d = 1.0;  ///< combined-metric weights (paper eq. 12–14)
  std::vector<double> q0;   ///< rad, the paper's initial configuration
  std::vector<double> qd0;  ///< rad/s, the paper's initial joint rates
  /// Time span of the shooting example, s. The paper does not state it; 1 s keeps case (a) well
  /// inside the workspace (its straight end-effector line reaches the boundary at t ≈ 1.33 s).
  double t_final = 1.0;
  /// Two-point version: q1 = q(solve_duration) of the paper's initial-value geodesic, solved
  /// with that duration, so the solve must recover qd0 (paper_examples.cc says where the digits
  /// come from).
  std::vector<double> q1;
  double solve_duration = 1.0;  ///< s
};

/// All three examples, in order a, b, c.
const std::vector<PaperExample>& PaperExamples();

/// The example with this id, or nullptr.
const PaperExample* FindPaperExample(std::string_view id);

/// "a: 2R arc-length ..., b: ..." for --help.
std::string PaperExamplesHelp();

}  // namespace geodesic::cli
