cmake_minimum_required(VERSION 3.25)
project(kanedyn VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KANEDYN_BUILD_TESTS "Build the test suite" ON)
option(KANEDYN_BUILD_BENCH "Build the benchmarks" ON)
option(KANEDYN_WERROR "Treat compiler warnings as errors (ON in CI)" OFF)
set(KANEDYN_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
option(BUILD_SHARED_LIBS "Build kanedyn as a shared library instead of a static one" OFF)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(SUNDIALS REQUIRED)

include(KanedynWarnings)
include(KanedynSanitize)

# The library: every module's sources under src/ (one stage per file).
file(GLOB_RECURSE KANEDYN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(kanedyn ${KANEDYN_SOURCES})
add_library(kanedyn::kanedyn ALIAS kanedyn)
target_include_directories(kanedyn PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# PUBLIC: what include/kanedyn/ includes (GiNaC, Eigen, nlohmann/json); PRIVATE: the rest.
target_link_libraries(kanedyn PUBLIC PkgConfig::GINAC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(kanedyn PRIVATE yaml-cpp PkgConfig::NLOPT)
target_link_libraries(kanedyn PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial)
kanedyn_sanitize(kanedyn)

# The viewer page template (web/dist/template.html, a committed build product of web/) compiled into
# the library, so that `--html` needs neither the source tree nor Node at run time.
set(KANEDYN_VIEW_TEMPLATE_CPP ${CMAKE_BINARY_DIR}/generated/view_template.cpp)
add_custom_command(OUTPUT ${KANEDYN_VIEW_TEMPLATE_CPP}
                   COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_SOURCE_DIR}/web/dist/template.html
                           -DOUTPUT=${KANEDYN_VIEW_TEMPLATE_CPP} -DNAMESPACE=kanedyn::io -DFUNCTION=view_template
                           -P ${CMAKE_SOURCE_DIR}/cmake/embed_file.cmake
                   DEPENDS ${CMAKE_SOURCE_DIR}/web/dist/template.html ${CMAKE_SOURCE_DIR}/cmake/embed_file.cmake
                   COMMENT "Embedding web/dist/template.html")
target_sources(kanedyn PRIVATE ${KANEDYN_VIEW_TEMPLATE_CPP})

file(GLOB KANEDYN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/kanedyn/*.cpp)
add_executable(kanedyn_cli ${KANEDYN_APP_SOURCES})
set_target_properties(kanedyn_cli PROPERTIES OUTPUT_NAME kanedyn RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(kanedyn_cli PRIVATE kanedyn CLI11::CLI11)

include(KanedynInstall)

if(KANEDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KANEDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
option(KANEDYN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz-smoke)" OFF)
if(KANEDYN_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python package (python/, docs/python.md): Debian's interpreter, which has NumPy and pytest.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
# Every test the suite has, or no configure: a missing pybind11, Python, Node, npm, Chromium or
# gnuplot is an error naming its Debian package instead of tests that silently drop out (scripts/setup
# turns it on; tests/CMakeLists.txt and python/CMakeLists.txt check the tools their tests run).
option(KANEDYN_REQUIRE_ALL_TESTS "Fail the configure when a tool of the test suite is missing (ON in scripts/setup)"
       OFF)
if(KANEDYN_REQUIRE_ALL_TESTS AND NOT KANEDYN_SANITIZE)  # the sanitized build has no Python (below)
  if(NOT Python3_FOUND)
    message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: Python 3 with its development files not found "
                        "(Debian: apt-get install python3-dev), so the Python tests would not run")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: pybind11 not found (Debian: apt-get install pybind11-dev), "
                        "so the Python package and its tests would not be built")
  endif()
  if(DEFINED KANEDYN_BUILD_PYTHON AND NOT KANEDYN_BUILD_PYTHON)
    message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: KANEDYN_BUILD_PYTHON=OFF drops the Python tests")
  endif()
elseif(NOT KANEDYN_SANITIZE AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(WARNING "pybind11 or Python 3's development files not found (Debian: pybind11-dev python3-dev): "
                  "no Python package, and no Python tests in ctest")
endif()
include(CMakeDependentOption)
# Not with KANEDYN_SANITIZE: an instrumented extension does not load into a plain interpreter.
cmake_dependent_option(KANEDYN_BUILD_PYTHON "Build the Python package" ON
                       "pybind11_FOUND;Python3_FOUND;NOT KANEDYN_SANITIZE" OFF)
if(KANEDYN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
