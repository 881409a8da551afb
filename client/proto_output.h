#pragma once
// Turning response messages into the client's output: trajectories for the table, CSV and SVG
// writers, and protobuf canonical JSON for --format json.

#include <map>
#include <ostream>
#include <string>

#include <google/protobuf/message.h>

#include "geodesic/v1/geodesic.pb.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// Appends a batch's samples; speed = √speed_sq.
void AppendSamples(const geodesic::v1::SampleBatch& batch, Trajectory* trajectory);

/// Joint names, units and whether the arm is spatial, from an answer's chain info.
void SetChain(const geodesic::v1::ChainInfo& chain, Trajectory* trajectory);

/// The message in protobuf's canonical JSON mapping (MessageToJsonString) on one line, fields
/// with default values included so that t = 0 or q = 0 entries are explicit.
std::string ToJsonLine(const google::protobuf::Message& message);

/// Per-peer counts for --repeat.
class PeerTally {
 public:
  void Record(const std::string& peer, bool ok);
  /// "ipv4:127.0.0.1:50051: 10 requests (10 ok)" per peer, most requests first.
  void Print(std::ostream& out) const;

 private:
  struct Counts {
    int requests = 0, ok = 0;
  };
  std::map<std::string, Counts> counts_;
};

}  // namespace geodesic::cli
