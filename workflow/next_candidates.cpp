#include "workflow/next_candidates.h"

#include <optional>

#include "workflow/library_item.h"

namespace mw::workflow {
namespace {

bool overlaps(const FrameRange& a, const FrameRange& b) { return a.begin < b.end && b.begin < a.end; }

}  // namespace

Result<std::vector<std::string>> list_next_candidates(const Library& library, const ClipRef& reference) {
  std::optional<LibraryItem> own;  // a file shares frames with nothing in the library
  if (reference.kind != ClipRef::Kind::File) {
    MW_ASSIGN_OR_RETURN(own, find_referenced_item(library, reference));
  }
  MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> clips, library.list_clips());
  MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
  std::vector<std::string> refs;
  for (const ClipRecord& clip : clips) {
    if (own && clip.take_id == own->take_id && overlaps(FrameRange{clip.begin_frame, clip.end_frame}, own->frames)) {
      continue;
    }
    refs.push_back("clip:" + std::to_string(clip.id));
  }
  for (const TakeRecord& take : takes) {
    if (take.clip_count != 0 || (own && take.id == own->take_id)) continue;  // a whole take overlaps any part of it
    if (take.kind == TakeKind::Marker) continue;                             // no motion to join until it is solved
    refs.push_back("take:" + std::to_string(take.id));
  }
  return refs;
}

}  // namespace mw::workflow
