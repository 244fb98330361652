#include "workflow/pose_library_view.h"

namespace mw::workflow {

Result<PoseLibraryView> pose_library_view(const Library& library) {
  PoseLibraryView view;
  view.library_path = library.path();
  MW_ASSIGN_OR_RETURN(view.generation, library.generation());
  MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
  MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> clips, library.list_clips());
  for (const TakeRecord& take : takes) {
    // A marker take has no skeleton motion to index until it is solved (the solved take is indexed).
    if (take.kind == TakeKind::Marker) continue;
    view.takes.push_back({take.id, take.source_name, take.frame_count, take.frame_rate});
  }
  for (const ClipRecord& clip : clips) view.clips.push_back({clip.id, clip.take_id, clip.begin_frame, clip.end_frame});
  view.load_motion = [&library](int64_t take_id) { return library.load_motion(take_id); };
  return view;
}

}  // namespace mw::workflow
