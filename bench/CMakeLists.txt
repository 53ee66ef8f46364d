find_package(benchmark REQUIRED)
# The MuJoCo peer benchmark is optional: built only when Debian's libmujoco-dev is installed. The
# library and header directly: Debian's mujocoConfig.cmake names a qhull include directory the
# package does not ship, which fails the configure.
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
set(mujoco_FOUND OFF)
if(MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
  set(mujoco_FOUND ON)
endif()
file(GLOB KANEDYN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${KANEDYN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "bench_mujoco" AND NOT mujoco_FOUND)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE kanedyn benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE KANEDYN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
# bench_impulse times `kanedyn codegen`'s four-bar against the library solve: the header is made
# by the CLI at build time.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/fourbar_impulse.hpp
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
                   COMMAND kanedyn_cli codegen ${CMAKE_SOURCE_DIR}/examples/fourbar.yaml --name gen_fourbar
                           -o ${CMAKE_CURRENT_BINARY_DIR}/generated/fourbar_impulse.hpp
                   DEPENDS kanedyn_cli ${CMAKE_SOURCE_DIR}/examples/fourbar.yaml
                   COMMENT "kanedyn codegen examples/fourbar.yaml" VERBATIM)
add_custom_target(bench_codegen_headers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/generated/fourbar_impulse.hpp)
add_dependencies(bench_impulse bench_codegen_headers)
target_include_directories(bench_impulse PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(TARGET bench_mujoco)
  target_include_directories(bench_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_mujoco PRIVATE ${MUJOCO_LIBRARY})
endif()
