#pragma once
// The library's version; CMakeLists.txt reads it from here (project(talus VERSION ...)).
#define TALUS_VERSION_MAJOR 0
#define TALUS_VERSION_MINOR 1
#define TALUS_VERSION_PATCH 0
#define TALUS_VERSION_STRINGIFY_TEXT(x) #x
#define TALUS_VERSION_STRINGIFY(x) TALUS_VERSION_STRINGIFY_TEXT(x)

namespace talus {
inline constexpr int version_major = TALUS_VERSION_MAJOR;
inline constexpr int version_minor = TALUS_VERSION_MINOR;
inline constexpr int version_patch = TALUS_VERSION_PATCH;
/// "MAJOR.MINOR.PATCH", from the macros above.
inline constexpr const char* version_string = TALUS_VERSION_STRINGIFY(TALUS_VERSION_MAJOR) "." TALUS_VERSION_STRINGIFY(
    TALUS_VERSION_MINOR) "." TALUS_VERSION_STRINGIFY(TALUS_VERSION_PATCH);
}  // namespace talus
