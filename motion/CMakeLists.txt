# Every .cpp here is part of the module: a new reader is its file and a row of motion_file.cpp's table, no more
# (docs/formats.md, "Adding a format").
file(GLOB MW_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mw_motion STATIC ${MW_MOTION_SOURCES})
mw_install_module(mw_motion motion)
target_include_directories(mw_motion PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(mw_motion PUBLIC Eigen3::Eigen)
