# The pose index: features, the matrix and its normalisation, the FLANN index and its file, clip search, the
# index beside the library, and the quality the issue asks for on real data.
mw_add_gtest(index_tests
  SOURCES
    pose_features_test.cpp
    pose_feature_matrix_test.cpp
    pose_index_test.cpp
    pose_index_file_test.cpp
    clip_search_test.cpp
    clip_retrieval_test.cpp
    pose_index_store_test.cpp
    pose_index_quality_test.cpp
  LIBS mw_workflow mw_index mw_db mw_motion)

# The index and query commands, run as a user runs them.
mw_add_gtest(index_cli_tests
  SOURCES index_cli_test.cpp
  LIBS mw_db mw_motion mw_index nlohmann_json::nlohmann_json)
target_compile_definitions(index_cli_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>")
add_dependencies(index_cli_tests motionwave)

# Every index and query subcommand shows examples.
foreach(command index query)
  add_test(NAME index.help_${command}_has_examples COMMAND motionwave help ${command})
  set_tests_properties(index.help_${command}_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
endforeach()
foreach(command "index;build" "index;status" "query;pose" "query;clip")
  string(REPLACE ";" "_" name "${command}")
  add_test(NAME index.help_${name}_has_examples COMMAND motionwave ${command} --help)
  set_tests_properties(index.help_${name}_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
endforeach()
