// libFuzzer target: an attitude scenario file through its loader.
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)kanedyn::io::load_scenario_from_string(std::string(reinterpret_cast<const char*>(data), size),
                                                       "fuzz.yaml");
  } catch (const kanedyn::Error&) {
  }
  return 0;
}
