// Reading a file the user named (arm, URDF, gains, scenarios): only a regular file of bounded
// size is read, so that a directory, a device (/dev/zero), a FIFO, a symlink loop or a huge
// file is a clear InputError (exit 2) instead of a hang, std::bad_alloc or a stream error.
#pragma once

#include <cstdint>
#include <string>

namespace ejtune {

/// The largest input file ejtune reads [bytes]. The biggest real inputs (URDFs with inline
/// meshes aside) are a few hundred kB; 16 MiB leaves a wide margin and bounds the memory of
/// the parsers (yaml-cpp keeps ~50× the text as nodes).
inline constexpr std::uintmax_t kMaxInputBytes = 16u << 20;

/// The whole file at `path`. `field` names the flag or key that gave the path (it goes into the
/// message's field), `kind` says what the file is for ("arm file", "gains file", ...).
std::string readInputFile(const std::string& path, const std::string& field, const std::string& kind);

}  // namespace ejtune
