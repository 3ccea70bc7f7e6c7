// What is wrong with an options struct (validate()): the member, the command-line flag that sets
// it (its Python keyword is the same with _ for -) and the message. The command line turns one
// into InputError("--flag", 0, "--flag", message), the Python module into an InputError naming
// the keyword, and validate() into an InputError naming the struct and the member.
#pragma once

#include <optional>
#include <string>

#include "model/input_error.hpp"

namespace ejtune {

struct OptionProblem {
  std::string member;   ///< e.g. "relative_tolerance"
  std::string flag;     ///< e.g. "rtol" (the command line's --rtol)
  std::string message;  ///< e.g. "must be positive"
};

/// Throws InputError(options, 0, member, message) for a problem; nothing when there is none.
inline void throwIfProblem(const std::optional<OptionProblem>& problem, const std::string& options) {
  if (problem) throw InputError(options, 0, problem->member, problem->message);
}

/// The command line's form of a problem: InputError naming the flag.
inline InputError flagError(const OptionProblem& problem) {
  const std::string flag = "--" + problem.flag;
  return InputError(flag, 0, flag, problem.message);
}

}  // namespace ejtune
