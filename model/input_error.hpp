// Errors in what the user gave us: an arm file, a flag, a scenario file. The command line turns
// one into exit status 2 with the message, before anything is written.
#pragma once

#include <stdexcept>
#include <string>

namespace ejtune {

class InputError : public std::runtime_error {
 public:
  /// `where` names the file (or flag), `line` is 1-based (0 when there is no line), `field` the key.
  InputError(std::string where, int line, std::string field, const std::string& what)
      : std::runtime_error(format(where, line, field, what)),
        where_(std::move(where)),
        line_(line),
        field_(std::move(field)) {}

  const std::string& where() const { return where_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  static std::string format(const std::string& where, int line, const std::string& field,
                            const std::string& what) {
    std::string text = where;
    if (line > 0) text += ":" + std::to_string(line);
    if (!field.empty()) text += ": field '" + field + "'";
    return text + ": " + what;
  }

  std::string where_;
  int line_;
  std::string field_;
};

}  // namespace ejtune
