// Writing an arm file that differs from the user's in what was measured (SPEC §8 `identify
// --out`): the same YAML with the joint stiffness and the `uncertainty:` block replaced, and a
// relative `urdf:` made absolute so that the new file works wherever it is written. Every other
// key (links, limits, controller, ...) is kept as the user wrote it; comments are not (yaml-cpp
// does not keep them), so the new file starts with its own.
#pragma once

#include <string>
#include <vector>

#include "model/arm.hpp"

namespace ejtune {

/// The text of `arm.source_file` rewritten as above; `header` lines become leading `# ` comments.
/// Throws std::invalid_argument for an arm not read from a file or a stiffness of the wrong size,
/// InputError when the file can no longer be read.
std::string rewriteArmFile(const Arm& arm, const Eigen::VectorXd& stiffness, const Uncertainty& uncertainty,
                           const std::vector<std::string>& header);

}  // namespace ejtune
