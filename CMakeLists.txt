cmake_minimum_required(VERSION 3.25)
project(kanedyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KANEDYN_BUILD_TESTS "Build the test suite" ON)
option(KANEDYN_BUILD_BENCH "Build the benchmarks" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(SUNDIALS REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# The library: every module's sources under src/ (one stage per file).
file(GLOB_RECURSE KANEDYN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(kanedyn ${KANEDYN_SOURCES})
target_include_directories(kanedyn PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(kanedyn PUBLIC PkgConfig::GINAC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json PkgConfig::NLOPT)
target_link_libraries(kanedyn PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial)

file(GLOB KANEDYN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/kanedyn/*.cpp)
add_executable(kanedyn_cli ${KANEDYN_APP_SOURCES})
set_target_properties(kanedyn_cli PROPERTIES OUTPUT_NAME kanedyn RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(kanedyn_cli PRIVATE kanedyn CLI11::CLI11)

if(KANEDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KANEDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
