include(GoogleTest)

# mw_add_gtest(NAME SOURCES... LIBS ...): one GoogleTest executable, its tests registered with CTest.
# Tests read sample data from MW_DATA_DIR and may write under MW_TEST_TMP.
function(mw_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${MW_INCLUDE_ROOT} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    MW_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    MW_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
    MW_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)

add_subdirectory(motion)
add_subdirectory(laban)
# Every public header compiled on its own (tests/headers), about 130 syntax-only compilations in parallel;
# -DMW_CHECK_HEADERS=OFF leaves the test out.
option(MW_CHECK_HEADERS "Register the test that compiles every public header on its own" ON)
if(MW_CHECK_HEADERS)
  add_subdirectory(headers)
endif()
add_subdirectory(install)
if(MW_BUILD_DB)
  add_subdirectory(db)
endif()
if(MW_BUILD_BODY AND MW_BUILD_DB)  # the body tests read the shipped bodies through db/shipped_bodies.h
  add_subdirectory(body)
endif()
# These run the command, or use the workflow library.
if(MW_BUILD_CLI)
  add_subdirectory(segment)
  add_subdirectory(index)
  add_subdirectory(compose)
  add_subdirectory(markers)
  add_subdirectory(workflow)
  add_subdirectory(cli)
  add_subdirectory(view)
endif()
