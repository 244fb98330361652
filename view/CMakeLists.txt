# `motionwave view`: the HTTP server, its JSON API and the page (view/web/, embedded into the binary).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# Debian's libcpp-httplib-dev: declarations in httplib.h, the code in libcpp-httplib.so, built with OpenSSL, zlib
# and Brotli (its .pc file's flags must match the library's, as they change the classes' layout).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

set(MW_VIEW_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
# Every file under view/web/ is embedded, as its path there ("index.html", "panels/compose.js",
# "vendor/three/build/three.module.js"): a new file is served once CMake runs again, which CONFIGURE_DEPENDS makes
# every build check. Hidden files and editor backups (".name", "name~") are left out.
file(GLOB_RECURSE MW_VIEW_WEB_FILES CONFIGURE_DEPENDS RELATIVE ${MW_VIEW_WEB_DIR} ${MW_VIEW_WEB_DIR}/*)
list(FILTER MW_VIEW_WEB_FILES EXCLUDE REGEX "(^|/)[.]|~$")
list(SORT MW_VIEW_WEB_FILES)
list(TRANSFORM MW_VIEW_WEB_FILES PREPEND ${MW_VIEW_WEB_DIR}/ OUTPUT_VARIABLE mw_view_web_paths)
set(mw_view_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
add_custom_command(
  OUTPUT ${mw_view_embedded}
  COMMAND ${CMAKE_COMMAND} -DROOT=${MW_VIEW_WEB_DIR} -DOUT=${mw_view_embedded} "-DFILES=${MW_VIEW_WEB_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${mw_view_web_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer's web files"
  VERBATIM)

add_library(mw_view STATIC
  server.cpp
  api.cpp
  api_routes.cpp
  api_query.cpp
  api_compose.cpp
  static_files.cpp
  request_guard.cpp
  connection_guard.cpp
  ${mw_view_embedded}
)
target_include_directories(mw_view PUBLIC ${MW_INCLUDE_ROOT})
target_link_libraries(mw_view PUBLIC mw_workflow mw_db mw_laban mw_body mw_index PRIVATE PkgConfig::CPP_HTTPLIB Threads::Threads nlohmann_json::nlohmann_json)
