// Build-wide settings (config.hpp): the version the package installs under
// is the one the header declares.
#include <doctest/doctest.h>

#include <bondlaw/config.hpp>
#include <string>

#ifndef BONDLAW_PROJECT_VERSION
#error "BONDLAW_PROJECT_VERSION must give CMake's project version"
#endif

TEST_CASE("the header's version is CMake's project version") {
  const std::string header = std::to_string(BONDLAW_VERSION_MAJOR) + "." + std::to_string(BONDLAW_VERSION_MINOR) + "." +
                             std::to_string(BONDLAW_VERSION_PATCH);
  CHECK(header == BONDLAW_PROJECT_VERSION);
}
