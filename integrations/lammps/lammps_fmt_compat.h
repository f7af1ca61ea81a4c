// Debian 12's liblammps-dev (LAMMPS 29 Sep 2021) headers name
// fmt::make_args_checked, which Debian's fmt 9 no longer has. The formatted
// error and logging helpers that use it do not link against Debian's
// liblammps anyway; this declaration only lets the headers parse. Include it
// before any LAMMPS header; never call the formatted helpers.
#pragma once

#include <fmt/format.h>

namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S &, const Args &...args) {
  return fmt::make_format_args(args...);
}
}  // namespace fmt
