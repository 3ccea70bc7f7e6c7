// Writing an output file (region.json, gains.yaml, report.html, CSV, figures' data and scripts):
// every byte is checked, and the file appears only when complete — the text goes to a temporary
// file in the same directory, which is renamed over the target. A killed run never leaves a
// half-written file; a full device, a missing directory or a file-size limit is an OutputError
// that names the file.
#pragma once

#include <stdexcept>
#include <string>

namespace ejtune {

class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, const std::string& what)
      : std::runtime_error("cannot write " + path + ": " + what), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Writes `contents` to `path` atomically (temporary file + rename); throws OutputError.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace ejtune
