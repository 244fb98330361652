# Every *_test.cpp here joins markers_tests: marker sets, gap filling, the solver on synthetic ground truth.
file(GLOB MW_MARKERS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mw_add_gtest(markers_tests SOURCES ${MW_MARKERS_TESTS} LIBS mw_markers mw_body mw_motion)
