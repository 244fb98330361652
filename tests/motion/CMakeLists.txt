# Every *_test.cpp here: a new reader's test is its file alone.
file(GLOB MW_MOTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mw_add_gtest(motion_tests SOURCES ${MW_MOTION_TESTS} LIBS mw_motion)
