#pragma once
// Parsing of the CLI's vector flags: comma-separated numbers, radians by default.

#include <optional>
#include <string>
#include <vector>

namespace geodesic::cli {

/// One entry is a number with an optional multiple or fraction of pi: "0.5", "-1e-3", "pi",
/// "2pi/3", "2*pi/3", "-pi/6". With `degrees` true every entry is multiplied by pi/180 after
/// parsing (so "30" and "pi/6" mean different things only without --degrees; pi is not allowed
/// together with degrees, to avoid silently mixing units).
///
/// Returns the values, or std::nullopt with *error naming the flag and the entry, e.g.
/// "--q0: entry 2 ('abc') is not a number". Empty entries, NaN and infinities are errors.
/// With allow_infinite, "inf", "+inf" and "-inf" are accepted too (joint limits).
std::optional<std::vector<double>> ParseVector(const std::string& text, const std::string& flag,
                                               bool degrees, std::string* error,
                                               bool allow_infinite = false);

/// Like ParseVector but also checks the entry count: "--q0: expected 2 entries, got 3".
/// expected < 0 accepts any count >= 1.
std::optional<std::vector<double>> ParseVectorOfSize(const std::string& text,
                                                     const std::string& flag, bool degrees,
                                                     int expected, std::string* error,
                                                     bool allow_infinite = false);

}  // namespace geodesic::cli
