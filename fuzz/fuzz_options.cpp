// libFuzzer target: the command-line value parsers: --set NAME=VALUE, --vary NAME=FROM:TO:COUNT
// and --over NAME=FROM:TO (with the variable looked up in the four-bar), and an optimize
// objective compiled against the four-bar's impulse problem.
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/objective.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

#ifndef KANEDYN_SOURCE_DIR
#error "KANEDYN_SOURCE_DIR must name the source tree (the four-bar example)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const kanedyn::DesignStudy study =
      kanedyn::design_study(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)kanedyn::io::parse_overrides({text});
  } catch (const kanedyn::Error&) {
  }
  for (bool with_count : {true, false}) try {
      const auto range = kanedyn::sensitivity::parse_range(text, "--vary", with_count);
      (void)kanedyn::sensitivity::state_variable(study.system, study.tangents, study.variables, range.name, "--vary");
    } catch (const kanedyn::Error&) {
    }
  try {
    (void)kanedyn::sensitivity::Objective(study.system, study.problem, text, "--minimize");
  } catch (const kanedyn::Error&) {
  }
  return 0;
}
