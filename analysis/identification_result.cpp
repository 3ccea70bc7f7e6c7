// How an identification result prints itself: JSON (SPEC §8), brief and full text.
#include <sstream>

#include "analysis/identification.hpp"
#include "model/text_format.hpp"

namespace ejtune {
namespace {

nlohmann::json vectorJson(const std::vector<Estimate>& estimates) {
  nlohmann::json value = nlohmann::json::array(), error = nlohmann::json::array(), range = nlohmann::json::array();
  for (const Estimate& e : estimates) {
    value.push_back(e.valueJson());
    error.push_back(e.value ? nlohmann::json(e.standard_error) : nlohmann::json());
    range.push_back(e.intervalJson());
  }
  return {{"value", value}, {"stderr", error}, {"interval", range}};
}

nlohmann::json scalarJson(const Estimate& e) {
  return {{"value", e.valueJson()},
          {"stderr", e.value ? nlohmann::json(e.standard_error) : nlohmann::json()},
          {"interval", e.intervalJson()}};
}

std::string cell(const Estimate& e, int digits = 5) {
  if (!e.value) return "undetermined";
  return formatNumber(*e.value, digits) + " ± " + formatNumber(e.standard_error, 2) + "  [" +
         formatNumber(e.lower, digits) + ", " + formatNumber(e.upper, digits) + "]";
}

}  // namespace

nlohmann::json Estimate::valueJson() const { return value ? nlohmann::json(*value) : nlohmann::json(); }
nlohmann::json Estimate::intervalJson() const {
  return value ? nlohmann::json::array({lower, upper}) : nlohmann::json();
}

std::vector<std::string> IdentificationResult::undetermined() const {
  std::vector<std::string> names;
  for (size_t j = 0; j < stiffness.size(); ++j)
    if (!stiffness[j].value) names.push_back("K" + std::to_string(j + 1));
  for (size_t j = 0; j < offset.size(); ++j)
    if (!offset[j].value) names.push_back("o" + std::to_string(j + 1));
  if (payload_fitted && !payload_mass.value) names.push_back("payload.mass");
  bool position = false;
  for (const Estimate& e : payload_at) position = position || !e.value;
  if (payload_fitted && position) names.push_back("payload.at");
  return names;
}

nlohmann::json IdentificationResult::toJson() const {
  nlohmann::json j = {{"arm", arm},
                      {"stiffness", vectorJson(stiffness)},
                      {"offset", vectorJson(offset)},
                      {"payload", nullptr},
                      {"undetermined", undetermined()},
                      {"condition_number", std::isfinite(condition_number) ? nlohmann::json(condition_number) : nlohmann::json()},
                      {"residual_rms", std::vector<double>(residual_rms.data(), residual_rms.data() + residual_rms.size())},
                      {"spring_residual_rms", std::vector<double>(spring_residual_rms.data(),
                                                                  spring_residual_rms.data() + spring_residual_rms.size())},
                      {"poses", poses},
                      {"samples", samples},
                      {"confidence", 0.95}};
  if (payload_fitted) j["payload"] = {{"mass", scalarJson(payload_mass)}, {"at", vectorJson(payload_at)}};
  nlohmann::json reasons = nlohmann::json::object();
  auto note = [&](const std::string& name, const Estimate& e) { if (!e.value) reasons[name] = e.reason; };
  for (size_t i = 0; i < stiffness.size(); ++i) note("K" + std::to_string(i + 1), stiffness[i]);
  for (size_t i = 0; i < offset.size(); ++i) note("o" + std::to_string(i + 1), offset[i]);
  if (payload_fitted) note("payload.mass", payload_mass);
  for (size_t i = 0; i < payload_at.size(); ++i) note("payload.at[" + std::to_string(i) + "]", payload_at[i]);
  j["why_undetermined"] = reasons;
  return j;
}

std::string IdentificationResult::briefReport() const {
  std::ostringstream s;
  s << "identify " << arm << ": " << poses << " rest poses (" << samples << " samples)";
  const auto missing = undetermined();
  if (missing.empty()) s << ", every parameter determined";
  else {
    s << ", undetermined:";
    for (const auto& name : missing) s << " " << name;
  }
  return s.str();
}

std::string IdentificationResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n\nper joint (value ± standard error [95 % interval]):\n";
  for (size_t j = 0; j < stiffness.size(); ++j) {
    s << "  joint " << j + 1 << ": K = " << cell(stiffness[j]) << " Nm/rad\n"
      << "           o = " << cell(offset[j], 4) << " rad\n"
      << "           torque residual rms " << formatNumber(residual_rms[j], 3) << " Nm\n";
    if (!stiffness[j].value) s << "           K" << j + 1 << ": " << stiffness[j].reason << "\n";
    if (!offset[j].value) s << "           o" << j + 1 << ": " << offset[j].reason << "\n";
  }
  if (payload_fitted) {
    s << "payload: mass = " << cell(payload_mass, 4) << " kg";
    if (!payload_mass.value) s << " (" << payload_mass.reason << ")";
    s << "\n";
    const char* axis[] = {"x", "y", "z"};
    for (size_t k = 0; k < payload_at.size(); ++k) {
      s << "         at." << axis[k] << " = " << cell(payload_at[k], 4) << " m";
      if (!payload_at[k].value) s << " (" << payload_at[k].reason << ")";
      s << "\n";
    }
  } else {
    s << "payload: not fitted (--payload none); the arm's gravity model is taken as exact\n";
  }
  s << "condition number of the regressors (unit columns): " << formatNumber(condition_number, 3) << "\n";
  return s.str();
}

}  // namespace ejtune
