# The compose module (issue 6): the paper's semantics exactly, the alignment, the search, scores, recipes, seams.
mw_add_gtest(compose_tests
  SOURCES
    compose_test_support.h
    root_alignment_test.cpp
    body_root_test.cpp
    interpolation_test.cpp
    window_alignment_test.cpp
    alignment_refinement_test.cpp
    transition_search_test.cpp
    score_splice_test.cpp
    recipe_test.cpp
    seam_quality_test.cpp
    foot_planting_test.cpp
    seam_pairs.h
    seam_targets_test.cpp
  LIBS mw_compose mw_motion mw_laban mw_index mw_segment nlohmann_json::nlohmann_json)

# The `motionwave compose` commands end to end.
mw_add_gtest(compose_cli_tests
  SOURCES compose_cli_test.cpp
  LIBS mw_compose mw_motion nlohmann_json::nlohmann_json)
target_compile_definitions(compose_cli_tests PRIVATE MW_MOTIONWAVE_BIN="$<TARGET_FILE:motionwave>")
add_dependencies(compose_cli_tests motionwave)

add_test(NAME cli.help_compose_has_examples COMMAND motionwave help compose)
set_tests_properties(cli.help_compose_has_examples PROPERTIES PASS_REGULAR_EXPRESSION "Examples:\n  motionwave")
