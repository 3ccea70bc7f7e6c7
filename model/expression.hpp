// Numbers as users type them on the command line and in scenario files: `pi/4`, `-pi/2`,
// `2*pi/3`, `1e-3`, `(1+2)/3`. Grammar: expr = term {(+|-) term}; term = unary {(*|/) unary};
// unary = [+|-] unary | primary; primary = number | pi | ( expr ).
#pragma once

#include <string>
#include <vector>

namespace ejtune {

/// Deepest nesting of parentheses and unary signs an expression may have; deeper is an error
/// (the parser recurses, and a flag or a scenario file is user input).
inline constexpr int kMaxExpressionDepth = 100;

/// Evaluates one expression; throws std::invalid_argument with a message on bad syntax.
double evaluateExpression(const std::string& text);

/// Splits a comma-separated list and evaluates each entry.
std::vector<double> evaluateList(const std::string& text);

}  // namespace ejtune
