#include "workflow/library_item.h"

#include "laban/splice.h"
#include "motion/motion_ops.h"

namespace mw::workflow {

Result<LibraryItem> find_library_item(const Library& library, const ScoreOwner& owner) {
  LibraryItem item;
  item.owner = owner;
  if (owner.kind == ScoreOwner::Kind::Take) {
    MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(owner.id));
    item.take_id = take.id;
    item.frames = {0, take.frame_count};
    item.frame_rate = take.frame_rate;
    return item;
  }
  MW_ASSIGN_OR_RETURN(const ClipRecord clip, library.get_clip(owner.id));
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(clip.take_id));
  item.take_id = take.id;
  item.frames = {clip.begin_frame, clip.end_frame};
  item.frame_rate = take.frame_rate;
  return item;
}

Result<LibraryItem> find_take_range(const Library& library, int64_t take_id, const FrameRange& range) {
  MW_ASSIGN_OR_RETURN(LibraryItem item, find_library_item(library, ScoreOwner{ScoreOwner::Kind::Take, take_id}));
  item.frames = range;
  item.take_part = true;
  return item;
}

Result<ParsedMotion> load_item_motion(const Library& library, const LibraryItem& item) {
  MW_ASSIGN_OR_RETURN(ParsedMotion parsed, library.load_motion(item.take_id));
  if (item.owner.kind == ScoreOwner::Kind::Take && !item.take_part) return parsed;
  MW_ASSIGN_OR_RETURN(parsed.motion, extract_frames(parsed.motion, item.frames.begin, item.frames.end));
  return parsed;
}

Result<std::optional<Score>> load_own_score(const Library& library, const LibraryItem& item) {
  return library.load_score(item.owner);
}

Result<std::optional<Score>> find_item_score(const Library& library, const LibraryItem& item) {
  if (item.owner.kind == ScoreOwner::Kind::Clip) {
    MW_ASSIGN_OR_RETURN(std::optional<Score> own, library.load_score(item.owner));
    if (own) return own;
  }
  MW_ASSIGN_OR_RETURN(std::optional<Score> whole, library.load_score(ScoreOwner{ScoreOwner::Kind::Take, item.take_id}));
  if (!whole) return std::optional<Score>();
  if (item.owner.kind == ScoreOwner::Kind::Take && !item.take_part) return whole;
  return std::optional<Score>(
      trim_score(*whole, item.frames.begin_s(item.frame_rate), item.frames.end_s(item.frame_rate)));
}

Result<Score> generate_item_score(const Library& library, const LibraryItem& item, const GenerateOptions& options,
                                  std::vector<std::string>* warnings) {
  MW_ASSIGN_OR_RETURN(const ParsedMotion parsed, load_item_motion(library, item));
  MW_ASSIGN_OR_RETURN(Score score, generate_score(parsed.skeleton, parsed.motion, options, warnings));
  score.take_id = item.take_id;
  if (item.owner.kind == ScoreOwner::Kind::Clip) score.clip_id = item.owner.id;
  return score;
}

}  // namespace mw::workflow
