find_package(SQLite3 REQUIRED GLOBAL)
find_package(OpenSSL REQUIRED COMPONENTS Crypto GLOBAL)
add_library(mw_db STATIC
  sqlite_util.cpp
  sha256.cpp
  motion_blob.cpp
  marker_blob.cpp
  skeleton_json.cpp
  migrations.cpp
  library.cpp
  library_internal.cpp
  library_import.cpp
  library_markers.cpp
  library_search.cpp
  library_clips.cpp
  library_scores.cpp
  library_check.cpp
  library_dump.cpp
  library_compositions.cpp
  library_delete.cpp
  library_edit.cpp
  library_fields.cpp
  library_fixity.cpp
  library_performances.cpp
  bodies.cpp
)
mw_install_module(mw_db db)
target_link_libraries(mw_db PUBLIC mw_motion mw_laban PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_definitions(mw_db PRIVATE MW_VERSION="${PROJECT_VERSION}" MW_BODIES_DIR="${PROJECT_SOURCE_DIR}/data/bodies")
