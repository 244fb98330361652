// Clip references, the sources of a composition: `clip:ID`, `take:ID`, `take:ID:BEGIN-END` (frames, half-open)
// or a motion file (docs/composition.md, "References"). Recipes store them, so replaying one resolves them here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "compose/composition.h"
#include "db/library.h"
#include "motion/frame_range.h"
#include "motion/result.h"
#include "workflow/library_item.h"

namespace mw::workflow {

struct ClipRef {
  enum class Kind { File, Take, Clip };
  Kind kind = Kind::File;
  int64_t id = 0;                   // take or clip id
  std::optional<FrameRange> range;  // take:ID:BEGIN-END
  std::filesystem::path file;       // Kind::File
  std::string text;                 // as written
};

// Parses a reference; anything not starting with "clip:" or "take:" is a file. Fails on a bad id or range.
Result<ClipRef> parse_clip_ref(std::string_view text);

// Whether the reference names the library (clip: or take:), so that a recipe of it can be replayed later.
bool is_library_ref(std::string_view text);

// The take, clip or part of a take a library reference names (its take and frames); fails for a file, and when the
// library holds no such take or clip.
Result<LibraryItem> find_referenced_item(const Library& library, const ClipRef& ref);

// The library, opened when a reference first needs it; nullptr when it cannot be opened (the opener reports why).
using LibraryAccess = std::function<const Library*()>;

// The reference's motion and score, named by its text. A clip brings its own score, else its take's cut to the
// clip; a take (or a part of one) its take's score, cut to the part; a file none (the composer generates one).
Result<SourceClip> load_clip_source(const ClipRef& ref, const LibraryAccess& library);

// parse_clip_ref, then load_clip_source.
Result<SourceClip> resolve_clip_source(std::string_view text, const LibraryAccess& library);

}  // namespace mw::workflow
