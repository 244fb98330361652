# The workflows under the command, one test file per workflow source: import, segmentation (atomic with its scores)
# and its evaluation, library items, clip sources and scores, composition and its replay, next clips, motion
# encoding and export, the catalogue listings and JSON records, the pose index's view and queries; and the manifest
# reader; marker takes gap-filled and solved; BagIt bags written, validated, and checked by tests/cli/bag_check.sh
# (SHA-512 from OpenSSL to compare).
# Suites that import share one library (suite_library.h).
mw_add_gtest(workflow_tests
  SOURCES
    manifest_test.cpp
    import_files_test.cpp
    segment_take_test.cpp
    clip_source_test.cpp
    composition_test.cpp
    laban_search_test.cpp
    next_candidates_test.cpp
    staff_png_test.cpp
    catalogue_test.cpp
    item_export_test.cpp
    json_records_test.cpp
    library_item_test.cpp
    motion_encoding_test.cpp
    next_clips_test.cpp
    pose_library_view_test.cpp
    pose_query_test.cpp
    segment_evaluation_test.cpp
    bagit_test.cpp
    solve_take_test.cpp
    marker_import_test.cpp
    ../db/db_test_support.cpp
    ../db/fixture_source.cpp
  LIBS mw_workflow SQLite::SQLite3 OpenSSL::Crypto)
