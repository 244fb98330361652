// Exporting a take or a clip of the library (`motionwave export take|clip ID`): its motion, whole or frames of it,
// encoded as BVH or GLB (workflow/motion_encoding.h), or a take's original bytes.
#pragma once

#include <optional>
#include <string>

#include "db/library.h"
#include "motion/frame_range.h"
#include "motion/result.h"
#include "workflow/library_item.h"
#include "workflow/motion_encoding.h"

namespace mw::workflow {

// The item's motion, or frames `range` of it (half-open, counted from the item's first frame: a clip's range is
// within the clip), encoded as `encoding` asks. `name` names the motion in the file ("clip 12").
Result<EncodedMotion> export_item_motion(const Library& library, const LibraryItem& item,
                                         const std::optional<FrameRange>& range, const MotionEncoding& encoding,
                                         const std::string& name);

// A take's imported file, byte for byte (verified against its SHA-256). Fails for a clip: a clip is frames of its
// take's file, which is exported whole or not at all.
Result<std::string> export_item_original(const Library& library, const LibraryItem& item);

}  // namespace mw::workflow
