# A project outside kanedyn's tree: it sees only the installed package.
cmake_minimum_required(VERSION 3.25)
project(kanedyn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(kanedyn CONFIG REQUIRED)
add_executable(fourbar_consumer fourbar_consumer.cpp)
target_link_libraries(fourbar_consumer PRIVATE kanedyn::kanedyn)
