// The seed arm's α bracket and a bad arm file's error, through the installed package only.
//   alpha_bracket ARM [BAD_ARM [URDF_ARM]]
#include <ejtune/ejtune.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: alpha_bracket ARM [BAD_ARM [URDF_ARM]]\n");
    return 2;
  }
  const ejtune::Arm arm = ejtune::loadArmFile(argv[1]);
  ejtune::AlphaOptions options;  // defaults: all methods, certified to a relative gap of 1e-9
  options.validate();
  const ejtune::AlphaResult alpha = ejtune::computeAlpha(arm, options);
  std::printf("ejtune %s: %s alpha in [%.17g, %.17g]%s\n", ejtune::kVersion, arm.name.c_str(), alpha.lower,
              alpha.upper, alpha.certified ? " (certified)" : "");

  if (argc > 2) {
    try {
      ejtune::loadArmFile(argv[2]);
      std::printf("bad arm accepted\n");
      return 1;
    } catch (const ejtune::InputError& e) {  // derived from std::exception: what() names file, line, field
      std::printf("bad arm: %s\n", e.what());
      std::printf("field: %s, line: %d\n", e.field().c_str(), e.line());
    }
  }

  if (argc > 3) {  // a URDF arm needs the urdfdom plug-in: it must come from the installed prefix
    const ejtune::Arm urdf = ejtune::loadArmFile(argv[3]);
    std::printf("urdf arm: %s, %d joints\n", urdf.name.c_str(), urdf.dof());
    for (const auto& file : ejtune::loadedPluginFiles()) std::printf("plug-in: %s\n", file.c_str());
  }

  ejtune::SimulationOptions bad;
  bad.relative_tolerance = 0;
  try {
    bad.validate();
  } catch (const std::exception& e) {
    std::printf("options: %s\n", e.what());
  }
  return 0;
}
