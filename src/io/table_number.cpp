#include "table_number.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace kanedyn::io::detail {

std::string table_number(double v, int width, int digits, Notation notation) {
  const auto room = static_cast<std::size_t>(std::max(1, width - 1));
  std::ostringstream os;
  if (notation == Notation::fixed) os << std::fixed;
  os << std::setprecision(digits) << v;
  if (os.str().size() <= room) return os.str();
  // "-d.ddde+XX": the sign, one digit, the point and the exponent take 7 or 8 characters.
  for (int p = digits; p >= 1; --p) {
    std::ostringstream sci;
    sci << std::scientific << std::setprecision(p) << v;
    if (sci.str().size() <= room || p == 1) return sci.str();
  }
  return os.str();
}

}  // namespace kanedyn::io::detail
