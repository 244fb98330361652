add_library(mw_motion STATIC
  result.cpp
  euler.cpp
  skeleton.cpp
  motion.cpp
  kinematics.cpp
  motion_ops.cpp
  units.cpp
  file_io.cpp
  motion_file.cpp
  kinect_csv.cpp
  text_scan.cpp
  bvh_reader.cpp
  bvh_writer.cpp
  acclaim_text.cpp
  asf_reader.cpp
  acclaim_skeleton.cpp
  amc_reader.cpp
  joint_roles.cpp
  body_root.cpp
  body_frame.cpp
  smoothing.cpp
  utf8.cpp
)
mw_install_module(mw_motion motion)
target_include_directories(mw_motion PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(mw_motion PUBLIC Eigen3::Eigen)
