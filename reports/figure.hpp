// A figure as a user can restyle it: its data files and a gnuplot script kept side by side, and
// the SVG and PNG that gnuplot renders from them (`gnuplot NAME.gp` in that directory redoes
// both). Rendering needs the `gnuplot` program (Debian gnuplot-nox); without it the data and the
// script are still written and the figure says why it was not rendered.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/progress_line.hpp"

namespace ejtune {

struct Figure {
  std::string name;     ///< file stem: NAME.gp, NAME.svg, NAME.png
  std::string caption;  ///< one sentence for the page
  /// Data files the script reads, as (file name, contents); names are relative to the figure's
  /// directory, e.g. {"NAME.dat", "..."}.
  std::vector<std::pair<std::string, std::string>> data;
  /// Gnuplot commands that draw the figure once (may use multiplot). Terminal and output are
  /// set around them, once for SVG and once for PNG.
  std::string body;
  int width = 900, height = 520;  ///< pixels
};

/// What was written for a figure, with paths relative to its directory.
struct RenderedFigure {
  std::string name, caption;
  std::string directory;             ///< where the files are
  std::string script, svg, png;      ///< file names
  std::vector<std::string> data;     ///< data file names
  bool rendered = false;             ///< SVG and PNG exist
  std::string error;                 ///< why not, when not rendered
};

/// Writes the figure's data and script into `directory`. Does not run gnuplot.
RenderedFigure writeFigure(const std::string& directory, const Figure& figure);

/// Runs gnuplot on each written figure, `jobs` at a time; fills rendered/error. Fewer threads than
/// `jobs` (a process limit) is said to `on_note`, when set.
void renderFigures(std::vector<RenderedFigure>& figures, int jobs = 2, const ProgressLine& on_note = {});

/// The complete script for a figure (terminal loop around the body).
std::string gnuplotScript(const Figure& figure);

/// Quotes text for a gnuplot single-quoted string.
std::string gnuplotQuote(const std::string& text);

/// Shared look of every figure: colours of joints 1..N, grid, key placement.
std::string gnuplotStyle();

}  // namespace ejtune
