mw_add_gtest(motion_tests
  SOURCES
    euler_test.cpp
    kinematics_test.cpp
    motion_ops_test.cpp
    units_test.cpp
    bvh_reader_test.cpp
    bvh_writer_test.cpp
    bvh_malformed_test.cpp
    asf_reader_test.cpp
    amc_reader_test.cpp
    input_limits_test.cpp
    file_io_test.cpp
    bvh_root_reading_test.cpp
    body_frame_test.cpp
    smoothing_test.cpp
  LIBS mw_motion)
