add_library(mw_db STATIC
  sqlite_util.cpp
  sha256.cpp
  motion_blob.cpp
  skeleton_json.cpp
  migrations.cpp
  library.cpp
  bodies.cpp
)
target_include_directories(mw_db PUBLIC ${MW_INCLUDE_ROOT})
target_link_libraries(mw_db PUBLIC mw_motion mw_laban PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_definitions(mw_db PRIVATE MW_VERSION="${PROJECT_VERSION}" MW_BODIES_DIR="${PROJECT_SOURCE_DIR}/data/bodies")
