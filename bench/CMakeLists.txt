# BVH-parse benchmark: MotionWave's reader vs a raw fast_float scan (the limit) vs three.js's BVHLoader in Node.
# Run it with bench/run_bvh_parse.sh; docs/benchmarks.md explains the figures.

set(MW_BENCH_EXTRA_BVH_DIR "${PROJECT_SOURCE_DIR}/../shared/data/bvh"
    CACHE PATH "Extra folder of BVH files the benchmark reads when it exists (skipped silently otherwise)")

add_executable(bvh_parse_bench bvh_parse_bench.cpp)
target_include_directories(bvh_parse_bench PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(bvh_parse_bench PRIVATE mw_motion nlohmann_json::nlohmann_json)
target_compile_definitions(bvh_parse_bench PRIVATE
  MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MW_BENCH_THREEJS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/threejs"
  MW_BENCH_EXTRA_BVH_DIR="${MW_BENCH_EXTRA_BVH_DIR}")

# Pose-index benchmark: FLANN against brute force over >= 1M frames of augmented real takes (docs/pose-index.md).
# Build it in Release: cmake -DCMAKE_BUILD_TYPE=Release -DMW_BUILD_TESTS=OFF, then run build/bench/pose_index_bench.
set(MW_BENCH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Shared sample data the pose-index benchmark also reads when it exists")
add_executable(pose_index_bench pose_index_bench.cpp)
target_link_libraries(pose_index_bench PRIVATE mw_index mw_motion)
target_compile_definitions(pose_index_bench PRIVATE
  MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MW_BENCH_SHARED_DATA_DIR="${MW_BENCH_SHARED_DATA_DIR}")

# Composition benchmark (issue 6): seam quality of the three policies on data/ pairs, and the transition search on
# two 10,000-frame clips (coarse-to-fine against the naive full matrix). docs/composition.md reports the figures.
add_executable(compose_bench compose_bench.cpp)
target_link_libraries(compose_bench PRIVATE mw_compose mw_motion nlohmann_json::nlohmann_json)
target_compile_definitions(compose_bench PRIVATE MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Segmentation benchmark: both methods on a real take repeated to one hour (docs/segmentation.md).
add_executable(segment_bench segment_bench.cpp)
target_link_libraries(segment_bench PRIVATE mw_segment mw_motion)
target_compile_definitions(segment_bench PRIVATE MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Body benchmark (issue 10): retargeting and GLB export of one hour of 120 fps capture, as ratios to reading it.
add_executable(body_bench body_bench.cpp)
target_link_libraries(body_bench PRIVATE mw_body mw_motion)
target_compile_definitions(body_bench PRIVATE MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Retrieval across styles: precision@5 and mAP of query by example clip on the labelled Bandai Namco takes in
# ../shared/data, per configuration (docs/pose-index.md). Build it in Release like pose_index_bench.
add_executable(clip_retrieval_bench clip_retrieval_bench.cpp)
target_link_libraries(clip_retrieval_bench PRIVATE mw_index mw_motion)
target_compile_definitions(clip_retrieval_bench PRIVATE MW_BENCH_SHARED_DATA_DIR="${MW_BENCH_SHARED_DATA_DIR}")

# Marker-solve benchmark (issue 25): an hour of 41 markers at 120 fps solved, as a ratio to reading the solved BVH.
add_executable(marker_solve_bench marker_solve_bench.cpp)
target_link_libraries(marker_solve_bench PRIVATE mw_markers mw_body mw_motion)
target_compile_definitions(marker_solve_bench PRIVATE MW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
