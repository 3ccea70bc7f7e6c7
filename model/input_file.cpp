#include "model/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "model/input_error.hpp"

namespace ejtune {
namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& field, const std::string& what) {
  throw InputError(path, 0, field, what);
}

}  // namespace

std::string readInputFile(const std::string& path, const std::string& field, const std::string& kind) {
  namespace fs = std::filesystem;
  if (path.empty()) refuse(path, field, "the " + kind + " path is empty");
  std::error_code ec;
  // status() follows symlinks: a loop reports ELOOP, a dangling link "not found".
  const fs::file_status status = fs::status(path, ec);
  if (ec) {
    if (ec.value() == ELOOP) refuse(path, field, "cannot read the " + kind + ": too many levels of symbolic links");
    if (ec == std::errc::no_such_file_or_directory) refuse(path, field, "no such " + kind);
    refuse(path, field, "cannot read the " + kind + ": " + ec.message());
  }
  switch (status.type()) {
    case fs::file_type::regular: break;
    case fs::file_type::not_found: refuse(path, field, "no such " + kind);
    case fs::file_type::directory: refuse(path, field, "is a directory, not a " + kind);
    case fs::file_type::character:
    case fs::file_type::block: refuse(path, field, "is a device, not a " + kind);
    case fs::file_type::fifo:
    case fs::file_type::socket: refuse(path, field, "is a pipe or socket, not a " + kind + " (give a regular file)");
    default: refuse(path, field, "is not a regular file, so not a " + kind);
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) refuse(path, field, "cannot read the " + kind + ": " + ec.message());
  if (size > kMaxInputBytes)
    refuse(path, field, "the " + kind + " is " + std::to_string(size) + " bytes, more than the limit of " +
         std::to_string(kMaxInputBytes) + " bytes (16 MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, field, "cannot open the " + kind + ": " + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad() || static_cast<std::uintmax_t>(in.gcount()) != size)
    refuse(path, field, "cannot read the " + kind + " (" + std::to_string(in.gcount()) + " of " + std::to_string(size) +
         " bytes read)");
  return text;
}

}  // namespace ejtune
