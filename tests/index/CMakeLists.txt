# The pose index: features, the matrix and its normalisation, the FLANN index and its file, clip search, the
# index beside the library, and the quality the issue asks for on real data.
mw_add_gtest(index_tests
  SOURCES
    pose_features_test.cpp
    pose_feature_matrix_test.cpp
    pose_index_test.cpp
    pose_index_file_test.cpp
    clip_search_test.cpp
    clip_retrieval_test.cpp
    pose_index_store_test.cpp
    pose_index_quality_test.cpp
  LIBS mw_workflow mw_index mw_db mw_motion)
