mw_add_gtest(body_tests
  SOURCES
    standard_skeleton_test.cpp
    retarget_test.cpp
    glb_export_test.cpp
  LIBS mw_body mw_motion nlohmann_json::nlohmann_json)
