#include "proto_output.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <google/protobuf/util/json_util.h>

namespace geodesic::cli {

void AppendSamples(const geodesic::v1::SampleBatch& batch, Trajectory* trajectory) {
  for (const geodesic::v1::Sample& s : batch.samples()) {
    TrajectoryPoint p;
    p.t = s.t();
    p.q.assign(s.q().begin(), s.q().end());
    p.qd.assign(s.qd().begin(), s.qd().end());
    p.qdd.assign(s.qdd().begin(), s.qdd().end());
    if (s.has_ee()) p.ee = {s.ee().x(), s.ee().y(), s.ee().z()};
    p.speed = std::sqrt(s.speed_sq());
    for (const geodesic::v1::Point3& c : s.chain_points()) p.chain.push_back({c.x(), c.y(), c.z()});
    for (const geodesic::v1::Pose& b : s.body_poses()) {
      // An unset orientation is the identity.
      const geodesic::v1::Quaternion& r = b.orientation();
      const bool rotated = b.has_orientation();
      p.body_poses.push_back({b.position().x(), b.position().y(), b.position().z(),
                              rotated ? r.w() : 1.0, r.x(), r.y(), r.z()});
    }
    if (trajectory->points.empty()) trajectory->dof = static_cast<int>(p.q.size());
    trajectory->points.push_back(std::move(p));
  }
}

void SetChain(const geodesic::v1::ChainInfo& chain, Trajectory* trajectory) {
  trajectory->joint_names.clear();
  trajectory->joint_units.clear();
  for (const geodesic::v1::Joint& j : chain.joints()) {
    trajectory->joint_names.push_back(j.name());
    trajectory->joint_units.emplace_back(j.type() == geodesic::v1::JOINT_TYPE_PRISMATIC ? "m"
                                                                                        : "rad");
  }
  // URDF arms name their base link; planar arms move in the x-y plane.
  trajectory->spatial = !chain.base_link().empty();
}

std::string ToJsonLine(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = false;
  options.always_print_primitive_fields = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) return "{\"error\":\"cannot encode message as JSON\"}";
  return out;
}

void PeerTally::Record(const std::string& peer, bool ok) {
  Counts& c = counts_[peer.empty() ? "(no peer)" : peer];
  ++c.requests;
  if (ok) ++c.ok;
}

void PeerTally::Print(std::ostream& out) const {
  std::vector<std::pair<std::string, Counts>> rows(counts_.begin(), counts_.end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.second.requests > b.second.requests;
  });
  out << "requests per server (" << rows.size() << " servers):\n";
  for (const auto& [peer, c] : rows) {
    out << "  " << peer << ": " << c.requests << " requests (" << c.ok << " ok)\n";
  }
}

}  // namespace geodesic::cli
