# Warnings for everything built in this project (library, program, tests, benchmarks); they are
# directory-scoped, so a project that consumes the installed package does not inherit them.
# -Wno-unused-parameter: interface-conforming overrides and callbacks keep their parameter names.
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s std::string (GCC bug 105329).
add_compile_options(
  -Wall -Wextra -Wshadow -Wnon-virtual-dtor
  -Wno-unused-parameter
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${KANEDYN_WERROR}>:-Werror>)
# GCC 12 with -fsanitize=address reports false maybe-uninitialized inside libstdc++'s <regex>.
if(KANEDYN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
