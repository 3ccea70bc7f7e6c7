// libFuzzer target for the rest-pose log reader and the fit behind `identify` (issue 24): any bytes
// given to parseRestLog for a 2-joint arm either give a log, which identify() fits without throwing,
// or raise InputError naming the file. Anything else aborts, so that libFuzzer keeps the input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "analysis/identification.hpp"
#include "model/input_error.hpp"
#include "model/rest_log.hpp"

namespace {
const ejtune::Arm& twoLink() {
  static const ejtune::Arm arm = ejtune::makePlanarArm("fuzz-2r", {{0.6, 5.0, 0.3, 0.0, 0.15}, {0.5, 3.0, 0.25, 0.0, 0.0625}},
                                                       9.81, Eigen::Vector2d(8000, 5000), Eigen::Vector2d(0.5, 0.3));
  return arm;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ejtune::RestLog log = ejtune::parseRestLog(text, "fuzz.csv", 2);
    (void)ejtune::identify(twoLink(), log).toJson().dump();
  } catch (const ejtune::InputError& e) {
    if (std::string(e.what()).find("fuzz.csv") == std::string::npos) {
      std::fprintf(stderr, "an InputError that does not name the file: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
