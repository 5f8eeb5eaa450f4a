// aegsbfn/core/version.hpp - the library's version (semantic versioning).
#pragma once

#define AEGSBFN_VERSION_MAJOR 0
#define AEGSBFN_VERSION_MINOR 1
#define AEGSBFN_VERSION_PATCH 0
#define AEGSBFN_VERSION_STRING "0.1.0"

namespace aegsbfn {

struct Version {
  int major;
  int minor;
  int patch;
};

/// The version of the headers in use (matches the CMake package version).
inline constexpr Version version{AEGSBFN_VERSION_MAJOR, AEGSBFN_VERSION_MINOR,
                                 AEGSBFN_VERSION_PATCH};

}  // namespace aegsbfn
