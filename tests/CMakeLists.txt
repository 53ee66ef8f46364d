find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per folder of tests/ (kane, io, cli, attitude, ...).
file(GLOB KANEDYN_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${KANEDYN_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      get_filename_component(module ${dir} NAME)
      add_executable(test_${module} ${sources})
      target_link_libraries(test_${module} PRIVATE kanedyn GTest::gtest_main)
      target_compile_definitions(test_${module} PRIVATE
        KANEDYN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        KANEDYN_CLI="$<TARGET_FILE:kanedyn_cli>")
      add_dependencies(test_${module} kanedyn_cli)
      # Test names carry the module (ctest -R mechanisms), as DEVELOPERS.md documents.
      gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
    endif()
  endif()
endforeach()
