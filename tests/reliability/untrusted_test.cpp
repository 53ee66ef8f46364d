// The untrusted-input corpus (tests/data/untrusted, issue 30): a hostile model file must never run
// code. Each reproducer is run through the built program (or the library) and what it used to do
// (a command run by gnuplot, C++ run from a generated header, a file overwritten through a
// planted symlink, a name half accepted) is checked not to happen.
#include "../support/run_cli.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/plot.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

namespace fs = std::filesystem;
using kanedyn::testing_support::run_cli;
using kanedyn::testing_support::run_shell;

const std::string kData = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/untrusted/";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A fresh folder for one test, removed afterwards.
struct Scratch {
  fs::path path;
  explicit Scratch(const std::string& name) {
    std::string pattern = (fs::temp_directory_path() / ("kanedyn-untrusted-" + name + "-XXXXXX")).string();
    EXPECT_NE(::mkdtemp(pattern.data()), nullptr);
    path = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Runs `command` in a shell inside `dir`; exit status and merged output.
kanedyn::testing_support::CliRun shell_in(const fs::path& dir, const std::string& command) {
  return run_shell("cd '" + dir.string() + "' && " + command);
}

TEST(Untrusted, PlotOfANameWithNewlinesRunsNoGnuplotCommand) {
  Scratch dir("plot");
  const auto r =
      shell_in(dir.path, std::string(KANEDYN_CLI) + " simulate " + kData + "plot_name_newline.yaml --plot out.svg");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir.path / "out.svg")) << r.out;
  EXPECT_FALSE(fs::exists(dir.path / "pwned.txt")) << "gnuplot ran the model name's system command";
  // The title is drawn, its newlines as the text \x0a (the `system` line is part of the title).
  EXPECT_NE(read(dir.path / "out.svg").find("system"), std::string::npos);
}

TEST(Untrusted, LatexEquationsKeepTheNameOnItsCommentLine) {
  const auto r = run_cli("equations --latex " + kData + "plot_name_newline.yaml");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.rfind("% pendulum\\x0asystem \"echo gnuplot ran", 0), 0u) << r.out.substr(0, 200);
  EXPECT_EQ(r.out.find("\nsystem"), std::string::npos);
}

TEST(Untrusted, CodegenHeaderOfANameWithNewlinesRunsNoCode) {
  Scratch dir("codegen");
  const auto gen =
      run_cli("codegen " + kData + "codegen_name_newline.yaml --name fb -o " + (dir.path / "cg.hpp").string());
  ASSERT_EQ(gen.status, 0) << gen.out;
  const std::string header = read(dir.path / "cg.hpp");
  // The name stays inside the first comment line: the header's second line is the usual one.
  const std::string first = header.substr(0, header.find('\n'));
  EXPECT_NE(first.find("(Four-bar\\x0a#include <cstdlib>\\x0astatic int injected_by_model_name"), std::string::npos)
      << first;
  EXPECT_EQ(header.compare(first.size() + 1, 12, "// Do not ed"), 0) << header.substr(0, 400);
  std::ofstream(dir.path / "main.cpp") << "#include \"cg.hpp\"\nint main() { return fb::Model::nq == 4 ? 0 : 1; }\n";
  const auto build = shell_in(dir.path, std::string(KANEDYN_CXX) + " -std=c++17 -I" + KANEDYN_SOURCE_DIR +
                                            "/include -I" + KANEDYN_EIGEN_INCLUDE + " main.cpp -o main");
  ASSERT_EQ(build.status, 0) << build.out;
  const auto run = shell_in(dir.path, "./main");
  EXPECT_EQ(run.status, 0) << run.out;
  EXPECT_EQ(run.out.find("code from the model name ran"), std::string::npos) << run.out;
  EXPECT_EQ(run.out, "");
}

TEST(Untrusted, AnImpactNameWithNewlinesIsRefusedAtItsLine) {
  const auto r = run_cli("codegen " + kData + "codegen_impact_name_newline.yaml --name fb -o /dev/null");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("codegen_impact_name_newline.yaml:39:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("impact name 'R*\\x2f\\x0a#error injected from an impact name\\x0a/*' is not allowed: expected "
                       "an ASCII letter, digit or _ followed by letters, digits and _ . : + -"),
            std::string::npos)
      << r.out;
}

TEST(Untrusted, PlotFollowsNoSymlinkPlantedInTheTemporaryFolder) {
  const auto r = run_shell("KANEDYN=" + std::string(KANEDYN_CLI) + " MODEL=" + KANEDYN_SOURCE_DIR +
                           "/examples/pendulum.yaml sh " + kData + "plot_tmpdir_symlink.sh");
  const std::string& out = r.out;
  ASSERT_EQ(r.status, 0) << out;
  EXPECT_NE(out.find("kanedyn rc=0\n--- precious.txt now:\nprecious contents\n"), std::string::npos) << out;
  // Only the planted folder is left; kanedyn's own (mkdtemp) folder is removed after the run.
  const std::size_t left = out.find("--- left in TMPDIR:\n");
  ASSERT_NE(left, std::string::npos) << out;
  const std::string rest = out.substr(left + 20);
  EXPECT_EQ(rest.find("kanedyn-plot-"), rest.rfind("kanedyn-plot-")) << out;
  EXPECT_NE(out.find("--- plot written"), std::string::npos) << out;
}

// write_plot's folder, seen from the program it runs: mode 0700, and gone afterwards.
TEST(Untrusted, PlotFolderIsPrivateAndRemoved) {
  Scratch dir("fake-gnuplot");
  const fs::path fake = dir.path / "gnuplot", record = dir.path / "record";
  std::ofstream(fake) << "#!/bin/sh\nd=$(dirname \"$1\")\nstat -c '%a' \"$d\" > '" << record.string()
                      << "'\necho \"$d\" >> '" << record.string() << "'\n";
  fs::permissions(fake, fs::perms::owner_all);
  kanedyn::io::Figure fig;
  fig.title = "t";
  fig.panels.push_back({"p", "x", "y", {{"s", {0, 1}, {0, 1}}}});
  kanedyn::io::PlotOptions options;
  options.gnuplot = fake.string();
  kanedyn::io::write_plot(fig, (dir.path / "out.svg").string(), options);
  std::ifstream in(record);
  std::string mode, folder;
  std::getline(in, mode);
  std::getline(in, folder);
  EXPECT_EQ(mode, "700");
  EXPECT_NE(folder.find("kanedyn-plot-"), std::string::npos) << folder;
  EXPECT_FALSE(fs::exists(folder)) << folder;
}

TEST(Untrusted, APlotFileNameWithAControlCharacterIsRefused) {
  try {
    kanedyn::io::check_plot_path("a\nb.svg");
    FAIL() << "no error";
  } catch (const kanedyn::Error& e) {
    EXPECT_EQ(std::string(e.what()), "error: plot file 'a\\x0ab.svg' has a control character in its name");
  }
}

struct NameCase {
  const char* file;
  const char* shown;  // the name as the message shows it
};
class NonIdentifier : public ::testing::TestWithParam<NameCase> {};

TEST_P(NonIdentifier, IsRefusedAtItsDeclaration) {
  const NameCase& c = GetParam();
  const auto r = run_cli("impulse " + kData + c.file);
  EXPECT_EQ(r.status, 1) << r.out;
  const std::string want = std::string(c.file) + ":4:";
  EXPECT_NE(r.out.find(want), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::string("coordinate name '") + c.shown +
                       "' is not allowed: expected an ASCII letter or _ followed by letters, digits and _ "
                       "(docs/model-format.md, Names)"),
            std::string::npos)
      << r.out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, NonIdentifier,
                         ::testing::Values(NameCase{"name_greek.yaml", "\\xce\\xb8"},
                                           NameCase{"name_unicode.yaml", "\\xce\\xb8\\xe2\\x82\\x81"},
                                           NameCase{"name_emoji.yaml", "q\\xf0\\x9f\\x98\\x80"},
                                           NameCase{"name_rtl.yaml", "q\\xe2\\x80\\xaeevil"},
                                           NameCase{"name_dot.yaml", "q.1"}, NameCase{"name_digits.yaml", "1q"}));

TEST(Untrusted, FreeTextMustBeUtf8) {
  const std::string yaml = "kanedyn: 1\nname: bad \xff byte\ncoordinates: [q1]\n";  // a raw byte 0xff
  try {
    (void)kanedyn::io::load_model_from_string(yaml, "m.yaml");
    FAIL() << "no error";
  } catch (const kanedyn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:2:7: error: the model's name is not valid UTF-8 text"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
