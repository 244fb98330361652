# The `motionwave` command, run as a user runs it.
mw_add_gtest(cli_tests
  SOURCES cli_test.cpp laban_cli_test.cpp hostile_cli_test.cpp body_cli_test.cpp
          archive_cli_test.cpp threejs_bvh_test.cpp saved_work_cli_test.cpp catalogue_cli_test.cpp
          usage_errors_test.cpp tags_cli_test.cpp compose_cli_test.cpp index_cli_test.cpp segment_cli_test.cpp
          performance_cli_test.cpp archival_cli_test.cpp marker_take_cli_test.cpp
          marker_import_cli_test.cpp solve_cli_test.cpp
  LIBS mw_cli mw_db mw_laban mw_motion mw_body mw_compose mw_index mw_segment nlohmann_json::nlohmann_json
       SQLite::SQLite3)
target_compile_definitions(cli_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>"
                                             MW_BAG_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/bag_check.sh")
add_dependencies(cli_tests motionwave)

# Expected output and expected failures, checked by CTest itself.
add_test(NAME cli.help_lists_commands COMMAND motionwave help)
set_tests_properties(cli.help_lists_commands PROPERTIES PASS_REGULAR_EXPRESSION "import.*export.*check")
foreach(command init import list show search export check laban body delete edit compose segment evaluate index query
        performance verify)
  add_test(NAME cli.help_${command}_has_examples COMMAND motionwave help ${command})
  set_tests_properties(cli.help_${command}_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
endforeach()
add_test(NAME cli.unknown_command_fails COMMAND motionwave dance-for-me)
set_tests_properties(cli.unknown_command_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.missing_library_is_reported COMMAND motionwave --library ${CMAKE_BINARY_DIR}/test-tmp/absent/none.db list takes)
set_tests_properties(cli.missing_library_is_reported PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.missing_library_message COMMAND motionwave --library ${CMAKE_BINARY_DIR}/test-tmp/absent/none.db list takes)
set_tests_properties(cli.missing_library_message PROPERTIES PASS_REGULAR_EXPRESSION "motionwave: .*none.db")
foreach(command "index;build" "index;status" "query;pose" "query;clip")
  string(REPLACE ";" "_" name "${command}")
  add_test(NAME cli.help_${name}_has_examples COMMAND motionwave ${command} --help)
  set_tests_properties(cli.help_${name}_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
endforeach()
