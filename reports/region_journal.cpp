#include "reports/region_journal.hpp"

#include <filesystem>

#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"

namespace ejtune {
namespace {

// The first key (depth-first, dotted) whose values differ, or "" when equal.
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b, const std::string& prefix = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return prefix + key;
      const std::string d = firstDifference(value, b[key], prefix + key + ".");
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : b.items())
      if (!a.contains(key)) return prefix + key;
    return "";
  }
  if (a == b) return "";
  return prefix.empty() ? "(settings)" : prefix.substr(0, prefix.size() - 1);
}

}  // namespace

RegionJournal::RegionJournal(const std::string& dir, const nlohmann::json& settings, bool resume)
    : path_(dir + "/" + kRegionJournal) {
  const bool fresh = !resume || !std::filesystem::exists(path_) || std::filesystem::file_size(path_) == 0;
  bool ends_cut = false;  // a last line cut short by a hard stop: end it before appending
  if (!fresh) {
    std::ifstream in(path_, std::ios::binary | std::ios::ate);
    if (in.tellg() > 0) {
      in.seekg(-1, std::ios::end);
      ends_cut = in.get() != '\n';
    }
  }
  out_.open(path_, fresh ? std::ios::trunc : std::ios::app);
  if (!out_) throw OutputError(path_, "cannot open the journal");
  if (ends_cut) out_ << "\n";
  if (fresh) out_ << jsonText({{"ejtune_region_journal", 1}, {"settings", settings}}, -1) << "\n" << std::flush;
  if (!out_) throw OutputError(path_, "cannot write the journal");
}

void RegionJournal::append(const RegionSample& sample) {
  const std::string line = jsonText(sample.toJson(), -1);
  std::lock_guard<std::mutex> guard(lock_);
  out_ << line << "\n" << std::flush;
  if (!out_) failed_ = true;
}

void RegionJournal::check() const {
  if (failed_) throw OutputError(path_, "a point could not be written to the journal (device full?)");
}

std::vector<RegionSample> loadRegionJournal(const std::string& dir, const nlohmann::json& settings) {
  const std::string path = dir + "/" + kRegionJournal;
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "--resume", "no region journal here (it is written by `region --out DIR`)");
  std::string line;
  int number = 0;
  std::vector<RegionSample> samples;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (size_t k = 0; k < lines.size(); ++k) {
    ++number;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(lines[k]);
    } catch (const nlohmann::json::exception&) {
      if (number > 1) continue;  // a point cut short by a hard stop: it is simply not finished
      throw InputError(path, number, "", "not a JSON line");
    }
    if (number == 1) {
      if (!j.contains("ejtune_region_journal") || !j.contains("settings"))
        throw InputError(path, 1, "settings", "not an ejtune region journal");
      const std::string diff = firstDifference(j["settings"], settings);
      if (!diff.empty())
        throw InputError(path, 1, diff,
                         "this run was made with other settings (" + jsonText(j["settings"], -1) +
                             "); resume with the same command line");
      continue;
    }
    try {
      samples.push_back(RegionSample::fromJson(j));
    } catch (const std::exception& e) {
      throw InputError(path, number, "", std::string("malformed point: ") + e.what());
    }
  }
  if (number == 0) throw InputError(path, 0, "--resume", "the journal is empty");
  return samples;
}

}  // namespace ejtune
