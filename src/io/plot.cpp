#include "kanedyn/io/plot.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/error.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace kanedyn::io {

namespace fs = std::filesystem;

namespace {
// gnuplot single-quoted string: a quote is written twice.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
const char* style_name(PlotStyle s) {
  switch (s) {
    case PlotStyle::points:
      return "points pt 7 ps 0.4";
    case PlotStyle::steps:
      return "steps";
    case PlotStyle::boxes:
      return "boxes";
    case PlotStyle::lines:
      break;
  }
  return "lines lw 1.5";
}
std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() / ("kanedyn-plot-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
}  // namespace

void check_plot_path(const std::string& output) {
  const std::string ext = fs::path(output).extension().string();
  if (ext != ".svg" && ext != ".png")
    throw Error("plot file '" + output + "' must end in .svg or .png (the extension selects the format)");
}

void write_plot(const Figure& fig, const std::string& output, const PlotOptions& options) {
  check_plot_path(output);
  const std::string ext = fs::path(output).extension().string();
  const int rows = (static_cast<int>(fig.panels.size()) + fig.columns - 1) / std::max(1, fig.columns);
  const int width = fig.width > 0 ? fig.width : 560 * fig.columns;
  const int height = fig.height > 0 ? fig.height : 320 * std::max(1, rows) + (fig.title.empty() ? 0 : 30);

  TempDir dir;
  std::ostringstream gp;
  gp << (ext == ".svg" ? "set terminal svg dynamic enhanced font 'sans,10' size "
                       : "set terminal pngcairo enhanced font 'sans,10' size ")
     << width << "," << height << "\n";
  gp << "set output " << quoted(fs::absolute(output).string()) << "\n";
  gp << "set format y '%g'\nset grid\nset key top right\nset datafile missing 'NaN'\nset style fill solid 0.5\n";
  gp << "set multiplot layout " << std::max(1, rows) << "," << std::max(1, fig.columns);
  if (!fig.title.empty()) gp << " title " << quoted(fig.title) << " font 'sans,12'";
  gp << "\n";
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const Panel& panel = fig.panels[p];
    gp << "set title " << quoted(panel.title) << "\nset xlabel " << quoted(panel.x_label) << "\nset ylabel "
       << quoted(panel.y_label) << "\n"
       << (panel.log_y ? "set logscale y\n" : "unset logscale y\n");
    std::vector<std::string> terms;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      KANEDYN_THROW_UNLESS(series.x.size() == series.y.size(), "series '", series.label, "': x and y lengths differ");
      if (series.x.empty()) continue;
      const fs::path data = dir.path / ("p" + std::to_string(p) + "s" + std::to_string(s) + ".dat");
      std::ofstream out(data);
      out << std::setprecision(10);
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        out << series.x[i] << " ";
        if (std::isfinite(series.y[i])) out << series.y[i] << "\n";
        else out << "NaN\n";
      }
      terms.push_back(quoted(data.string()) + " using 1:2 with " + style_name(panel.style) + " title " +
                      quoted(series.label));
    }
    if (terms.empty()) {
      gp << "set label 1 'no data' at graph 0.5, graph 0.5 center\nplot [0:1][0:1] 2 notitle\nunset label 1\n";
      continue;
    }
    gp << "plot ";
    for (std::size_t i = 0; i < terms.size(); ++i) gp << (i ? ", \\\n     " : "") << terms[i];
    gp << "\n";
  }
  gp << "unset multiplot\nset output\n";
  const fs::path script = dir.path / "plot.gp";
  std::ofstream(script) << gp.str();
  if (!options.keep_script.empty()) std::ofstream(options.keep_script) << gp.str();

  const fs::path err = dir.path / "stderr.txt";
  const std::string cmd =
      shell_quoted(options.gnuplot) + " " + shell_quoted(script.string()) + " 2> " + shell_quoted(err.string());
  const int status = std::system(cmd.c_str());
  const int code = status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 127)
    throw Error("cannot make the plot '" + output + "': the program '" + options.gnuplot +
                "' was not found; install gnuplot (Debian: apt-get install gnuplot-nox) or omit the plot option");
  if (code != 0)
    throw Error("gnuplot failed making '" + output + "' (exit " + std::to_string(code) + "): " + read_all(err));
}

Series histogram(const std::string& label, const std::vector<double>& values, int bins, double lo, double hi) {
  KANEDYN_THROW_UNLESS(bins > 0 && hi > lo, "bins ", bins, " range ", lo, " ", hi);
  Series s{label, std::vector<double>(bins), std::vector<double>(bins, 0.0)};
  const double w = (hi - lo) / bins;
  for (int i = 0; i < bins; ++i) s.x[i] = lo + (i + 0.5) * w;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int i = std::clamp(static_cast<int>(std::floor((v - lo) / w)), 0, bins - 1);
    s.y[i] += 1;
  }
  return s;
}

}  // namespace kanedyn::io
