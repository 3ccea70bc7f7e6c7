#include "cli/flag_values.hpp"

#include <cctype>

namespace ejtune::cli {

void refuseFlagsAsValues(CLI::App* sub) {
  const CLI::Validator not_a_flag(
      [](std::string& value) -> std::string {
        if (value.empty()) return "an empty value: give the option a value, or leave the option out";
        // "--json", "--out": a flag's name. "---1" stays a value (an expression with signs).
        if (value.size() > 2 && value.compare(0, 2, "--") == 0 && std::isalpha(static_cast<unsigned char>(value[2])))
          return "the value '" + (value.size() > 40 ? value.substr(0, 40) + "..." : value) +
                 "' is a flag: give this option its value first";
        return "";
      },
      "", "not-a-flag");
  for (CLI::Option* option : sub->get_options()) {
    if (option->get_type_size_max() == 0 || option->get_positional()) continue;  // a flag or ARM
    if (option->get_name() == "--help" || option->get_name() == "--help-all") continue;
    option->check(not_a_flag);
  }
}

}  // namespace ejtune::cli
