// libFuzzer target for the URDF side of the arm-file loader (issue 15, item 7): the bytes are
// written as the URDF that tests/fuzz/urdf/seed-3r-urdf.yaml names, and the arm file is loaded,
// through the urdfdom plug-in (EJTUNE_PLUGIN_DIR, set by scripts/fuzz.sh, built with the same
// sanitizers). The result is an arm or an InputError naming the arm file; any other exception is
// a finding (abort, so libFuzzer keeps the input).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/arm_file.hpp"
#include "tests/libfuzzer/arm_or_input_error.hpp"

namespace {

namespace fs = std::filesystem;

// The URDF goes to a directory of this process's own; the arm file beside it names it.
const fs::path& workDirectory() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("ejtune-urdf-fuzzer-" + std::to_string(getpid()));
    fs::create_directories(d);
    std::ofstream(d / "arm.yaml") << "name: fuzz\nkind: urdf\nurdf: seed-3r.urdf\ngravity: 9.81\n"
                                     "joints:\n  stiffness: [14210, 29800, 13500]\n  rotor_inertia: [1, 1, 1]\n";
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& dir = workDirectory();
  {
    std::ofstream out(dir / "seed-3r.urdf", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const std::string arm_file = (dir / "arm.yaml").string();
  ejtune::fuzz::requireArmOrInputError([&] { return ejtune::loadArmFile(arm_file); }, "arm.yaml", "seed-3r.urdf");
  return 0;
}
