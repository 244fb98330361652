mw_add_gtest(laban_tests
  SOURCES
    score_test.cpp
    native_json_test.cpp
    labanotationsuite_json_test.cpp
    agreement_test.cpp
    lbn_test.cpp
    body_frame_test.cpp
    generate_test.cpp
    svg_render_test.cpp
    splice_test.cpp
    query_test.cpp
    score_limits_test.cpp
    supports_test.cpp
  LIBS mw_laban)
