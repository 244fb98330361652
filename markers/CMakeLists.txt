# Marker captures (issue 25): gap filling, marker-set definitions (markers/sets/*.json, compiled in) and solving the
# standard skeleton from markers. Every .cpp here is part of the module; Ceres stays inside marker_solve.cpp.
file(GLOB MW_MARKERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mw_markers STATIC ${MW_MARKERS_SOURCES})
mw_install_module(mw_markers markers)
target_link_libraries(mw_markers PUBLIC mw_body mw_motion PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
