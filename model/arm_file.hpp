// Reading arm files (SPEC §9). Every rule the spec lists is checked here, and a broken file is an
// InputError naming the file, the line and the field.
#pragma once

#include <string>

#include "model/arm.hpp"

namespace ejtune {

/// Loads and validates an arm file (YAML). Throws InputError.
Arm loadArmFile(const std::string& path);

/// Parses arm YAML text; `path` is used in messages and to resolve a relative `urdf:`.
Arm parseArmYaml(const std::string& text, const std::string& path);

}  // namespace ejtune
