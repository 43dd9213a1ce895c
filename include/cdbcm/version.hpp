#pragma once
// Library version, kept in step with project(VERSION) in the top-level CMakeLists.txt.

#define CDBCM_VERSION_MAJOR 0
#define CDBCM_VERSION_MINOR 1
#define CDBCM_VERSION_PATCH 0

namespace cdbcm {
inline constexpr const char* version_string = "0.1.0";
}  // namespace cdbcm
