#include "workflow/segment_take.h"

#include <filesystem>
#include <string>

#include "laban/splice.h"

namespace mw::workflow {
namespace {

std::string take_name(const TakeRecord& take) {
  const std::filesystem::path name(take.source_name);
  return name.stem().empty() ? "take " + std::to_string(take.id) : name.stem().string();
}

}  // namespace

Result<SegmentedTake> segment_take_into_clips(Library& library, const TakeRecord& take, const ParsedMotion& parsed,
                                              const SegmentOptions& options, bool dry_run, bool orphan_unpinned) {
  MW_ASSIGN_OR_RETURN(const Segmentation segmentation, segment_motion(parsed.skeleton, parsed.motion, options));
  SegmentedTake out;
  out.boundaries = segmentation.boundaries;
  out.units = segmentation.units(parsed.motion.frame_count);
  const std::string method(segment_method_name(options.method));
  const std::string parameters = to_json(options);
  const std::string name = take_name(take);
  for (size_t i = 0; i < out.units.size(); ++i) {
    ClipSpec clip;
    clip.begin_frame = out.units[i].begin_frame;
    clip.end_frame = out.units[i].end_frame;
    clip.label = name + " #" + std::to_string(i + 1);
    clip.method = method;
    clip.parameters_json = parameters;
    out.clips.push_back(std::move(clip));
  }
  if (dry_run) {
    MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> replaced,
                        library.list_clips({.take_id = take.id, .method = method}));
    for (const ClipRecord& clip : replaced) {
      MW_ASSIGN_OR_RETURN(std::vector<CompositionUse> uses,
                          library.find_compositions_using({ScoreOwner::Kind::Clip, clip.id}));
      out.compositions.insert(out.compositions.end(), uses.begin(), uses.end());
    }
    return out;
  }
  // A take with a score gives each clip its slice of it, from the clip's start; written with the clips.
  MW_ASSIGN_OR_RETURN(const std::optional<Score> score,
                      library.load_score(ScoreOwner{ScoreOwner::Kind::Take, take.id}));
  if (score) {
    for (ClipSpec& clip : out.clips) {
      clip.score = trim_score(*score, clip.begin_frame / take.frame_rate, clip.end_frame / take.frame_rate);
      clip.score_source = "segmented from take " + std::to_string(take.id);
    }
  }
  MW_ASSIGN_OR_RETURN(ClipReplacement replacement,
                      library.replace_clips_made_by(take.id, method, out.clips, orphan_unpinned));
  out.clip_ids = std::move(replacement.ids);
  out.compositions = std::move(replacement.compositions);
  out.scores = std::move(replacement.scores);
  out.replaced = replacement.replaced;
  out.scored = score ? static_cast<int>(out.clips.size()) : 0;
  return out;
}

}  // namespace mw::workflow
