// web/dist/template.html, embedded at build time (cmake/embed_file.cmake generates its definition).
#pragma once

#include <string_view>

namespace kanedyn::io {
std::string_view view_template();
}
