// Numbers in text (model files, expressions, --set values) read the same whatever the process's
// locale: a program that calls setlocale(LC_ALL, "de_DE.UTF-8") (Python's locale module, GUI
// toolkits) makes std::strtod stop at the '.' of "1.5", which read as 1 followed by garbage.
#pragma once

namespace kanedyn::symbolic {

// std::strtod in the "C" locale: the same result, the same `end`, overflow to +-inf and gradual
// underflow to subnormals and 0 (the readers' messages tell those apart; std::from_chars reports
// both as out of range without a value).
double strtod_c(const char* text, char** end);

}  // namespace kanedyn::symbolic
