#include "reports/figure.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "model/output_file.hpp"
#include "reports/interrupt.hpp"
#include "reports/workers.hpp"

namespace ejtune {
namespace {

// One gnuplot run's budget [s]: a figure takes well under a second; a gnuplot that hangs (a
// broken terminal, a stuck font lookup) must not hang ejtune with it.
constexpr double kGnuplotSeconds = 120.0;
constexpr int kGnuplotTimedOut = -2;

// Runs `gnuplot script` with `directory` as the working directory, stdout and stderr into `log`
// (relative to it), stdin from /dev/null. posix_spawn, not fork: ejtune has threads, and a
// forked child of a threaded process may only make async-signal-safe calls (under ASan even its
// signal() is an interceptor that can deadlock; one such hang was seen). The child starts with
// Ctrl-C's default action, so a Ctrl-C to the process group ends gnuplot as it ends ejtune's wait;
// one to ejtune alone is passed on. Returns gnuplot's exit status, 127 when it is not installed,
// −1 when it could not be started, kGnuplotTimedOut past the budget (it is then killed).
int runGnuplot(const std::string& directory, const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attributes);
  posix_spawn_file_actions_addchdir_np(&actions, directory.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::string program = "gnuplot", argument = script;
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, "gnuplot", &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (started == ENOENT) return 127;
  if (started != 0) return -1;

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kGnuplotSeconds);
  bool passed_on = false;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return -1;
    if (interruptRequested() && !passed_on) kill(pid, SIGINT), passed_on = true;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return kGnuplotTimedOut;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readTail(const std::string& path, size_t limit) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > limit) text = "..." + text.substr(text.size() - limit);
  return text;
}

}  // namespace

std::string gnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';  // a newline would end the gnuplot command
    else out += c;
  }
  return out + "'";
}

std::string gnuplotStyle() {
  // Colour-blind-safe palette (Okabe–Ito) for joints 1..N, then a neutral grid.
  return "set linetype 1 lc rgb '#0072B2' lw 2\n"
         "set linetype 2 lc rgb '#D55E00' lw 2\n"
         "set linetype 3 lc rgb '#009E73' lw 2\n"
         "set linetype 4 lc rgb '#CC79A7' lw 2\n"
         "set linetype 5 lc rgb '#E69F00' lw 2\n"
         "set linetype 6 lc rgb '#56B4E9' lw 2\n"
         "set linetype 7 lc rgb '#F0E442' lw 2\n"
         "set linetype 8 lc rgb '#000000' lw 2\n"
         "set linetype cycle 8\n"
         "set grid lc rgb '#dddddd' lw 1\n"
         "set key outside right top box opaque\n"
         "set border lw 1\n";
}

std::string gnuplotScript(const Figure& figure) {
  std::ostringstream s;
  s << "# " << figure.caption << "\n"
    << "# Written by ejtune. Data:";
  for (const auto& [file, contents] : figure.data) s << " " << file;
  s << "\n# Re-render both outputs with: gnuplot " << figure.name << ".gp\n"
    << "# Restyle freely: everything between the terminal settings is plain gnuplot.\n"
    << "do for [fmt in \"svg png\"] {\n"
    << "  reset\n"
    << "  if (fmt eq \"svg\") {\n"
    << "    set terminal svg size " << figure.width << "," << figure.height
    << " dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
    << "  } else {\n"
    << "    set terminal pngcairo size " << figure.width << "," << figure.height
    << " enhanced font 'Helvetica,11' background rgb 'white'\n"
    << "  }\n"
    << "  set output '" << figure.name << ".'.fmt\n"
    << gnuplotStyle() << figure.body;
  if (figure.body.empty() || figure.body.back() != '\n') s << "\n";
  s << "  unset output\n"
    << "}\n";
  return s.str();
}

RenderedFigure writeFigure(const std::string& directory, const Figure& figure) {
  std::filesystem::create_directories(directory);
  RenderedFigure out;
  out.name = figure.name;
  out.caption = figure.caption;
  out.directory = directory;
  out.script = figure.name + ".gp";
  out.svg = figure.name + ".svg";
  out.png = figure.name + ".png";
  for (const auto& [file, contents] : figure.data) {
    writeFileAtomically(directory + "/" + file, contents);
    out.data.push_back(file);
  }
  writeFileAtomically(directory + "/" + out.script, gnuplotScript(figure));
  return out;
}

void renderFigures(std::vector<RenderedFigure>& figures, int jobs, const ProgressLine& on_note) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t k = next++; k < figures.size(); k = next++) {
      RenderedFigure& f = figures[k];
      if (interruptRequested()) {  // Ctrl-C also ended the gnuplot running then: start no more
        f.error = "not rendered: interrupted";
        continue;
      }
      const std::string log = f.name + ".log";
      const int status = runGnuplot(f.directory, f.script, log);
      const std::filesystem::path dir(f.directory);
      f.rendered = status == 0 && std::filesystem::exists(dir / f.svg) && std::filesystem::exists(dir / f.png) &&
                   std::filesystem::file_size(dir / f.png) > 0;
      if (f.rendered) {
        std::error_code ec;
        std::filesystem::remove(dir / log, ec);  // nothing to say
      } else if (status == kGnuplotTimedOut) {
        f.error = "gnuplot did not finish within " + std::to_string(static_cast<int>(kGnuplotSeconds)) +
                  " s and was stopped; data and script are in " + f.directory;
      } else if (status == 127) {
        f.error = "gnuplot is not installed (Debian package gnuplot-nox); data and script are in " + f.directory;
      } else {
        f.error = "gnuplot failed (status " + std::to_string(status) + "): " + readTail((dir / log).string(), 400);
      }
    }
  };
  startWorkers(std::max(1, std::min<int>(jobs, static_cast<int>(figures.size()))), worker, on_note);
}

}  // namespace ejtune
