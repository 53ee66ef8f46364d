// libFuzzer target: a model file through the loader and the compiler (kanedyn::loads). Any input
// must end in a compiled model or a kanedyn::Error; any other exception, a crash, a hang or a
// leak is a find (docs/reliability.md).
#include "kanedyn/kanedyn.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)kanedyn::loads(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const kanedyn::Error&) {
  }
  return 0;
}
