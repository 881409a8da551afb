#pragma once
// The Ipopt back end of the two-point solver: the discrete energy as an Ipopt::TNLP, and the
// process-wide serialization of Ipopt solves. No Ipopt type appears here, so that callers and
// tests need neither Ipopt's headers nor its link flags.
//
// Concurrency: Debian's Ipopt 3.11 uses sequential MUMPS, whose Fortran code keeps global state;
// two factorizations running at once in one process crash. Every Ipopt solve (OptimizeTNLP, and
// the destruction of an IpoptApplication, which releases its MUMPS instance) therefore runs under
// one process-wide mutex. Ipopt itself is reentrant in 3.11 (its tag counter is thread-local), so
// everything outside that section (validation, baseline, polish, sampling) runs in parallel.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "two_point/backend.h"

namespace geodesic::internal {

struct IpoptSettings : BackendSettings {
  /// Runs Ipopt's second-order derivative checker at the start point and captures its report.
  bool derivative_test = false;
};

struct IpoptRun : BackendRun {
  /// With derivative_test: number of errors reported by the checker (-1 if its summary line was
  /// not found) and the captured report.
  int derivative_errors = -1;
  std::string journal;
};

/// Solves the problem with Ipopt (serialized process-wide, see above). Never throws. Maps
/// Ipopt's ApplicationReturnStatus onto the outcome; bound_active from the final iterate.
IpoptRun SolveEnergyWithIpopt(const EnergyProblem& problem, const IpoptSettings& settings);

}  // namespace geodesic::internal
