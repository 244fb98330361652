# One fuzz target per reader (fuzz/README.md). With MW_BUILD_FUZZ (clang) each links libFuzzer; otherwise each
# links replay_main.cpp and CTest runs it once over the malformed corpus and the real files of data/.
# Every NAME_fuzz.cpp here is a target; its seeds are fuzz/corpus/NAME unless fuzz_seeds_NAME below says more.
file(GLOB MW_FUZZ_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
list(TRANSFORM MW_FUZZ_SOURCES REPLACE "_fuzz\\.cpp$" "" OUTPUT_VARIABLE MW_FUZZ_TARGETS)

set(fuzz_seeds_bvh ${PROJECT_SOURCE_DIR}/tests/corpus/bvh ${PROJECT_SOURCE_DIR}/data/bvh
    ${PROJECT_SOURCE_DIR}/fuzz/corpus/bvh)
set(fuzz_seeds_asf_amc ${PROJECT_SOURCE_DIR}/fuzz/corpus/asf_amc ${PROJECT_SOURCE_DIR}/data/amc)
set(fuzz_seeds_lbn ${PROJECT_SOURCE_DIR}/data/laban/lbn ${PROJECT_SOURCE_DIR}/tests/corpus/lbn)
set(fuzz_seeds_labanotationsuite_json ${PROJECT_SOURCE_DIR}/data/laban/labanotationsuite/library
    ${PROJECT_SOURCE_DIR}/data/laban/morte_style)
set(fuzz_seeds_native_json ${PROJECT_SOURCE_DIR}/fuzz/corpus/native_json)
set(fuzz_seeds_kinect_csv ${PROJECT_SOURCE_DIR}/data/laban/labanotationsuite/kinect
    ${PROJECT_SOURCE_DIR}/fuzz/corpus/kinect_csv)
set(fuzz_seeds_c3d ${PROJECT_SOURCE_DIR}/fuzz/corpus/c3d ${PROJECT_SOURCE_DIR}/data/c3d)
set(fuzz_seeds_qualisys_tsv ${PROJECT_SOURCE_DIR}/fuzz/corpus/qualisys_tsv ${PROJECT_SOURCE_DIR}/tests/corpus/qualisys_tsv)
set(fuzz_seeds_manifest ${PROJECT_SOURCE_DIR}/fuzz/corpus/manifest)
set(fuzz_seeds_glb ${PROJECT_SOURCE_DIR}/data/bodies)
set(fuzz_seeds_labels ${PROJECT_SOURCE_DIR}/fuzz/corpus/labels ${PROJECT_SOURCE_DIR}/data/segment)
# The module a target reads with beside mw_laban and mw_motion; a target whose module is not built is left out.
set(fuzz_module_glb mw_body)
set(fuzz_module_recipe mw_compose)
set(fuzz_module_labels mw_segment)

foreach(target ${MW_FUZZ_TARGETS})
  if(DEFINED fuzz_module_${target} AND NOT TARGET ${fuzz_module_${target}})
    continue()
  endif()
  if(NOT DEFINED fuzz_seeds_${target})
    set(fuzz_seeds_${target} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target})
  endif()
  set(sources ${target}_fuzz.cpp)
  if(target STREQUAL "manifest")
    list(APPEND sources ${PROJECT_SOURCE_DIR}/workflow/manifest.cpp)
  endif()
  if(MW_BUILD_FUZZ)
    add_executable(fuzz_${target} ${sources})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} ${sources} replay_main.cpp)
    if(MW_BUILD_TESTS)
      add_test(NAME fuzz.${target}_replay COMMAND fuzz_${target} ${fuzz_seeds_${target}})
      set_tests_properties(fuzz.${target}_replay PROPERTIES PASS_REGULAR_EXPRESSION "ran [1-9][0-9]* inputs"
                                                            TIMEOUT 600)
    endif()
  endif()
  target_include_directories(fuzz_${target} PRIVATE ${MW_INCLUDE_ROOT})
  target_link_libraries(fuzz_${target} PRIVATE ${fuzz_module_${target}} mw_laban mw_motion)
endforeach()
