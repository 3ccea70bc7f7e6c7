#include "cli/error_report.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "model/json_text.hpp"

namespace ejtune::cli {

bool jsonRequested(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return false;
    if (arg == "--json") return true;
  }
  return false;
}

int reportError(const ErrorReport& error, int status, bool json, const std::string& prefix) {
  std::cerr << "ejtune: " << prefix << error.message << "\n";
  if (json) {
    auto orNull = [](const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json(s); };
    nlohmann::json body = {{"message", prefix + error.message},
                           {"file", orNull(error.file)},
                           {"line", error.line > 0 ? nlohmann::json(error.line) : nlohmann::json()},
                           {"field", orNull(error.field)}};
    if (!error.flag.empty()) body["flag"] = error.flag;
    std::cout << jsonText({{"error", body}, {"exit", status}}) << std::endl;
  }
  return status;
}

}  // namespace ejtune::cli
