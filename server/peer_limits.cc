#include "peer_limits.h"

namespace geodesic::server {

std::string PeerAddress(std::string_view peer) {
  if (peer.starts_with("ipv4:")) {
    const size_t colon = peer.rfind(':');
    if (colon > 4) return std::string(peer.substr(0, colon));
  } else if (peer.starts_with("ipv6:")) {
    // "ipv6:[::1]:5", or percent-encoded as URIs are: "ipv6:%5B::1%5D:5".
    const size_t bracket = peer.rfind(']');
    if (bracket != std::string_view::npos) return std::string(peer.substr(0, bracket + 1));
    const size_t encoded = peer.rfind("%5D");
    if (encoded != std::string_view::npos) return std::string(peer.substr(0, encoded + 3));
  }
  return std::string(peer);
}

int PeerLimits::InFlight(const std::string& address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = in_flight_.find(address);
  return it == in_flight_.end() ? 0 : it->second;
}

PeerLimits::Slot::Slot(PeerLimits* limits, std::string address)
    : limits_(limits), address_(std::move(address)) {
  std::lock_guard<std::mutex> lock(limits_->mutex_);
  int& n = limits_->in_flight_[address_];
  if (limits_->cap_ <= 0 || n < limits_->cap_) {
    ++n;
    acquired_ = true;
  } else if (n == 0) {
    limits_->in_flight_.erase(address_);
  }
}

PeerLimits::Slot::~Slot() {
  if (!acquired_) return;
  std::lock_guard<std::mutex> lock(limits_->mutex_);
  const auto it = limits_->in_flight_.find(address_);
  if (it != limits_->in_flight_.end() && --it->second == 0) limits_->in_flight_.erase(it);
}

}  // namespace geodesic::server
