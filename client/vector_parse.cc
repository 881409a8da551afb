#include "vector_parse.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace geodesic::cli {
namespace {

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Parses a finite number prefix of `s` at *pos (strtod syntax, no "nan"/"inf").
bool ParseNumber(const std::string& s, size_t* pos, double* value) {
  const char* begin = s.c_str() + *pos;
  // strtod accepts "nan", "inf" and hex floats; refuse anything that does not start like a
  // decimal number so those are reported as errors rather than parsed.
  const char c0 = *begin;
  const char c1 = c0 == '\0' ? '\0' : begin[1];
  const bool starts_decimal = std::isdigit(static_cast<unsigned char>(c0)) ||
                              (c0 == '.' && std::isdigit(static_cast<unsigned char>(c1)));
  if (!starts_decimal) return false;
  char* end = nullptr;
  *value = std::strtod(begin, &end);
  if (end == begin) return false;
  *pos += static_cast<size_t>(end - begin);
  return std::isfinite(*value);
}

// entry := [+|-] ( number [ [*] pi ] | pi ) [ / number ]
std::optional<double> ParseEntry(const std::string& raw, bool* uses_pi) {
  const std::string s = Trim(raw);
  size_t pos = 0;
  double sign = 1.0;
  if (pos < s.size() && (s[pos] == '+' || s[pos] == '-')) {
    if (s[pos] == '-') sign = -1.0;
    ++pos;
  }
  double value = 1.0;
  bool have_number = ParseNumber(s, &pos, &value);
  if (!have_number) value = 1.0;
  if (have_number && pos < s.size() && s[pos] == '*') ++pos;
  if (s.compare(pos, 2, "pi") == 0) {
    value *= std::numbers::pi;
    pos += 2;
    *uses_pi = true;
  } else if (!have_number) {
    return std::nullopt;
  }
  if (pos < s.size() && s[pos] == '/') {
    ++pos;
    double divisor = 0.0;
    if (!ParseNumber(s, &pos, &divisor) || divisor == 0.0) return std::nullopt;
    value /= divisor;
  }
  if (pos != s.size() || !std::isfinite(value)) return std::nullopt;
  return sign * value;
}

}  // namespace

std::optional<std::vector<double>> ParseVector(const std::string& text, const std::string& flag,
                                               bool degrees, std::string* error,
                                               bool allow_infinite) {
  std::vector<double> out;
  size_t start = 0;
  int index = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string entry =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    bool uses_pi = false;
    const std::string trimmed = Trim(entry);
    if (allow_infinite && (trimmed == "inf" || trimmed == "+inf" || trimmed == "-inf")) {
      out.push_back(trimmed == "-inf" ? -INFINITY : INFINITY);
      if (comma == std::string::npos) break;
      start = comma + 1;
      ++index;
      continue;
    }
    const std::optional<double> v = ParseEntry(entry, &uses_pi);
    if (!v) {
      *error = flag + ": entry " + std::to_string(index) + " ('" + Trim(entry) +
               "') is not a finite number (expected e.g. 0.5, -1e-3, pi/6, 2pi/3)";
      return std::nullopt;
    }
    if (uses_pi && degrees) {
      *error = flag + ": entry " + std::to_string(index) + " ('" + Trim(entry) +
               "') uses pi, which is a radian value, but --degrees is set";
      return std::nullopt;
    }
    out.push_back(degrees ? *v * std::numbers::pi / 180.0 : *v);
    if (comma == std::string::npos) break;
    start = comma + 1;
    ++index;
  }
  return out;
}

std::optional<std::vector<double>> ParseVectorOfSize(const std::string& text,
                                                     const std::string& flag, bool degrees,
                                                     int expected, std::string* error,
                                                     bool allow_infinite) {
  std::optional<std::vector<double>> v = ParseVector(text, flag, degrees, error, allow_infinite);
  if (v && expected >= 0 && static_cast<int>(v->size()) != expected) {
    *error = flag + ": expected " + std::to_string(expected) + " entries, got " +
             std::to_string(v->size());
    return std::nullopt;
  }
  return v;
}

}  // namespace geodesic::cli
