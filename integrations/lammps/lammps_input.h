// Shared by the bondlaw LAMMPS styles and commands: strict parsing of
// numbers (the whole token, finite), the plain-string error calls, and the
// small vector and pair-key helpers.
#pragma once

#include <bondlaw/vec3.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

#include "error.h"
#include "lmptype.h"

namespace bondlaw_lammps {

using LAMMPS_NS::Error;
using LAMMPS_NS::tagint;

using V = bondlaw::Vec3<double>;

inline V vec(const double *a) { return {a[0], a[1], a[2]}; }
inline void add(double *a, const V &b) {
  a[0] += b.x;
  a[1] += b.y;
  a[2] += b.z;
}

inline std::uint64_t pair_key(tagint a, tagint b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) ^ std::uint64_t(b);
}

// The plain-string error calls (the formatted overloads do not link here).
[[noreturn]] inline void fail_all(Error *error, const std::string &message) { error->all(FLERR, message); }
[[noreturn]] inline void fail_one(Error *error, const std::string &message) { error->one(FLERR, message); }

inline std::string shortest(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, end) : std::to_string(v);
}

// `text` as a number, the whole token, a leading '+' allowed; never NaN,
// infinite only where `finite` is false. False where it is none.
inline bool parse_number(std::string_view text, double &v, bool finite) {
  const char *begin = text.data(), *end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [last, ec] = std::from_chars(begin, end, v);
  return begin != end && ec == std::errc{} && last == end && !std::isnan(v) && (!finite || std::isfinite(v));
}

// `text` as a finite number, the whole token; `where` names the command.
inline double number(Error *error, const std::string &where, const std::string &what, const char *text) {
  double v = 0;
  if (!parse_number(text, v, true))
    fail_all(error, where + ": " + what + " expects a finite number, got '" + std::string(text) + "'");
  return v;
}

// `text` as an exact integer in [low, high].
inline long long integer(Error *error, const std::string &where, const std::string &what, const char *text,
                         long long low, long long high) {
  long long v = 0;
  const char *end = text + std::strlen(text);
  const char *first = *text == '+' ? text + 1 : text;
  const auto [last, ec] = std::from_chars(first, end, v);
  if (*text == '\0' || ec != std::errc{} || last != end)
    fail_all(error, where + ": " + what + " expects an integer, got '" + std::string(text) + "'");
  if (v < low || v > high)
    fail_all(error, where + ": " + what + " = " + std::string(text) + " is out of range; valid range: [" +
                        std::to_string(low) + ", " + std::to_string(high) + "]");
  return v;
}

}  // namespace bondlaw_lammps
