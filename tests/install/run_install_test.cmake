# Install kanedyn from an already built tree into a fresh prefix, then configure, build and run a
# consumer project that finds it with find_package(kanedyn CONFIG REQUIRED). Nothing of the
# library is rebuilt: the consumer compiles its one file and links the installed library.
#   cmake -DKANEDYN_BUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DMODEL=... -DGENERATOR=...
#         -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] [-DBUILD_TYPE=...] -P run_install_test.cmake
foreach(var KANEDYN_BUILD_DIR WORK_DIR CONSUMER_DIR MODEL GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "install test: '${cmd}' failed (${rc})")
  endif()
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${KANEDYN_BUILD_DIR} --prefix ${prefix})

set(configure_args -S ${CONSUMER_DIR} -B ${WORK_DIR}/build -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DFOURBAR_MODEL=${MODEL})
if(CXX_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
run(${CMAKE_COMMAND} ${configure_args})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/fourbar_consumer ${MODEL})
run(${WORK_DIR}/build/fourbar_generated ${MODEL})
