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
# FLANN's autotuning doubles an int count of checks until an index reaches the target precision
# (flann/nn/index_testing.h:187); for a candidate index that never does, the count overflows, which
# UndefinedBehaviorSanitizer halts on (seen once in a full ctest run, on PoseIndex.AutotunedRecordsWhatFlannChose).
# The sources that include FLANN are built with wrapping signed arithmetic and without that one check, so the
# overflow is defined (the count wraps negative, which FLANN reads as unlimited checks, and the loop ends).
if(MW_SANITIZE)
  set_source_files_properties(pose_index.cpp pose_index_flann.cpp pose_index_file.cpp
    PROPERTIES COMPILE_OPTIONS "-fwrapv;-fno-sanitize=signed-integer-overflow")
endif()
