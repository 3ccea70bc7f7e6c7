// One YAML input document (arm, gains and scenario files): parsed with yaml-cpp, which accepts
// more than an input should be allowed to say. Here a second document ("---" and more text) and a
// key repeated in any mapping (yaml-cpp keeps one of the values, silently) are InputErrors, like
// syntax errors: the message names the file and the line. So are aliases that would expand for
// ever (a self-reference) or past kMaxYamlNodes (model/yaml_alias_guard.hpp), before any expansion.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace ejtune {

/// The nodes one document may expand to (aliases can multiply a short text): beyond this the
/// file is refused, not walked.
inline constexpr long kMaxYamlNodes = 2'000'000;

/// `text` read from `path` as a single YAML document (a null node when it is empty). `kind`
/// says what the file is for ("gains file"). Throws InputError for syntax errors, more than one
/// document, a repeated key, a self-referencing alias, or more than kMaxYamlNodes nodes with
/// aliases expanded (at the alias, or the node, that passes the limit).
YAML::Node loadYamlDocument(const std::string& text, const std::string& path, const std::string& kind);

/// A number of an input file: a scalar holding a number or a `pi` expression ("pi/4"), finite.
/// Throws InputError(path, its line, field, "must be a number: ..." or "must be finite").
double readFiniteNumber(const YAML::Node& node, const std::string& path, const std::string& field);

}  // namespace ejtune
