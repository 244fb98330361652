# Every public header of the built modules compiles on its own (one translation unit including only it, twice),
# as ACL's include validation does. Internal headers (impl/) are left out: they are not installed.
set(MW_HEADER_MODULES motion laban segment)
set(MW_HEADER_INCLUDES -isystem ${EIGEN3_INCLUDE_DIR})
foreach(module db index compose body markers workflow)
  string(TOUPPER ${module} option)
  if(MW_BUILD_${option} OR (module STREQUAL "workflow" AND MW_BUILD_CLI)
     OR (module STREQUAL "markers" AND MW_BUILD_COMPOSE AND MW_BUILD_BODY))
    list(APPEND MW_HEADER_MODULES ${module})
  endif()
endforeach()
get_target_property(MW_JSON_INCLUDES nlohmann_json::nlohmann_json INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir IN LISTS MW_JSON_INCLUDES)
  if(NOT dir STREQUAL "/usr/include")  # the compiler's own; -isystem on it breaks #include_next
    list(APPEND MW_HEADER_INCLUDES -isystem ${dir})
  endif()
endforeach()
add_test(NAME headers.compile_on_their_own
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_headers.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}
          ${MW_HEADER_INCLUDES} -- ${MW_HEADER_MODULES})
set_tests_properties(headers.compile_on_their_own PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed" TIMEOUT 1200)
