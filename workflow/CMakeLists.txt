# The workflows a user of the library needs, above the modules: importing files with their originals, segmenting
# a take, resolving clip references and their scores, the pose index's view of the library, composing and
# replaying recipes, encoding a motion for export. The command (cli/) and the viewer server call these; no CLI11
# and no printing here, every function returns a Result.
add_library(mw_workflow STATIC
  manifest.cpp
  import_files.cpp
  marker_import.cpp
  segment_take.cpp
  segment_evaluation.cpp
  library_item.cpp
  clip_source.cpp
  pose_library_view.cpp
  motion_encoding.cpp
  composition.cpp
  json_records.cpp
  dublin_core.cpp
  catalogue_export.cpp
  motion_credit.cpp
  laban_search.cpp
  pose_query.cpp
  next_candidates.cpp
  catalogue.cpp
  item_export.cpp
  next_clips.cpp
  staff_png.cpp
  performance.cpp
  bagit.cpp
  bag_export.cpp
  bag_restore.cpp
  solve_take.cpp
)
mw_install_module(mw_workflow workflow)
target_link_libraries(mw_workflow PUBLIC mw_db mw_segment mw_index mw_compose mw_markers mw_body mw_laban mw_motion
                                  PRIVATE OpenSSL::Crypto)  # bagit.cpp's SHA-512 (and the other BagIt digests)
# On bagit.cpp alone, so a version bump rebuilds one file: Bag-Software-Agent names the version that wrote a bag.
set_source_files_properties(bagit.cpp PROPERTIES COMPILE_DEFINITIONS MW_VERSION="${PROJECT_VERSION}")
