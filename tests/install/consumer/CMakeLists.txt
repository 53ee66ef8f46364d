# A project outside kanedyn's tree: it sees only the installed package.
cmake_minimum_required(VERSION 3.25)
project(kanedyn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(kanedyn CONFIG REQUIRED)
add_executable(fourbar_consumer fourbar_consumer.cpp)
target_link_libraries(fourbar_consumer PRIVATE kanedyn::kanedyn)

# The installed `kanedyn codegen` writes the four-bar's impulse solve as a header at build time.
find_program(KANEDYN_PROGRAM kanedyn PATHS ${CMAKE_PREFIX_PATH} PATH_SUFFIXES bin NO_DEFAULT_PATH REQUIRED)
set(FOURBAR_MODEL "" CACHE FILEPATH "the four-bar model file (examples/fourbar.yaml)")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fourbar_impulse.hpp
                   COMMAND ${KANEDYN_PROGRAM} codegen ${FOURBAR_MODEL} --name fourbar
                           -o ${CMAKE_CURRENT_BINARY_DIR}/fourbar_impulse.hpp
                   DEPENDS ${FOURBAR_MODEL} VERBATIM)
add_executable(fourbar_generated fourbar_generated.cpp ${CMAKE_CURRENT_BINARY_DIR}/fourbar_impulse.hpp)
target_include_directories(fourbar_generated PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(fourbar_generated PRIVATE kanedyn::kanedyn)
