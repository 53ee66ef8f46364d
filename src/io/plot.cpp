#include "kanedyn/io/plot.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/io/escape.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace kanedyn::io {

namespace fs = std::filesystem;

namespace {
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
// The script and the data go to a fresh private folder (mkdtemp: a new name, mode 0700) and every
// file there is created new, never through a symlink: a predictable name in a shared $TMPDIR let
// another local user plant a symlink that --plot followed, or edit the script before gnuplot ran
// it (gnuplot's `system` runs shell commands).
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "kanedyn-plot-XXXXXX").string();
    if (has_control(pattern))  // gnuplot's quoted path would have to escape it, naming another file
      throw Error("the temporary folder '" + printable(pattern) +
                  "' has a control character in its name; set TMPDIR to another folder");
    if (::mkdtemp(pattern.data()) == nullptr)
      throw Error("cannot make a temporary folder for the plot (" + pattern + "): " + std::strerror(errno) +
                  "; set TMPDIR to a writable folder");
    path = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);  // removes a symlink found there, not what it points to
  }
  // Creates the file `name` in the folder: it must not exist, and a symlink is not followed.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path / name;
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) throw Error("cannot create the plot's temporary file '" + file.string() + "': " + std::strerror(errno));
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw Error("cannot write the plot's temporary file '" + file.string() + "': " + why);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) throw Error("cannot write the plot's temporary file '" + file.string() + "'");
    return file;
  }
};
}  // namespace

void check_plot_path(const std::string& output) {
  const std::string ext = fs::path(output).extension().string();
  if (ext != ".svg" && ext != ".png")
    throw Error("plot file '" + printable(output) + "' must end in .svg or .png (the extension selects the format)");
  // gnuplot's quoted string would have to escape it, naming another file.
  if (has_control(output)) throw Error("plot file '" + printable(output) + "' has a control character in its name");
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
  gp << "set output " << gnuplot_quoted(fs::absolute(output).string()) << "\n";
  gp << "set format y '%g'\nset grid\nset key top right\nset datafile missing 'NaN'\nset style fill solid 0.5\n";
  gp << "set multiplot layout " << std::max(1, rows) << "," << std::max(1, fig.columns);
  if (!fig.title.empty()) gp << " title " << gnuplot_quoted(fig.title) << " font 'sans,12'";
  gp << "\n";
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const Panel& panel = fig.panels[p];
    gp << "set title " << gnuplot_quoted(panel.title) << "\nset xlabel " << gnuplot_quoted(panel.x_label)
       << "\nset ylabel " << gnuplot_quoted(panel.y_label) << "\n"
       << (panel.log_y ? "set logscale y\n" : "unset logscale y\n");
    std::vector<std::string> terms;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      KANEDYN_THROW_UNLESS(series.x.size() == series.y.size(), "series '", series.label, "': x and y lengths differ");
      if (series.x.empty()) continue;
      std::ostringstream out;
      out << std::setprecision(10);
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        out << series.x[i] << " ";
        if (std::isfinite(series.y[i])) out << series.y[i] << "\n";
        else out << "NaN\n";
      }
      const fs::path data = dir.write("p" + std::to_string(p) + "s" + std::to_string(s) + ".dat", out.str());
      terms.push_back(gnuplot_quoted(data.string()) + " using 1:2 with " + style_name(panel.style) + " title " +
                      gnuplot_quoted(series.label));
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
  const fs::path script = dir.write("plot.gp", gp.str());
  if (!options.keep_script.empty()) std::ofstream(options.keep_script) << gp.str();

  const fs::path err = dir.write("stderr.txt", "");  // made here, so that the shell appends to our file
  const std::string cmd =
      shell_quoted(options.gnuplot) + " " + shell_quoted(script.string()) + " 2>> " + shell_quoted(err.string());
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
