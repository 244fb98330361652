mw_add_gtest(body_tests
  SOURCES
    standard_skeleton_test.cpp
    retarget_test.cpp
    round_trip_test.cpp
    glb_export_test.cpp
    glb_export_bytes_test.cpp
  LIBS mw_body mw_db mw_motion nlohmann_json::nlohmann_json)

# glTF-Validator on exported GLBs of every rig and body (skipped when Node or the validator is absent).
add_executable(export_sample_glbs export_sample_glbs.cpp)
target_link_libraries(export_sample_glbs PRIVATE mw_body mw_db mw_motion)
target_compile_definitions(export_sample_glbs PRIVATE MW_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME body_gltf_validator
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate_glbs.sh $<TARGET_FILE:export_sample_glbs>
          ${CMAKE_BINARY_DIR}/test-tmp/gltf-validator ${PROJECT_SOURCE_DIR}/tools/node)
set_tests_properties(body_gltf_validator PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# three.js GLTFLoader in headless chromium plays the exported GLBs and must agree with our joint positions and the
# source's heading (skipped when Node, chromium or the pinned packages are absent).
add_executable(export_three_samples export_three_samples.cpp)
target_link_libraries(export_three_samples PRIVATE mw_body mw_db mw_motion nlohmann_json::nlohmann_json)
target_compile_definitions(export_three_samples PRIVATE MW_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME body_three_gltf_loader
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/three_check.sh $<TARGET_FILE:export_three_samples>
          ${CMAKE_BINARY_DIR}/test-tmp/three-gltf ${PROJECT_SOURCE_DIR}/tools/node)
set_tests_properties(body_three_gltf_loader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
