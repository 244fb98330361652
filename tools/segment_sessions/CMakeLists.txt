# The spliced evaluation set for segmentation (issue 13): a library the tests use and the segment_sessions tool
# that writes the sessions as BVH files with their labels, and measures the methods on them (bench/segment_accuracy.sh).
add_library(mw_spliced_sessions STATIC spliced_sessions.cpp)
target_include_directories(mw_spliced_sessions PUBLIC ${MW_INCLUDE_ROOT})
target_link_libraries(mw_spliced_sessions PUBLIC mw_segment mw_motion PRIVATE mw_compose mw_body)

add_executable(segment_sessions segment_sessions_main.cpp accuracy.cpp)
target_link_libraries(segment_sessions PRIVATE mw_spliced_sessions mw_segment mw_motion)
target_compile_definitions(segment_sessions PRIVATE MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
