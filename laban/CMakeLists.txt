add_library(mw_laban STATIC
  score.cpp
  json_util.cpp
  native_json.cpp
  labanotationsuite_json.cpp
  body_frame.cpp
  key_poses.cpp
  generate.cpp
  supports.cpp
  splice.cpp
  query.cpp
  svg_render.cpp
  lbn.cpp
  score_file.cpp
)
mw_install_module(mw_laban laban)
target_link_libraries(mw_laban PUBLIC mw_motion nlohmann_json::nlohmann_json)
