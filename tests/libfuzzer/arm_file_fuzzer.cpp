// libFuzzer target for the arm-file loader (issue 15, item 7): any bytes given to parseArmYaml
// either give an arm or raise InputError naming the file. Any other exception is a finding
// (abort, so libFuzzer keeps the input); crashes, leaks and undefined behaviour are found by
// the sanitizers the target is built with (scripts/fuzz.sh).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "model/arm_file.hpp"
#include "model/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ejtune::Arm arm = ejtune::parseArmYaml(text, "fuzz.yaml");
    if (arm.dof() < 1) {
      std::fprintf(stderr, "an accepted arm with %d joints\n", arm.dof());
      std::abort();
    }
  } catch (const ejtune::InputError& e) {
    if (std::string(e.what()).find("fuzz.yaml") == std::string::npos) {
      std::fprintf(stderr, "an InputError that does not name the file: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
