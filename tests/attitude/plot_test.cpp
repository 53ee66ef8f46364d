// The gnuplot wrapper (io/plot): formats by extension, several panels and series, clear errors.
#include "kanedyn/io/plot.hpp"
#include "kanedyn/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace kanedyn::io;

namespace {
Figure two_panels() {
  Figure f;
  f.title = "test";
  f.columns = 2;
  Series a{"a's", {0, 1, 2}, {0, 1, 4}}, b{"b", {0, 1, 2}, {1, 1, std::nan("")}};
  f.panels = {Panel{"squares", "x", "y", {a, b}},
              Panel{"hist", "v", "n", {histogram("h", {0.1, 0.2, 0.9}, 2, 0, 1)}, PlotStyle::boxes}};
  return f;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(Plot, SvgAndPngByExtension) {
  const fs::path d = fs::temp_directory_path() / ("kanedyn-plot-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  write_plot(two_panels(), (d / "f.svg").string(), {"gnuplot", (d / "f.gp").string()});
  EXPECT_NE(slurp(d / "f.svg").find("<svg"), std::string::npos);
  const std::string script = slurp(d / "f.gp");
  EXPECT_NE(script.find("multiplot layout 1,2"), std::string::npos) << script;
  EXPECT_NE(script.find("'a''s'"), std::string::npos) << script;  // quotes survive
  write_plot(two_panels(), (d / "f.png").string());
  EXPECT_EQ(slurp(d / "f.png").substr(1, 3), "PNG");
  fs::remove_all(d);
}

TEST(Plot, Histogram) {
  const Series h = histogram("h", {0.1, 0.2, 0.9, 5, -1}, 2, 0, 1);  // out of range: clamped into the end bins
  EXPECT_EQ(h.x, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(h.y, (std::vector<double>{3, 2}));
}

TEST(Plot, ClearErrors) {
  try {
    write_plot(two_panels(), "out.svg", {"kanedyn-no-such-gnuplot", ""});
    FAIL();
  } catch (const kanedyn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'kanedyn-no-such-gnuplot' was not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_plot(two_panels(), "out.jpg"), kanedyn::Error);
}
