mw_add_gtest(body_tests
  SOURCES
    standard_skeleton_test.cpp
    retarget_test.cpp
  LIBS mw_body mw_motion)
