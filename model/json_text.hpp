// JSON as text for stdout and files. User text (an arm name, a path) may hold invalid UTF-8,
// which nlohmann::json refuses to dump (type_error 316): such bytes become U+FFFD. NaN and
// infinities already dump as null; the results that can hold them say why in a status field.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ejtune {

inline std::string jsonText(const nlohmann::json& json, int indent = 2) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace ejtune
