// A small gnuplot wrapper: figures of one or more panels, each with overlaid (x, y) series.
// write_plot writes the data and a script to a temporary folder, runs gnuplot, and produces SVG
// or PNG according to the output's extension.
#pragma once

#include <string>
#include <vector>

namespace kanedyn::io {

struct Series {
  std::string label;
  std::vector<double> x, y;  // same length; non-finite y values leave a gap
};

enum class PlotStyle { lines, points, steps, boxes };  // boxes: histogram bars centred on x

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  PlotStyle style = PlotStyle::lines;
  bool log_y = false;
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 1;  // panels fill rows of this many
  int width = 0;    // pixels; 0: 560 per column
  int height = 0;   // pixels; 0: 320 per row
};

struct PlotOptions {
  std::string gnuplot = "gnuplot";  // program to run
  std::string keep_script;          // if not empty, a copy of the gnuplot script goes there
};

// Throws kanedyn::Error unless `output` ends in .svg or .png (call it before long work).
void check_plot_path(const std::string& output);

// Throws kanedyn::Error for an output that is not .svg/.png, when gnuplot is not installed (with
// the package to install), or when gnuplot fails (with its message).
void write_plot(const Figure& figure, const std::string& output, const PlotOptions& options = {});

// Equal-width histogram of `values`: bin centres (x) and counts (y).
Series histogram(const std::string& label, const std::vector<double>& values, int bins, double lo, double hi);

}  // namespace kanedyn::io
