// What the arm-file fuzz targets require of the loader, for any input: an arm with joints, or an
// InputError naming the file at fault. Anything else aborts, so that libFuzzer keeps the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "model/arm.hpp"
#include "model/input_error.hpp"

namespace ejtune::fuzz {

/// Runs `load` (returning an Arm); an InputError must name `file` (or `other_file`, if given).
template <class Load>
void requireArmOrInputError(Load&& load, const std::string& file, const std::string& other_file = "") {
  try {
    const Arm arm = load();
    if (arm.dof() < 1) {
      std::fprintf(stderr, "an accepted arm with %d joints\n", arm.dof());
      std::abort();
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find(file) == std::string::npos && (other_file.empty() || what.find(other_file) == std::string::npos)) {
      std::fprintf(stderr, "an InputError that does not name the file: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace ejtune::fuzz
