// How a pose plan prints itself: JSON, the poses as YAML, brief and full text.
#include <sstream>

#include "analysis/pose_plan.hpp"
#include "model/text_format.hpp"

namespace ejtune {
namespace {

std::string errorCell(double planned, double random, int digits = 3) {
  if (!std::isfinite(planned)) return "undetermined";
  std::string text = formatNumber(planned, digits);
  if (std::isfinite(random)) text += "  (random " + formatNumber(random, digits) + ")";
  return text;
}

}  // namespace

nlohmann::json PosePlan::toJson() const {
  nlohmann::json poses_json = nlohmann::json::array();
  for (const auto& q : poses) poses_json.push_back(std::vector<double>(q.data(), q.data() + q.size()));
  return {{"arm", arm},
          {"poses", poses_json},
          {"expected_stderr", expected.toJson()},
          {"random_stderr", random_median.toJson()},
          {"undeterminable", undeterminable},
          {"criterion", criterion},
          {"passes", passes},
          {"budget_hit", budget_hit},
          {"noise", {{"encoder", noise.encoder}, {"torque", noise.torque}, {"samples_per_pose", noise.samples}}}};
}

std::string PosePlan::posesYaml() const {
  std::ostringstream s;
  s << "# Rest poses for `ejtune identify` on " << arm << ", planned D-optimal (ejtune identify --plan "
    << poses.size() << "). Hold the arm at rest at each, log q, theta and u, and label the rows with the pose.\n";
  s.precision(10);
  for (size_t p = 0; p < poses.size(); ++p) {
    s << "- {pose: P" << p + 1 << ", q: [";
    for (int j = 0; j < poses[p].size(); ++j) s << (j ? ", " : "") << poses[p][j];
    s << "]}\n";
  }
  return s.str();
}

std::string PosePlan::briefReport() const {
  std::ostringstream s;
  s << "identify --plan: " << poses.size() << " rest poses for " << arm << " (D-optimal, " << passes
    << " exchange passes" << (budget_hit ? ", pass budget reached" : "") << ")";
  return s.str();
}

std::string PosePlan::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n\nposes [rad]:\n";
  for (size_t p = 0; p < poses.size(); ++p) s << "  P" << p + 1 << ": " << "[" << numberList(poses[p], 4) << "]" << "\n";
  s << "\nexpected standard errors (encoder noise " << formatNumber(noise.encoder) << " rad, torque noise "
    << formatNumber(noise.torque) << " Nm, " << noise.samples << " sample(s) per pose), beside the median of "
    << "20 draws of as many random poses:\n";
  for (int j = 0; j < expected.stiffness.size(); ++j)
    s << "  joint " << j + 1 << ": K " << errorCell(expected.stiffness[j], random_median.stiffness[j]) << " Nm/rad, o "
      << errorCell(expected.offset[j], random_median.offset[j]) << " rad\n";
  if (expected.payload_at.size()) {
    s << "  payload mass " << errorCell(expected.payload_mass, random_median.payload_mass) << " kg\n";
    for (int k = 0; k < expected.payload_at.size(); ++k)
      s << "  payload at[" << k << "] " << errorCell(expected.payload_at[k], random_median.payload_at[k]) << " m\n";
  }
  if (!undeterminable.empty()) {
    s << "no pose determines:";
    for (const auto& name : undeterminable) s << " " << name;
    s << " (a joint whose torque does not change with the pose; a payload position needs a payload in the arm's "
         "uncertainty: block)\n";
  }
  return s.str();
}

}  // namespace ejtune
