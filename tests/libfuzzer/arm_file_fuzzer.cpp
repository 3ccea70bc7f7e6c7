// libFuzzer target for the arm-file loader (issue 15, item 7): any bytes given to parseArmYaml
// either give an arm or raise InputError naming the file. Any other exception is a finding
// (abort, so libFuzzer keeps the input); crashes, leaks and undefined behaviour are found by
// the sanitizers the target is built with (scripts/fuzz.sh).
#include <cstdint>
#include <string>

#include "model/arm_file.hpp"
#include "tests/libfuzzer/arm_or_input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ejtune::fuzz::requireArmOrInputError([&] { return ejtune::parseArmYaml(text, "fuzz.yaml"); }, "fuzz.yaml");
  return 0;
}
