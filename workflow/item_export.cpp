#include "workflow/item_export.h"

#include "motion/motion_ops.h"

namespace mw::workflow {

Result<EncodedMotion> export_item_motion(const Library& library, const LibraryItem& item,
                                         const std::optional<FrameRange>& range, const MotionEncoding& encoding,
                                         const std::string& name) {
  MW_ASSIGN_OR_RETURN(ParsedMotion parsed, load_item_motion(library, item));
  if (range) {
    MW_ASSIGN_OR_RETURN(parsed.motion, extract_frames(parsed.motion, range->begin, range->end));
  }
  MotionEncoding credited = encoding;
  credited.credit_takes = {item.take_id};
  MW_ASSIGN_OR_RETURN(EncodedMotion encoded, encode_motion(&library, parsed.skeleton, parsed.motion, credited, name));
  return encoded;
}

Result<std::string> export_item_original(const Library& library, const LibraryItem& item) {
  if (item.owner.kind == ScoreOwner::Kind::Clip) {
    return Error{"clip " + std::to_string(item.owner.id) + " is frames " + std::to_string(item.frames.begin) + ":" +
                 std::to_string(item.frames.end) + " of take " + std::to_string(item.take_id) +
                 "; the original file is the whole take's"};
  }
  return library.original_bytes(item.take_id);
}

}  // namespace mw::workflow
