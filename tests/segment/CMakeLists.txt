# Segmentation: features, the three methods, the length constraints, boundary evaluation, the real takes (the command: tests/cli).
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
  LIBS mw_segment mw_db mw_motion nlohmann_json::nlohmann_json)

# The spliced set from the shared takes (skipped where ../shared/data is absent).
if(TARGET mw_spliced_sessions)
  mw_add_gtest(segment_spliced_tests SOURCES spliced_set_test.cpp LIBS mw_spliced_sessions mw_segment mw_motion)
endif()
