// End to end: the kanedyn program on scenario files.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;

namespace {
struct Result {
  int code;
  std::string out, err;
};
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("kanedyn-attitude-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
Result run(const std::string& args) {
  const fs::path d = temp_dir();
  const std::string cmd =
      std::string(KANEDYN_CLI) + " " + args + " > " + (d / "out").string() + " 2> " + (d / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(d / "out"), slurp(d / "err")};
}
std::string write(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}
const std::string kExample = std::string(KANEDYN_SOURCE_DIR) + "/examples/attitude/pd_vs_pi.yaml";
}  // namespace

TEST(AttitudeCli, ExampleJson) {
  const Result r = run("attitude " + kExample + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  const auto& pd = j["runs"][0];
  const auto& pi = j["runs"][1];
  EXPECT_EQ(pd["name"], "vfpd");
  EXPECT_EQ(pi["type"], "velocity-free-pi");
  for (const char* key : {"final", "steady_state_error_deg", "settling_time", "peak_torque", "inertia_bound",
                          "lyapunov_nonincreasing", "eigenvalues"})
    EXPECT_TRUE(pi.contains(key)) << key;
  EXPECT_DOUBLE_EQ(pi["final"]["time"].get<double>(), 300);
  EXPECT_EQ(pi["final"]["quaternion"].size(), 4u);
  EXPECT_EQ(pi["eigenvalues"].size(), 12u);
  EXPECT_EQ(pd["eigenvalues"].size(), 9u);
  EXPECT_NEAR(pi["inertia_bound"].get<double>(), 51.975, 1e-9);
  EXPECT_NEAR(pi["inertia_bound_bisection"].get<double>(), 51.975, 51.975 * 1e-6);
  EXPECT_TRUE(pd["inertia_bound"].is_null());
  EXPECT_TRUE(pi["lyapunov_nonincreasing"].is_null());
  EXPECT_TRUE(pd["lyapunov_nonincreasing"].is_boolean());
  // The velocity-free PD keeps |ε*| = |d| / kp, i.e. a principal angle 2 asin(|d| / kp) with
  // |d| = √50 mN m: 0.8103°. The PI removes it.
  const double expected = 2 * std::asin(std::sqrt(50.0) * 1e-3) * 180 / std::numbers::pi;
  EXPECT_NEAR(pd["steady_state_error_deg"].get<double>(), expected, 1e-3 * expected);
  EXPECT_LT(pi["steady_state_error_deg"].get<double>(), 1e-2 * expected);
  EXPECT_TRUE(r.err.empty()) << r.err;  // within the bound: no warning
}

TEST(AttitudeCli, TableCsvAndPlot) {
  const fs::path d = temp_dir();
  const Result r =
      run("attitude " + kExample + " --csv " + (d / "h.csv").string() + " --plot " + (d / "h.svg").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("velocity-free-pi"), std::string::npos);
  EXPECT_NE(r.out.find("J_max = 51.975"), std::string::npos) << r.out;
  const std::string csv = slurp(d / "h.csv");
  EXPECT_EQ(csv.rfind("controller,t,eta,eps1", 0), 0u);
  EXPECT_NE(csv.find("\nvfpi,300,"), std::string::npos);
  EXPECT_NE(slurp(d / "h.svg").find("<svg"), std::string::npos);
}

TEST(AttitudeCli, WarnsOutsideTheInertiaBound) {
  const std::string f =
      write("heavy.yaml",
            "kanedyn: 1\nattitude:\n  inertia: [60, 55, 50]\n  initial: {axis: [1, 0, 0], angle: 0.1}\n"
            "  duration: 20\n  step: 0.05\n  controllers:\n"
            "    - {name: pi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}\n"
            "    - {name: pd, type: velocity-free-pd, kp: 1, kd: 10, a: 1, b: 1}\n");
  const Result r = run("attitude " + f + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: controller 'pi'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("J_max = 51.975"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("'pd'"), std::string::npos) << r.err;  // law 3 has no bound
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"][0]["within_inertia_bound"], false);
  // No disturbance: V of the velocity-free PD is a Lyapunov function and the check says so.
  EXPECT_EQ(j["runs"][1]["lyapunov_nonincreasing"], true);
}

TEST(AttitudeCli, BadInputIsAnErrorWithLocation) {
  const std::string f = write("bad.yaml",
                              "kanedyn: 1\nattitude:\n  inertia: [1, 2, 3]\n  duration: 10\n  controllers:\n"
                              "    - {name: c, type: velocity-free-pi, kp: 1, kd: 10, ki: 9, a: 1, b: 1}\n");
  const Result r = run("attitude " + f);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.yaml:6:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ki = 9"), std::string::npos) << r.err;
  const Result missing = run("attitude /nonexistent/scenario.yaml");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("cannot open scenario file"), std::string::npos) << missing.err;
  const Result both = run("attitude " + kExample + " --monte-carlo 2 --csv x.csv");
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.err.find("--csv"), std::string::npos) << both.err;
  EXPECT_EQ(both.err.find("monte carlo"), std::string::npos) << "checked before running: " << both.err;
  const Result ext = run("attitude " + kExample + " --plot out.pdf");
  EXPECT_EQ(ext.code, 1);
  EXPECT_NE(ext.err.find(".svg or .png"), std::string::npos) << ext.err;
  EXPECT_TRUE(ext.out.empty()) << "checked before running: " << ext.out;
}

TEST(AttitudeCli, MonteCarlo) {
  const fs::path d = temp_dir();
  const Result r = run("attitude " + kExample + " --monte-carlo 8 --seed 3 --json --plot " + (d / "mc.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["monte_carlo"];
  EXPECT_EQ(j["runs"], 8);
  EXPECT_EQ(j["seed"], 3);
  ASSERT_EQ(j["controllers"].size(), 2u);
  EXPECT_EQ(j["controllers"][1]["runs"], 8);
  EXPECT_NE(r.err.find("8/8"), std::string::npos) << r.err;  // progress on stderr
  EXPECT_GT(fs::file_size(d / "mc.png"), 1000u);
  // Same seed, same statistics.
  const Result again = run("attitude " + kExample + " --monte-carlo 8 --seed 3 --json");
  EXPECT_EQ(nlohmann::json::parse(again.out)["monte_carlo"], j);
}

TEST(AttitudeCli, DesignTextJsonAndCheck) {
  const std::string spec = std::string(KANEDYN_SOURCE_DIR) + "/examples/attitude/design.yaml";
  const Result text = run("attitude design " + spec);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("type: velocity-free-pi-bounded"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("slowest time constant"), std::string::npos) << text.out;
  const Result r = run("attitude design " + spec + " --json --monte-carlo 6 --seed 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "velocity-free-pi-bounded");
  for (const char* key : {"kp", "kd", "ki", "a", "b", "xi_max"}) EXPECT_GT(j["gains"][key].get<double>(), 0) << key;
  // The stated margin is the design's: largest moment / J_max = 0.9 (the spec's).
  EXPECT_NEAR(j["margin"].get<double>(), 0.9, 1e-9);
  EXPECT_NEAR(j["ki_max"].get<double>(), j["ki_max_bisection"].get<double>(), 1e-9 * j["ki_max"].get<double>());
  EXPECT_EQ(j["check"]["runs"], 6);
  EXPECT_EQ(j["check"]["passed"], true);
  EXPECT_NE(r.err.find("6/6"), std::string::npos) << r.err;  // progress on stderr
}

TEST(AttitudeCli, DesignErrors) {
  const std::string f = write("spec.yaml",
                              "kanedyn: 1\ndesign:\n  principal_moments: [10, 46.8]\n  disturbance: 0.005\n"
                              "  torque_limit: 1\n  settling_time: [1500]\n");
  const Result r = run("attitude design " + f);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("spec.yaml:6:18:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("settling_time"), std::string::npos) << r.err;
  const Result missing = run("attitude design /nonexistent/spec.yaml");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("cannot open design file"), std::string::npos) << missing.err;
  const Result none = run("attitude");
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.err.find("scenario"), std::string::npos) << none.err;
}

TEST(AttitudeCli, SampledScenarioAndTheBoundedIntegratorWarning) {
  // 10 Hz, 5 arcsec; law 5 with ki xi_max / 2 = 0.005 N m below |d| = 7.07 mN m: warned.
  const std::string f =
      write("sampled.yaml",
            "kanedyn: 1\nattitude:\n  inertia: [20, 17, 15]\n  initial: {axis: [1, 0, 0], angle: 0.1}\n"
            "  disturbance: {constant: [0.005, -0.003, 0.004]}\n"
            "  duration: 50\n  step: 0.05\n  sampling: {rate: 10, noise_arcsec: 5, seed: 3}\n  controllers:\n"
            "    - {name: aw, type: velocity-free-pi-bounded, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1, xi_max: 0.2}\n");
  const Result r = run("attitude " + f + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("cannot cancel"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sampling"]["rate"], 10);
  EXPECT_NEAR(j["sampling"]["noise_arcsec"].get<double>(), 5, 1e-12);
  const auto& s = j["runs"][0]["sampled"];
  EXPECT_EQ(s["stable"], true);
  // The sampled bound at 10 Hz: 53.99 kg m², above the continuous 51.975 (tests/attitude/sampled_test.cpp).
  EXPECT_NEAR(s["inertia_interval"]["upper"].get<double>(), 53.99, 0.01);
  EXPECT_GT(s["noise_rms_deg"].get<double>(), 0);
  const Result table = run("attitude " + f);
  EXPECT_NE(table.out.find("sampled at 10 Hz"), std::string::npos) << table.out;
  // The Monte Carlo reports the sampling, the noise, the saturation and the unwinding.
  const std::string g = write("sampled_mc.yaml", slurp(f) + "  saturation: 0.5\n");
  const Result mc = run("attitude " + g + " --monte-carlo 2 --json");
  ASSERT_EQ(mc.code, 0) << mc.err;
  const auto m = nlohmann::json::parse(mc.out)["monte_carlo"];
  EXPECT_EQ(m["sampling"]["rate"], 10);
  EXPECT_EQ(m["torque_limit"], nlohmann::json({0.5, 0.5, 0.5}));
  EXPECT_TRUE(m["controllers"][0]["unwinding"].contains("unwound"));
  const Result mc_table = run("attitude " + g + " --monte-carlo 2");
  EXPECT_NE(mc_table.out.find("saturated at +-0.5 N m"), std::string::npos) << mc_table.out;
  EXPECT_NE(mc_table.out.find("attitude noise 5 arcsec"), std::string::npos) << mc_table.out;
  EXPECT_NE(table.out.find("sampled loop (ZOH)"), std::string::npos) << table.out;
}

TEST(AttitudeCli, DesignKeepingThePdPartReproducesTheExamplesKiMax) {
  // kp = 1, kd = 10, a = b = 1 at λ = 20.7: ki_max = 0.133215 (closed form by hand in
  // design_test.cpp), and the command's bisection agrees; the check passes at margin 0.9.
  const Result r = run("attitude design " + std::string(KANEDYN_SOURCE_DIR) +
                       "/examples/attitude/design_pd.yaml --json --monte-carlo 4");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["ki_max"].get<double>(), 0.133215, 1e-6);
  EXPECT_NEAR(j["ki_max_bisection"].get<double>(), j["ki_max"].get<double>(), 1e-9);
  EXPECT_EQ(j["gains"]["kp"], 1);
  EXPECT_EQ(j["gains"]["kd"], 10);
  EXPECT_NEAR(j["margin"].get<double>(), 0.9, 1e-9);
  EXPECT_LT(j["gains"]["ki"].get<double>(), j["ki_max"].get<double>());
  EXPECT_EQ(j["check"]["passed"], true);
}
