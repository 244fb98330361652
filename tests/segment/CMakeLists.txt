# Segmentation: features, the three methods, the length constraints, boundary evaluation, the real takes, the command.
mw_add_gtest(segment_tests
  SOURCES
    features_test.cpp
    boundaries_test.cpp
    energy_test.cpp
    ppca_test.cpp
    partition_test.cpp
    evaluate_test.cpp
    trial_labels_test.cpp
    real_takes_test.cpp
    segment_cli_test.cpp
  LIBS mw_segment mw_db mw_motion nlohmann_json::nlohmann_json)
target_compile_definitions(segment_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>")
add_dependencies(segment_tests motionwave)

foreach(command segment evaluate)
  add_test(NAME cli.help_${command}_has_examples COMMAND motionwave help ${command})
  set_tests_properties(cli.help_${command}_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
endforeach()

# The spliced set from the shared takes (skipped where ../shared/data is absent).
if(TARGET mw_spliced_sessions)
  mw_add_gtest(segment_spliced_tests SOURCES spliced_set_test.cpp LIBS mw_spliced_sessions mw_segment mw_motion)
endif()
