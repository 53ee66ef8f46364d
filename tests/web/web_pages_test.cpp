// The viewer pages the program writes, opened in headless Chromium (web/test/browser/kanedyn_pages.mjs):
// the scene's point positions at three sample times must equal the positions of the same run's
// configurations (the CSV's q, 17 digits) evaluated here by GiNaC substitution into the
// derivation — a route independent of the tapes the page was written from.
#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kSource = KANEDYN_SOURCE_DIR;

// Node, Chromium (KANEDYN_CHROMIUM, else the one CMake found) and web/node_modules, or why not. A
// missing tool is a failure, never a skip (tests/CMakeLists.txt; KANEDYN_REQUIRE_ALL_TESTS stops the
// configure first).
bool have_browser_tools(std::string& why) {
  if (!std::getenv("KANEDYN_CHROMIUM")) setenv("KANEDYN_CHROMIUM", KANEDYN_CHROMIUM_PATH, 1);  // for node
  const std::string chromium = std::getenv("KANEDYN_CHROMIUM");
  if (std::system("node --version > /dev/null 2>&1") != 0) why = "node not found (Debian: apt-get install nodejs)";
  else if (chromium.empty() || !fs::exists(chromium))
    why = "chromium not found ('" + chromium + "'; Debian: apt-get install chromium, or set KANEDYN_CHROMIUM)";
  else if (!fs::exists(kSource / "web/node_modules/puppeteer-core"))
    why = "web/node_modules missing (run npm ci in web/, or scripts/setup)";
  return why.empty();
}

void run(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

// Rows of a CSV written by `kanedyn simulate --csv`: t, q..., u..., ...
std::vector<std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// World positions of `points` at (q, t) by substitution into the derivation.
json positions(const kanedyn::CompiledModel& m, const std::vector<double>& q, double t,
               const std::vector<std::string>& points) {
  const auto& d = m.description();
  const auto& der = m.symbolic().derivation;
  GiNaC::exmap values{{d.time, t}};
  for (std::size_t i = 0; i < d.coordinates.size(); ++i) values[d.coordinates[i]] = q[i];
  for (std::size_t i = 0; i < d.parameters.size(); ++i) values[d.parameters[i]] = d.parameter_values[i];
  json out = json::object();
  for (const auto& name : points) {
    json p = json::array();
    for (const auto& c : der.points[static_cast<std::size_t>(d.point_index(name))].p_NoP_N)
      p.push_back(GiNaC::ex_to<GiNaC::numeric>(der.graph.inline_all(c).subs(values).evalf()).to_double());
    out[name] = p;
  }
  return out;
}

TEST(WebPages, FourbarImpactRimlessWheelAttitudeInChromium) {
  std::string why;
  ASSERT_TRUE(have_browser_tools(why)) << "the browser test cannot run: " << why;
  const fs::path out = fs::path(KANEDYN_CLI).parent_path().parent_path() / "web_pages";
  fs::create_directories(out);
  const std::string cli = KANEDYN_CLI;
  json pages = json::array();

  {  // The rimless wheel rolling down its slope: impacts of the spokes.
    const fs::path model = kSource / "examples/rimless_wheel.yaml";
    run(cli + " simulate " + model.string() + " --html " + (out / "rimless_wheel.html").string() + " --csv " +
        (out / "rimless_wheel.csv").string() + " --json > " + (out / "rimless_wheel.json").string());
    const auto m = kanedyn::load(model.string());
    const auto rows = read_csv(out / "rimless_wheel.csv");
    std::vector<std::string> names;
    for (const auto& p : m.description().points) names.push_back(p.name);
    json checks = json::array();
    const std::size_t nq = m.description().coordinates.size();
    for (std::size_t i : {std::size_t{0}, rows.size() / 3, rows.size() - 1}) {
      // A time repeated in the CSV (at an event) is shown by its last row: pick a unique one.
      while (i + 1 < rows.size() && rows[i + 1][0] == rows[i][0]) ++i;
      const std::vector<double> q(rows[i].begin() + 1, rows[i].begin() + 1 + static_cast<long>(nq));
      checks.push_back({{"t", rows[i][0]}, {"points", positions(m, q, rows[i][0], names)}});
    }
    std::ifstream js(out / "rimless_wheel.json");
    const json summary = json::parse(js);
    json events = json::array();
    for (const auto& e : summary["events"]) events.push_back({{"t", e["time"]}, {"name", e["name"]}});
    pages.push_back({{"name", "rimless_wheel"},
                     {"html", (out / "rimless_wheel.html").string()},
                     {"checks", checks},
                     {"events", events},
                     {"bodies", json::array({m.description().bodies[0].name})}});
  }
  {  // The four-bar impact: one instant.
    const fs::path model = kSource / "examples/fourbar.yaml";
    run(cli + " impulse " + model.string() + " --html " + (out / "fourbar.html").string() + " > /dev/null");
    const auto m = kanedyn::load(model.string());
    const kanedyn::kane::State state = kanedyn::file_state(m);
    std::vector<std::string> names;
    for (const auto& p : m.description().points) names.push_back(p.name);
    const std::vector<double> q(state.q.data(), state.q.data() + state.q.size());
    pages.push_back({{"name", "fourbar_impact"},
                     {"html", (out / "fourbar.html").string()},
                     {"checks", json::array({{{"t", state.t}, {"points", positions(m, q, state.t, names)}}})},
                     {"events", json::array()},
                     {"bodies", json::array()}});
  }
  {  // The attitude comparison: R_NB of each controller's body from the CSV's quaternion.
    const fs::path scenario = kSource / "examples/attitude/pd_vs_pi.yaml";
    run(cli + " attitude " + scenario.string() + " --html " + (out / "attitude.html").string() + " --csv " +
        (out / "attitude.csv").string() + " --json > " + (out / "attitude.json").string());
    std::ifstream csv(out / "attitude.csv");
    std::string line;
    std::getline(csv, line);
    std::map<std::string, std::vector<std::vector<double>>> rows;  // controller -> [t, eta, eps...]
    while (std::getline(csv, line)) {
      std::stringstream ss(line);
      std::string name, cell;
      std::getline(ss, name, ',');
      std::vector<double> row;
      while (row.size() < 5 && std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
      rows[name].push_back(row);
    }
    json rotations = json::array();
    for (const auto& [name, r] : rows)
      for (std::size_t i : {std::size_t{0}, r.size() / 7, r.size() / 2}) {
        const double e = r[i][1], x = r[i][2], y = r[i][3], z = r[i][4];
        // R_NB of the unit quaternion (e; x, y, z), written out (Kane, Likins & Levinson 1983, Eq. 1.3.4).
        // Halfway to the next sample: the page shows sample i there, whatever the CSV's 12 digits
        // did to the time.
        rotations.push_back({{"t", (r[i][0] + r[i + 1][0]) / 2},
                             {"controller", name},
                             {"R_NB",
                              {e * e + x * x - y * y - z * z, 2 * (x * y - e * z), 2 * (x * z + e * y),
                               2 * (x * y + e * z), e * e - x * x + y * y - z * z, 2 * (y * z - e * x),
                               2 * (x * z - e * y), 2 * (y * z + e * x), e * e - x * x - y * y + z * z}}});
      }
    std::ifstream js(out / "attitude.json");
    const json summary = json::parse(js);
    json events = json::array(), controllers = json::array();
    for (const auto& c : summary["runs"]) {
      controllers.push_back(c["name"]);
      if (!c["settling_time"].is_null())
        events.push_back({{"t", c["settling_time"]}, {"name", c["name"].get<std::string>() + " settles"}});
    }
    pages.push_back({{"name", "attitude"},
                     {"html", (out / "attitude.html").string()},
                     {"rotations", rotations},
                     {"events", events},
                     {"bodies", controllers}});
  }
  {  // Load time and frame rate of a 10 000-sample run (reported by the script, not asserted).
    std::ifstream in(kSource / "examples/rimless_wheel.yaml");
    std::string yaml(std::istreambuf_iterator<char>(in), {});
    const std::string from = "output: 0.01", to = "output: 0.003";  // 30 s in 10 000 intervals
    ASSERT_NE(yaml.find(from), std::string::npos);
    yaml.replace(yaml.find(from), from.size(), to);
    std::ofstream(out / "rimless_wheel_10000.yaml") << yaml;
    run(cli + " simulate " + (out / "rimless_wheel_10000.yaml").string() + " --html " +
        (out / "rimless_wheel_10000.html").string() + " > /dev/null");
    pages.push_back({{"name", "rimless_wheel_10000"},
                     {"html", (out / "rimless_wheel_10000.html").string()},
                     {"timing_only", true}});
  }
  std::ofstream(out / "manifest.json") << pages.dump(1);
  run("node " + (kSource / "web/test/browser/kanedyn_pages.mjs").string() + " " + (out / "manifest.json").string());
}

}  // namespace
