// A flag's value that is itself a flag (`--out --json`) is a usage error, not a directory
// named "--json". A value is taken for a flag when it is `--` and a letter; negative numbers
// (`--q0 -1,0,0`) and expressions (`---1`) stay values. An empty value (`--period ""`, an unset
// shell variable) is a usage error too: the options keep "" for "not given", and it must not
// quietly mean the default.
#pragma once

#include <CLI/CLI.hpp>

namespace ejtune::cli {

/// Adds the check to every option of `sub` that takes a value (not to flags, not to positionals).
void refuseFlagsAsValues(CLI::App* sub);  // and empty values

}  // namespace ejtune::cli
