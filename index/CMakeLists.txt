# Pose features and the FLANN nearest-neighbour index (docs/pose-index.md). FLANN's headers, and the LZ4 its
# index files are compressed with, stay private to this module.
find_package(flann 1.9 CONFIG REQUIRED GLOBAL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)

add_library(mw_index STATIC
  pose_features.cpp
  pose_feature_matrix.cpp
  pose_index.cpp
  pose_index_file.cpp
  pose_index_flann.cpp
  clip_search.cpp
  clip_retrieval.cpp
  pose_index_store.cpp
)
mw_install_module(mw_index index)
# FLANN's C++ interface is header-only; flann_cpp_s supplies the include path without a shared library.
target_link_libraries(mw_index PUBLIC mw_motion PRIVATE flann::flann_cpp_s PkgConfig::LZ4 nlohmann_json::nlohmann_json)
