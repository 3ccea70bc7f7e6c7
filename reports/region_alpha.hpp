// The α a region report's theory verdict uses when none is given: the arm's bracket with a 30-s
// budget (the report's other costs are minutes), chosen by analysis/condition_alpha.hpp.
#pragma once

#include "analysis/condition_alpha.hpp"
#include "model/arm.hpp"

namespace ejtune {

ConditionAlpha regionAlpha(const Arm& arm, const std::atomic<bool>* cancel = nullptr);

}  // namespace ejtune
