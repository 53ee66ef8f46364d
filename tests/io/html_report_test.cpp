// The viewer document (web/FORMAT.md) against closed forms and an independent energy, and its
// inlining into the embedded template.
#include "kanedyn/io/html_report.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kanedyn {
namespace {

using nlohmann::json;
const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(HtmlReport, PendulumFramesAreTheClosedFormPositionsOfTheRun) {
  const CompiledModel m = load(kExamples + "pendulum.yaml");
  const dynamics::Result r = simulate(m);
  const json doc = io::simulate_view(m, r, {});
  const auto& t = doc["frames"]["t"];
  const auto& P = doc["frames"]["points"]["P"];
  const auto& q1 = doc["signals"]["q1"];
  ASSERT_EQ(P.size(), 3 * t.size());
  ASSERT_GT(t.size(), 900u);  // 10 s every 0.01 s
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k) {
      EXPECT_GT(t[k].get<double>(), t[k - 1].get<double>());
    }
    const double q = q1[k];
    // P = l (sin q1, -cos q1, 0), l = 1: the tape and libm round differently by a few ulps.
    EXPECT_NEAR(P[3 * k].get<double>(), std::sin(q), 1e-14);
    EXPECT_NEAR(P[3 * k + 1].get<double>(), -std::cos(q), 1e-14);
    EXPECT_EQ(P[3 * k + 2].get<double>(), 0.0);
  }
  EXPECT_TRUE(doc["model"]["view"]["planar"].get<bool>());
  EXPECT_TRUE(doc["model"]["points"][0]["fixed"].get<bool>());  // O
  EXPECT_EQ(doc["model"]["points"][1]["from"], "O");
  EXPECT_EQ(doc["model"]["points"][1]["particle"]["mass"], 1.0);
  EXPECT_EQ(doc["events"].size(), r.events.size());
  EXPECT_EQ(doc["plot_signals"], json::array({"q1"}));
  EXPECT_THROW(io::simulate_view(m, r, {"nonesuch"}), Error);
}

TEST(HtmlReport, FourbarImpulseVelocitiesCarryTheSolvedKineticEnergy) {
  const CompiledModel m = load(kExamples + "fourbar.yaml");
  const kane::State state = file_state(m);
  const impulse::Result r = solve_impulse(m, state);
  const json doc = io::impulse_view(m, state, m.impulse(), r);
  ASSERT_EQ(doc["frames"]["t"].size(), 1u);
  // Independent of the mass matrix the solver used: T = sum over the particles of m |v|^2 / 2,
  // every mass 1 in this model.
  double before = 0, after = 0;
  for (const char* p : {"P1", "P2", "P3"}) {
    for (int i = 0; i < 3; ++i) {
      before += 0.5 * std::pow(doc["impulse"]["velocities"][p]["before"][i].get<double>(), 2);
      after += 0.5 * std::pow(doc["impulse"]["velocities"][p]["after"][i].get<double>(), 2);
    }
  }
  // Sums of a few O(1) products: rounding only.
  EXPECT_NEAR(before, r.kinetic_energy_before, 1e-12);
  EXPECT_NEAR(after, r.kinetic_energy_after, 1e-12);
  EXPECT_EQ(doc["impulse"]["energy"]["after"], r.kinetic_energy_after);
  // The impulse on P1 is lambda along the file's normal j (A = P1 receives +lambda n).
  const auto& P = doc["impulse"]["impulses"][0];
  EXPECT_EQ(P["point"], "P1");
  EXPECT_NEAR(P["P_N"][0].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(P["P_N"][1].get<double>(), r.impulses[0], 1e-15);
}

TEST(HtmlReport, InliningKeepsHostileNamesInsideTheScript) {
  const std::string evil = "</script><script>alert(1)</script><!-- $& \\u2028";
  const json doc = {{"format", "kanedyn-view"}, {"title", evil}, {"model", {{"name", evil}}}};
  const std::string page = io::view_page(doc);
  const std::string empty = io::view_page(nullptr);  // the template with `null` for the data
  EXPECT_EQ(count(page, "</script>"), count(empty, "</script>"));
  EXPECT_EQ(count(page, "<!--"), count(empty, "<!--"));
  EXPECT_EQ(count(page, "/*KANEDYN_DATA*/"), 0u);
  // The substituted text parses back to the document ("<\/" is JSON for "</").
  const std::string head = "window.KANEDYN = ";
  const std::size_t at = page.find(head) + head.size();
  const std::size_t end = page.find(";</script>", at);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(json::parse(page.substr(at, end - at)), doc);
}

}  // namespace
}  // namespace kanedyn
