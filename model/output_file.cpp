#include "model/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace ejtune {

void writeFileAtomically(const std::string& path, const std::string& contents) {
  std::string temporary = path + ".tmp-XXXXXX";
  const int fd = mkstemp(temporary.data());
  if (fd < 0) throw OutputError(path, std::strerror(errno));
  auto fail = [&](int error) {
    close(fd);
    std::remove(temporary.c_str());
    throw OutputError(path, std::strerror(error));
  };
  // A file-size limit (ulimit -f) would end the process by SIGXFSZ; ignored, write says EFBIG.
  std::signal(SIGXFSZ, SIG_IGN);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // mkstemp makes the file 0600; outputs are ordinary files (0644 less the umask).
  const mode_t mask = umask(0);
  umask(mask);
  if (fchmod(fd, 0666 & ~mask) != 0) fail(errno);
  if (close(fd) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    throw OutputError(path, std::strerror(error));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    throw OutputError(path, std::strerror(error));
  }
}

}  // namespace ejtune
