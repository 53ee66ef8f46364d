// Internal to the io writers (not installed): a number for a column of a text table.
#pragma once

#include <string>

namespace kanedyn::io::detail {

enum class Notation { fixed, general };

// `v` in `digits` decimals (fixed) or significant digits (general), as std::ostream writes it,
// when that fits in width - 1 characters; otherwise in scientific notation with as many digits as
// fit (at least one). Written with std::setw(width), a cell is always separated from the one
// before it by a space: a fixed -1e7 with 7 decimals is 17 characters and ran into its neighbour.
std::string table_number(double v, int width, int digits, Notation notation = Notation::fixed);

}  // namespace kanedyn::io::detail
