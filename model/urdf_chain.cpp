#include "model/urdf_chain.hpp"

#include "model/input_error.hpp"

namespace ejtune {

UrdfChainInfo loadUrdfChain(const std::string& urdf_path, double, const std::vector<double>&,
                            const std::string& arm_file) {
  throw InputError(arm_file, 0, "kind", "URDF arms are not built yet: " + urdf_path);
}

}  // namespace ejtune
