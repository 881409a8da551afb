#pragma once
// Per-server caps on request size and load. Sizes above a cap are INVALID_ARGUMENT (the request
// can never succeed on this server, so retrying does not help); the concurrency cap is
// RESOURCE_EXHAUSTED (transient: retry later).

#include <string>

#include "geodesic/status.h"

namespace geodesic::server {

struct ServiceLimits {
  int max_nodes = 10'000;          ///< N of a two-point request (core allows up to 100 000)
  long max_samples = 100'000;      ///< samples of one trajectory (core allows up to 1 000 000)
  int max_dof = 64;                ///< joints of a planar chain or URDF chain
  long max_urdf_bytes = 2L << 20;  ///< URDF text of a request
  int max_urdf_links = 1'000;      ///< links of a request's URDF
  int max_vias = 1'000;            ///< via points of a two-point request
  int default_batch_size = 256;    ///< samples per streamed message when the request says 0
  int max_batch_size = 4'096;
  int max_concurrent_solves =
      4;  ///< in-flight Shoot + SolveTwoPoint calls; more: RESOURCE_EXHAUSTED
  double max_solve_seconds =
      300;  ///< server-side deadline of a solve (the client's may be shorter)
  /// Solve streams one client address may have open (computing or writing); 0: half of
  /// max_concurrent_solves, rounded up; more: RESOURCE_EXHAUSTED.
  int max_solves_per_peer = 0;
  /// Bytes of computed answers waiting on their readers, server-wide (a solve reserves its
  /// answer's upper size estimate before it starts); beyond: RESOURCE_EXHAUSTED.
  long max_pending_output_bytes = 256L << 20;
  /// Largest answer (estimated encoded bytes) of one stream; beyond: INVALID_ARGUMENT.
  long max_stream_output_bytes = 64L << 20;
  /// A Write the client does not take within this ends the stream (DEADLINE_EXCEEDED).
  double write_timeout_seconds = 30;

  /// max_solves_per_peer with its default resolved.
  int SolvesPerPeer() const {
    return max_solves_per_peer > 0 ? max_solves_per_peer : (max_concurrent_solves + 1) / 2;
  }
  long max_batch_items = 1'000'000;       ///< items of one SolveTwoPointBatch request (or chunk)
  int max_batch_configurations = 20'000;  ///< configurations of one SolveTwoPointBatch request

  /// Names the offending field ("max_nodes") in flag terms.
  Status Validate() const;
};

}  // namespace geodesic::server
