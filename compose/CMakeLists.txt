# Composition (issue 6): root alignment, the three interpolation policies, transition search, Ceres refinement,
# score splicing, recipes and seam quality. Ceres stays inside alignment_refinement.cpp.
find_package(Ceres REQUIRED GLOBAL)

add_library(mw_compose STATIC
  root_alignment.cpp
  interpolation.cpp
  transition_blend.cpp
  window_alignment.cpp
  transition_search.cpp
  alignment_refinement.cpp
  score_splice.cpp
  composition.cpp
  recipe.cpp
  seam_quality.cpp
  seam_report.cpp
  foot_planting.cpp
)
mw_install_module(mw_compose compose)
target_link_libraries(mw_compose PUBLIC mw_motion mw_laban PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
