# Body models: the standard skeleton, retargeting onto it, and glTF export.
add_library(mw_body STATIC
  standard_skeleton.cpp
  retarget.cpp
)
target_include_directories(mw_body PUBLIC ${MW_INCLUDE_ROOT})
target_link_libraries(mw_body PUBLIC mw_motion)
