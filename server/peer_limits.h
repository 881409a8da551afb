#pragma once
// A cap on the solves one client has in flight, so that one client cannot take every slot. The
// client is its address without the port ("ipv4:10.0.0.7", "ipv6:[fd00::1]"): connections and
// ports are free to open, addresses are not. A call counts from the moment it has a slot until
// its stream ends (writing included), so a client whose streams are stuck on reading holds its
// own share and no one else's. Behind a proxy every client has the proxy's address: raise the
// cap or set it to the global one there.

#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace geodesic::server {

/// "ipv4:127.0.0.1:54321" -> "ipv4:127.0.0.1", "ipv6:[::1]:5" -> "ipv6:[::1]"; other forms
/// (unix:..., in-process) unchanged.
std::string PeerAddress(std::string_view peer);

class PeerLimits {
 public:
  /// `cap` solves per peer; 0 or less: no cap.
  explicit PeerLimits(int cap) : cap_(cap) {}
  int cap() const { return cap_; }
  /// In flight for this peer address now.
  int InFlight(const std::string& address) const;

  /// One call's share; released on destruction.
  class Slot {
   public:
    Slot(PeerLimits* limits, std::string address);
    ~Slot();
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    bool acquired() const { return acquired_; }
    const std::string& address() const { return address_; }

   private:
    PeerLimits* limits_;
    std::string address_;
    bool acquired_ = false;
  };

 private:
  const int cap_;
  mutable std::mutex mutex_;
  std::map<std::string, int, std::less<>> in_flight_;
};

}  // namespace geodesic::server
