#include "paper_examples.h"

#include <numbers>

namespace geodesic::cli {

// q1 of each two-point example is the end point q(T) of the paper's initial-value geodesic,
// computed independently of this project by tests/client/paper_ivp_endpoints.py (SciPy DOP853,
// rtol 1e-13, its own metric code with complex-step derivatives), which the test suite re-runs
// and compares against these digits. For case (a) it also equals the closed form: the end
// effector moves on the straight line p(t) = (0, 1) + t (-3/2, -√3/2), and inverse kinematics
// of p(1) on the elbow branch of q0 gives the same q1 to 2e-15.
// T is 1 s for (a) and (b). For (c) it is 0.25 s: the paper's 3R geodesic is no longer the
// shortest path between its end points at T = 0.5 s or 1 s (the two-point solver finds paths
// about 1 % and 9 % shorter), and the example is meant to recover the paper's initial rates.
const std::vector<PaperExample>& PaperExamples() {
  constexpr double pi = std::numbers::pi;
  static const std::vector<PaperExample> examples = {
      {"a",
       "planar 2R, arc-length metric (paper Fig. 2, 3a)",
       "planar2r",
       "arc-length",
       1.0,
       1.0,
       {pi / 6, 2 * pi / 3},
       {1.0, 1.0},
       1.0,
       {2.3343037960001101, 1.4364176690331492}},
      {"b",
       "planar 2R, kinetic-energy metric (paper Fig. 4, 6)",
       "planar2r",
       "kinetic",
       1.0,
       1.0,
       {pi / 6, 2 * pi / 3},
       {1.0, 1.0},
       1.0,
       {1.9954292007998469, 2.1840966348329136}},
      {"c",
       "planar 3R, combined metric c = d = 1 (paper eq. 14, Fig. 8, 9a)",
       "planar3r",
       "combined",
       1.0,
       1.0,
       {0.0, 0.0, 0.0},
       {1.0, 1.0, 1.0},
       1.0,
       {0.31831301847158749, 0.16903250601389064, 0.19205784058009207},
       0.25},
  };
  return examples;
}

const PaperExample* FindPaperExample(std::string_view id) {
  for (const PaperExample& e : PaperExamples()) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

std::string PaperExamplesHelp() {
  std::string out;
  for (const PaperExample& e : PaperExamples()) {
    if (!out.empty()) out += "; ";
    out += e.id + " = " + e.title;
  }
  return out;
}

}  // namespace geodesic::cli
