#include "reports/figure.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "model/output_file.hpp"
#include "reports/interrupt.hpp"
#include "reports/workers.hpp"

namespace ejtune {
namespace {

// Runs `gnuplot script` with `directory` as the working directory, stderr into log.
// Returns gnuplot's exit status, or −1 when it could not be started.
int runGnuplot(const std::string& directory, const std::string& script, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    // Ctrl-C to the process group can land between fork and exec, in the child's copy of the
    // handler: the child must then not start gnuplot (the parent stops rendering). After the
    // reset a later Ctrl-C ends gnuplot by default, as it ends the parent's wait.
    std::signal(SIGINT, SIG_DFL);
    if (interruptRequested()) _exit(130);
    if (chdir(directory.c_str()) != 0) _exit(126);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const int null_in = open("/dev/null", O_RDONLY);
    if (null_in >= 0) dup2(null_in, 0);
    execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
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

void renderFigures(std::vector<RenderedFigure>& figures, int jobs) {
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
      } else if (status == 127) {
        f.error = "gnuplot is not installed (Debian package gnuplot-nox); data and script are in " + f.directory;
      } else {
        f.error = "gnuplot failed (status " + std::to_string(status) + "): " + readTail((dir / log).string(), 400);
      }
    }
  };
  startWorkers(std::max(1, std::min<int>(jobs, static_cast<int>(figures.size()))), worker);
}

}  // namespace ejtune
