mw_add_gtest(db_tests
  SOURCES
    sha256_test.cpp
    motion_blob_test.cpp
    skeleton_json_test.cpp
    library_test.cpp
    library_import_test.cpp
    library_clips_test.cpp
    library_search_test.cpp
    library_search_ranking_test.cpp
    library_check_test.cpp
    migration_test.cpp
    migration_v4_test.cpp
    library_saved_work_test.cpp
    library_tags_test.cpp
    library_scores_test.cpp
    body_store_test.cpp
    library_performances_test.cpp
    library_archive_test.cpp
    marker_blob_test.cpp
    library_markers_test.cpp
    migration_v8_test.cpp
    db_test_support.cpp
    fixture_source.cpp
  LIBS mw_db mw_markers SQLite::SQLite3 nlohmann_json::nlohmann_json)

# Writes the version-1 fixture (tests/db/fixtures/library-v1.sqlite); see make_fixture.cpp. Not run by the tests.
add_executable(db_make_fixture make_fixture.cpp fixture_source.cpp)
target_link_libraries(db_make_fixture PRIVATE mw_db SQLite::SQLite3)
target_include_directories(db_make_fixture PRIVATE ${MW_INCLUDE_ROOT})
target_compile_definitions(db_make_fixture PRIVATE MW_DATA_DIR="${MW_INCLUDE_ROOT}/data")
