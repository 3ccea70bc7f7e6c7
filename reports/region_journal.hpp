// The journal of a region run: its settings, then one JSON line per finished point, appended and
// flushed as each point finishes, so that an interrupted run (Ctrl-C) keeps every finished point
// and `--resume DIR` continues it without redoing them.
#pragma once

#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/region_report.hpp"

namespace ejtune {

/// The journal's file name inside a region output directory.
inline constexpr const char* kRegionJournal = "points.jsonl";

class RegionJournal {
 public:
  /// Opens DIR/points.jsonl: to continue it (resume), or afresh with `settings` as its first line.
  RegionJournal(const std::string& dir, const nlohmann::json& settings, bool resume);
  /// Appends one point (thread-safe) and flushes.
  void append(const RegionSample& sample);
  const std::string& path() const { return path_; }
  /// Throws OutputError when a line could not be written (a full device): append, called from the
  /// sampler's threads, only remembers the failure.
  void check() const;

 private:
  std::string path_;
  std::ofstream out_;
  std::mutex lock_;
  bool failed_ = false;
};

/// Reads the points of DIR/points.jsonl. Throws InputError (flag --resume) when the file is
/// missing, malformed, or was made with settings other than `settings` (naming the first key
/// that differs). A line cut short by a hard stop (not valid JSON) is skipped: that point was
/// not finished.
std::vector<RegionSample> loadRegionJournal(const std::string& dir, const nlohmann::json& settings);

}  // namespace ejtune
