# The Python package kanedyn: the extension kanedyn._kanedyn (pybind11) and the pure-Python layer,
# assembled in build/python/kanedyn (PYTHONPATH=build/python) and installed into the interpreter's
# dist-packages. Python3 and pybind11 are found by the top-level CMakeLists.txt.

# The extension links the static library into a shared object.
set_target_properties(kanedyn PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB KANEDYN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(kanedyn_python NO_EXTRAS ${KANEDYN_PYTHON_SOURCES})
set(KANEDYN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/kanedyn)
set_target_properties(kanedyn_python PROPERTIES OUTPUT_NAME _kanedyn LIBRARY_OUTPUT_DIRECTORY ${KANEDYN_PYTHON_DIR})
target_link_libraries(kanedyn_python PRIVATE kanedyn)

# The pure-Python files next to the extension; configure_file re-copies them when they change.
file(GLOB KANEDYN_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/kanedyn
     ${CMAKE_CURRENT_SOURCE_DIR}/kanedyn/*.py ${CMAKE_CURRENT_SOURCE_DIR}/kanedyn/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/kanedyn/py.typed)
foreach(f ${KANEDYN_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/kanedyn/${f} ${KANEDYN_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# Installed where the interpreter looks: Python3_SITEARCH (/usr/lib/python3/dist-packages for
# Debian's python3) under the prefix /usr; under any other prefix (/usr/local by default) Debian's
# interpreter reads <prefix>/lib/python3.X/dist-packages.
if(NOT DEFINED KANEDYN_PYTHON_INSTALL_DIR)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    cmake_path(RELATIVE_PATH Python3_SITEARCH BASE_DIRECTORY /usr OUTPUT_VARIABLE KANEDYN_PYTHON_INSTALL_DIR)
  else()
    set(KANEDYN_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
  endif()
endif()
install(TARGETS kanedyn_python LIBRARY DESTINATION ${KANEDYN_PYTHON_INSTALL_DIR}/kanedyn)
foreach(f ${KANEDYN_PYTHON_FILES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/kanedyn/${f} DESTINATION ${KANEDYN_PYTHON_INSTALL_DIR}/kanedyn)
endforeach()

# The pytest suite (tests/python), one ctest per file (ctest -R python), run by Debian's python3 on
# the package in the build tree. KANEDYN_NO_SKIP=1: a skipped test fails (tests/python/conftest.py);
# KANEDYN_CLI: the built program, for the tests that compare Python with the command line.
if(KANEDYN_BUILD_TESTS)
  # What the tests import or run, by Debian package: checked here under KANEDYN_REQUIRE_ALL_TESTS.
  if(KANEDYN_REQUIRE_ALL_TESTS)
    foreach(pair numpy:python3-numpy pytest:python3-pytest matplotlib:python3-matplotlib
                 nbconvert:jupyter-nbconvert ipykernel:python3-ipykernel)
      string(REPLACE ":" ";" pair ${pair})
      list(GET pair 0 module)
      list(GET pair 1 package)
      execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${module}" RESULT_VARIABLE failed OUTPUT_QUIET
                      ERROR_QUIET)
      if(failed)
        message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: ${Python3_EXECUTABLE} cannot import ${module} "
                            "(Debian: apt-get install ${package}), needed by tests/python")
      endif()
    endforeach()
  endif()
  file(GLOB KANEDYN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${KANEDYN_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/python)
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 300
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;KANEDYN_NO_SKIP=1;KANEDYN_CLI=$<TARGET_FILE:kanedyn_cli>")
  endforeach()
endif()
