# Cutting a take into unit motions, and boundary evaluation against labels (docs/segmentation.md).
add_library(mw_segment STATIC
  features.cpp
  segment.cpp
  energy.cpp
  ppca.cpp
  partition.cpp
  evaluate.cpp
)
mw_install_module(mw_segment segment)
target_link_libraries(mw_segment PUBLIC mw_motion)
