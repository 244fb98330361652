# The viewer: its HTTP API (GoogleTest, over a real server on a free port) and the page in a real browser.
mw_add_gtest(view_tests
  SOURCES view_api_test.cpp view_command_test.cpp motion_cache_test.cpp server_guard_test.cpp
          library_access_test.cpp performance_api_test.cpp marker_api_test.cpp
  LIBS mw_view nlohmann_json::nlohmann_json)
target_compile_definitions(view_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>"
                                              MW_VIEW_WEB_DIR="${PROJECT_SOURCE_DIR}/view/web")
add_dependencies(view_tests motionwave)

# The OAI-PMH engine (view/oai.h) over an in-memory repository; replies parsed and queried with libxml2's XPath.
find_package(LibXml2 REQUIRED)
# And the /oai endpoint over a real server on a library the command builds from data/.
mw_add_gtest(oai_tests SOURCES oai_test.cpp oai_endpoint_test.cpp LIBS mw_view LibXml2::LibXml2)
target_compile_definitions(oai_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>")
add_dependencies(oai_tests motionwave)

# The pages in Debian's chromium, driven by playwright-core (tools/node); skipped (77) when Node, chromium or
# playwright-core are absent. Screenshots go to ${CMAKE_BINARY_DIR}/view-screenshots.
find_program(MW_NODE node)
function(mw_add_browser_test name script timeout)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -E env
            MW_MOTIONWAVE_BIN=$<TARGET_FILE:motionwave> MW_DATA_DIR=${PROJECT_SOURCE_DIR}/data
            MW_NODE_MODULES=${PROJECT_SOURCE_DIR}/tools/node/node_modules
            MW_SCREENSHOTS=${CMAKE_BINARY_DIR}/view-screenshots MW_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp/${name}
            ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${timeout})
endfunction()

# The page: transport, bodies, URL state, search, queries, compose, and what another origin cannot do.
mw_add_browser_test(view.browser browser_test.mjs 600)
# The stage (issue 28): the staff following on a 40 s and a one-hour take, the camera's views, 640x400 and 4K
# windows, a four-part composition built in the page, a three-dancer performance in sync, and the frame rate with
# one and three dancers (printed).
mw_add_browser_test(view.stage stage_test.mjs 1500)
