#pragma once
// SHA-256 (FIPS 180-4), for the URDF cache's keys. Internal to core.

#include <array>
#include <cstdint>
#include <string_view>

namespace geodesic::internal {

using Sha256Digest = std::array<std::uint8_t, 32>;

Sha256Digest Sha256(std::string_view data);

}  // namespace geodesic::internal
