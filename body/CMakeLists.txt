# Body models: the standard skeleton, retargeting onto it, body GLBs and glTF export. tinygltf stays inside the
# .cpp files (body/gltf_io.h is private to the module).
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
add_library(mw_body STATIC
  standard_skeleton.cpp
  retarget.cpp
  rig_geometry.cpp
  retarget_back.cpp
  gltf_io.cpp
  body_model.cpp
  glb_export.cpp
)
mw_install_module(mw_body body)
target_include_directories(mw_body PRIVATE ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(mw_body PUBLIC mw_motion PRIVATE nlohmann_json::nlohmann_json)

