// libFuzzer target: a model file through the reader and its checks only (io::load_model_from_string:
// YAML, names, expressions, masses; no derivation). fuzz_model runs the same inputs through the
// compiler too, at a fraction of the rate: a mutant that still loads is derived with GiNaC.
#include "kanedyn/error.hpp"
#include "kanedyn/io/model_loader.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)kanedyn::io::load_model_from_string(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const kanedyn::Error&) {
  }
  return 0;
}
