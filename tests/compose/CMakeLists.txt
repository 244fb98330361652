# The compose module (issue 6): the paper's semantics exactly, the alignment, the search, scores, recipes, seams.
mw_add_gtest(compose_tests
  SOURCES
    compose_test_support.h
    root_alignment_test.cpp
    body_root_readers_test.cpp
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
