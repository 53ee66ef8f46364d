#include "kanedyn/symbolic/number_text.hpp"

#include <locale.h>
#include <clocale>
#include <cstdlib>

namespace kanedyn::symbolic {

double strtod_c(const char* text, char** end) {
  // One "C" locale for the process, made on first use (thread-safe static) and never freed;
  // strtod_l reads with it and leaves the thread's and the process's locale alone.
  static const locale_t c_locale = ::newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
  return ::strtod_l(text, end, c_locale);
}

}  // namespace kanedyn::symbolic
