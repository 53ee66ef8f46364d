find_package(GTest REQUIRED)
include(GoogleTest)

# Under KANEDYN_SANITIZE: the leaks LeakSanitizer must not report (tests/sanitizer/lsan.supp). One
# variable only: gtest_discover_tests flattens a list-valued ENVIRONMENT.
set(KANEDYN_TEST_ENVIRONMENT "")
if(KANEDYN_SANITIZE)
  set(KANEDYN_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/lsan.supp:print_suppressions=0")
endif()

# One test program per folder of tests/ (kane, io, cli, attitude, ...).
file(GLOB KANEDYN_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${KANEDYN_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      get_filename_component(module ${dir} NAME)
      # The no-allocation tests replace operator new, which AddressSanitizer owns.
      if(KANEDYN_SANITIZE MATCHES "address" AND module MATCHES "noalloc")
        continue()
      endif()
      add_executable(test_${module} ${sources})
      target_link_libraries(test_${module} PRIVATE kanedyn GTest::gtest_main)
      target_compile_definitions(test_${module} PRIVATE
        KANEDYN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        KANEDYN_CLI="$<TARGET_FILE:kanedyn_cli>")
      add_dependencies(test_${module} kanedyn_cli)
      # The build-time test discovery runs the program too: give it (and every test run) the
      # suppressions through the emulator, the one launcher gtest_discover_tests honours.
      if(KANEDYN_SANITIZE)
        set_target_properties(test_${module} PROPERTIES
                              CROSSCOMPILING_EMULATOR "${CMAKE_COMMAND};-E;env;${KANEDYN_TEST_ENVIRONMENT}")
      endif()
      # Test names carry the module (ctest -R mechanisms), as DEVELOPERS.md documents.
      gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
                           ENVIRONMENT "${KANEDYN_TEST_ENVIRONMENT}")
    endif()
  endif()
endforeach()

# The headers of `kanedyn codegen` that tests/codegen (and the four-bar's in tests/noalloc)
# compile, made by the CLI at build time.
if(TARGET test_codegen)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(cli $<TARGET_FILE:kanedyn_cli>)
  if(KANEDYN_SANITIZE)
    set(cli ${CMAKE_COMMAND} -E env ${KANEDYN_TEST_ENVIRONMENT} $<TARGET_FILE:kanedyn_cli>)
  endif()
  set(headers "")
  foreach(model examples/fourbar examples/slider_crank examples/double_pendulum_wall examples/rigid_body_ground
                examples/sled_knife_edge examples/joint_lock tests/data/sensitivity_sled
                tests/data/codegen_struck_body tests/data/codegen_rod_on_rising_platform
                tests/data/codegen_fourbar_striker_stops tests/data/doors/wall_restitution)
    get_filename_component(name ${model} NAME)
    add_custom_command(OUTPUT ${generated}/${name}_impulse.hpp
                       COMMAND ${CMAKE_COMMAND} -E make_directory ${generated}
                       COMMAND ${cli} codegen ${CMAKE_SOURCE_DIR}/${model}.yaml --name gen_${name}
                               -o ${generated}/${name}_impulse.hpp
                       DEPENDS kanedyn_cli ${CMAKE_SOURCE_DIR}/${model}.yaml
                       COMMENT "kanedyn codegen ${model}.yaml" VERBATIM)
    list(APPEND headers ${generated}/${name}_impulse.hpp)
  endforeach()
  add_custom_target(codegen_test_headers DEPENDS ${headers})
  foreach(target test_codegen test_noalloc)
    if(TARGET ${target})
      add_dependencies(${target} codegen_test_headers)
      target_include_directories(${target} PRIVATE ${generated})
    endif()
  endforeach()
endif()

# The installed package seen from outside: install into a fresh prefix, then build and run a tiny
# consumer project (tests/install/consumer) that solves the four-bar through find_package(kanedyn).
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND}
                 -DKANEDYN_BUILD_DIR=${CMAKE_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 -DMODEL=${CMAKE_SOURCE_DIR}/examples/fourbar.yaml
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DBUILD_TYPE=$<CONFIG>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 300 ENVIRONMENT "${KANEDYN_TEST_ENVIRONMENT}")

# The include edges against the layering table of docs/architecture.md (scripts/check-includes;
# reads the sources only, so it needs nothing built).
add_test(NAME layering.includes COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-includes ${CMAKE_SOURCE_DIR})

# The plot tests (tests/attitude, tests/dynamics) run gnuplot: missing, they fail, and
# KANEDYN_REQUIRE_ALL_TESTS stops the configure.
find_program(KANEDYN_GNUPLOT gnuplot)
if(KANEDYN_REQUIRE_ALL_TESTS AND NOT KANEDYN_GNUPLOT)
  message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: gnuplot not found (Debian: apt-get install gnuplot-nox), "
                      "which the plot tests run")
endif()

# The viewer's own tests (web/, docs/viewer.md), one ctest per file: the Node unit tests
# (web.unit.<name>, `node --test`) and the browser tests in headless Chromium (web.browser.<name>);
# tests/web opens the program's pages in the same browser. A missing tool fails them, with its
# Debian package named, or fails the configure under KANEDYN_REQUIRE_ALL_TESTS: never a skip.
# -DKANEDYN_NODE=..., -DKANEDYN_CHROMIUM=... choose other programs.
find_program(KANEDYN_NODE node)
find_program(KANEDYN_NPM npm)
find_program(KANEDYN_CHROMIUM NAMES chromium chromium-browser)
# What each kind needs: the unit tests node and web/node_modules (esbuild), the browser tests
# Chromium and puppeteer-core too; npm installs web/node_modules (scripts/setup).
set(unit_missing "")
if(NOT KANEDYN_NODE OR NOT EXISTS "${KANEDYN_NODE}")
  list(APPEND unit_missing "node (Debian: apt-get install nodejs)")
endif()
if(NOT EXISTS ${CMAKE_SOURCE_DIR}/web/node_modules/esbuild OR NOT EXISTS ${CMAKE_SOURCE_DIR}/web/node_modules/puppeteer-core)
  list(APPEND unit_missing "web/node_modules (run `npm ci --no-audit --no-fund` in web/; scripts/setup does)")
endif()
set(browser_missing ${unit_missing})
if(NOT KANEDYN_CHROMIUM OR NOT EXISTS "${KANEDYN_CHROMIUM}")
  list(APPEND browser_missing "chromium (Debian: apt-get install chromium)")
endif()
set(all_missing ${browser_missing})
if(NOT KANEDYN_NPM OR NOT EXISTS "${KANEDYN_NPM}")
  list(APPEND all_missing "npm (Debian: apt-get install npm)")
endif()
if(all_missing)
  list(JOIN all_missing "; " text)
  if(KANEDYN_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "KANEDYN_REQUIRE_ALL_TESTS: the viewer's tests (web.*, tests/web) need ${text}")
  endif()
  message(WARNING "the viewer's tests (web.*, tests/web) that need them will fail: missing ${text}")
endif()
# The Node tests run no kanedyn code: the sanitized tree (scripts/test-sanitize, after scripts/test)
# would repeat them as they are.
set(KANEDYN_WEB_TESTS "")
if(NOT KANEDYN_SANITIZE)
  file(GLOB KANEDYN_WEB_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/test/unit/*.test.mjs
       ${CMAKE_SOURCE_DIR}/web/test/browser/*.test.mjs)
endif()
foreach(t ${KANEDYN_WEB_TESTS})
  get_filename_component(kind ${t} DIRECTORY)
  get_filename_component(kind ${kind} NAME)
  get_filename_component(name ${t} NAME)
  string(REGEX REPLACE "\\.test\\.mjs$" "" name ${name})
  set(missing ${${kind}_missing})
  if(missing)
    list(JOIN missing "; " text)
    add_test(NAME web.${kind}.${name} COMMAND ${CMAKE_COMMAND} "-DMESSAGE=web.${kind}.${name} cannot run: missing ${text}"
                                              -P ${CMAKE_CURRENT_SOURCE_DIR}/web/missing_tool.cmake)
  else()
    add_test(NAME web.${kind}.${name} COMMAND ${KANEDYN_NODE} --test ${t} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/web)
  endif()
  set_tests_properties(web.${kind}.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "KANEDYN_CHROMIUM=${KANEDYN_CHROMIUM}")
endforeach()
# tests/reliability/untrusted_test.cpp compiles a program around a generated header.
if(TARGET test_reliability)
  target_compile_definitions(test_reliability PRIVATE KANEDYN_CXX="${CMAKE_CXX_COMPILER}"
                                                      KANEDYN_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")
endif()
if(TARGET test_web)
  target_compile_definitions(test_web PRIVATE KANEDYN_CHROMIUM_PATH="${KANEDYN_CHROMIUM}")
endif()
