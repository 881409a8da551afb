#pragma once
// The global search of the two-point solver: between two configurations there are often several
// geodesics (other local minima of length where the metric has positive curvature, and other
// wrap-around images q1 + 2πk on periodic joints). The search tries several kinds of starts,
// keeps every distinct geodesic it finds and answers with the shortest; its report says what was
// searched. The algorithm and its length bound are described in core/src/two_point/search.cc.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "geodesic/metric.h"

namespace geodesic {

/// How widely the two-point solver looks for the shortest geodesic (options.search).
enum class TwoPointSearch {
  /// One descent from the straight line per wrap-around candidate (the nearest image of q1 and,
  /// where a coarse probe says it may be shorter, the image on the other side of each periodic
  /// joint): the geodesic the straight-line start falls into.
  kLocal,
  /// Coarse starts (straight line, bumps along the cheap directions of the metric, the best
  /// path moved to the wrap-around images the length bound cannot exclude, nearest first), the
  /// best few polished, then Newton shooting from a small fan of directions around the best.
  kMultiStart,
  /// As kMultiStart with many more starts: every image the bound cannot exclude, more bumps and
  /// seeded random directions, a wide fan around each of the best geodesics. For offline use.
  kExhaustive,
};
const char* TwoPointSearchName(TwoPointSearch search);

/// One distinct geodesic the search found.
struct FoundGeodesic {
  double length = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::int64_t> wrap;  ///< k per joint: the path ends at q1 + 2πk
  VectorXd q1_target;              ///< q1 + 2πk
  VectorXd v0;                     ///< dq/ds at s = 0 (s in [0, 1]); |v0|_g = length when verified
  /// Verified by shooting: the geodesic from (q0, v0) reaches q1_target within the polish
  /// tolerance (endpoint_residual); otherwise a discrete solution (no polish possible or asked
  /// for), whose length is the midpoint rule's.
  bool verified = false;
  double endpoint_residual = std::numeric_limits<double>::quiet_NaN();
  /// The kind of start that found it first: "straight", "guess", "bump", "random", "image",
  /// "neighbour" (the best path moved to another image) or "fan".
  std::string start;
};

/// What the search did. For kLocal only mode, starts and the answer are filled.
struct TwoPointSearchReport {
  static constexpr int kMaxReported = 16;

  TwoPointSearch mode = TwoPointSearch::kLocal;
  std::uint64_t seed = 0;   ///< seed of the random starts (kExhaustive), as given in the settings
  int starts = 0;           ///< starts tried: discrete solves and shooting starts
  int polished = 0;         ///< candidates refined by Newton shooting
  int images_searched = 0;  ///< wrap-around images of q1 solved towards
  int images_excluded = 0;  ///< images the length bound excluded (or left out by the mode's cap)
  /// Distinct geodesics, shortest first; geodesics[0] is the answer. At most kMaxReported.
  std::vector<FoundGeodesic> geodesics;
  int geodesics_found = 0;  ///< distinct geodesics found (the list is capped)
  /// Every path from q0 to an image of q1 that the search did not solve towards is at least this
  /// long; NaN when no bound is available (no periodic joint, no wrap-around, a metric that
  /// degenerates in the box, more than three joints the metric depends on) and +inf when every
  /// image was searched. When it is >= the answer's length, no unsearched image holds a shorter
  /// path. It says nothing about other geodesics towards the searched images.
  double missed_lower_bound = std::numeric_limits<double>::quiet_NaN();
  /// The constant t of the bound g(q) ⪰ t·H (H the harmonic mean of g over the box), 0 when none.
  double bound_factor = 0.0;
  std::string note;  ///< what limited the search, if anything
};

}  // namespace geodesic
