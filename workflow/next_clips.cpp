#include "workflow/next_clips.h"

#include <algorithm>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "workflow/clip_source.h"
#include "workflow/motion_encoding.h"
#include "workflow/next_candidates.h"

namespace mw::workflow {
namespace {

// The clip on the standard skeleton (as it is when it is on it already).
Result<SourceClip> on_standard(SourceClip clip) {
  if (same_rig(clip.skeleton, standard_skeleton())) return clip;
  MW_ASSIGN_OR_RETURN(RetargetedMotion retargeted, retarget_to_standard(clip.skeleton, clip.motion, {}, clip.name));
  clip.skeleton = standard_skeleton();
  clip.motion = std::move(retargeted.motion);
  return clip;
}

// What a candidate is: its take and label.
Status describe(RankedClip& ranked, const ClipRef& ref, const Library& library) {
  if (ref.kind == ClipRef::Kind::Clip) {
    MW_ASSIGN_OR_RETURN(const ClipRecord clip, library.get_clip(ref.id));
    ranked.take_id = clip.take_id;
    ranked.label = clip.label;
    return {};
  }
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(ref.id));
  ranked.take_id = take.id;
  ranked.label = take.dance_title.empty() ? take.source_name : take.dance_title;
  return {};
}

}  // namespace

Result<NextClips> rank_next_clips(const SourceClip& a, std::string_view a_ref, const Library& library,
                                  const JoinSettings& settings, int k) {
  if (k < 1) return Error{"the number of clips to list must be >= 1, not " + std::to_string(k)};
  // Every clip, and every take without clips, but none that overlaps the reference's own frames.
  MW_ASSIGN_OR_RETURN(const ClipRef reference, parse_clip_ref(a_ref));
  MW_ASSIGN_OR_RETURN(const std::vector<std::string> refs, list_next_candidates(library, reference));
  JoinSettings best = settings;
  best.join = JoinMode::Best;
  const LibraryAccess access = [&library]() -> const Library* { return &library; };
  NextClips out;
  std::optional<SourceClip> a_standard;  // made the first time a candidate of another rig needs it
  for (const std::string& ref : refs) {
    if (ref == a_ref) continue;
    MW_ASSIGN_OR_RETURN(SourceClip b, resolve_clip_source(ref, access));
    RankedClip ranked;
    ranked.ref = ref;
    ranked.retargeted = !same_rig(a.skeleton, b.skeleton);
    if (ranked.retargeted) {
      if (!a_standard) {
        MW_ASSIGN_OR_RETURN(a_standard, on_standard(a));
      }
      MW_ASSIGN_OR_RETURN(b, on_standard(std::move(b)));
    }
    auto candidate = find_best_join(ranked.retargeted ? *a_standard : a, b, best);
    if (!candidate) {
      ++out.skipped;
      continue;
    }
    MW_ASSIGN_OR_RETURN(const ClipRef parsed, parse_clip_ref(ref));
    MW_TRY(describe(ranked, parsed, library));
    ranked.candidate = std::move(*candidate);
    out.ranked.push_back(std::move(ranked));
  }
  std::stable_sort(out.ranked.begin(), out.ranked.end(), [](const RankedClip& x, const RankedClip& y) {
    return x.candidate.end_poses.distance_m2 < y.candidate.end_poses.distance_m2;
  });
  if (int(out.ranked.size()) > k) out.ranked.resize(size_t(k));
  return out;
}

}  // namespace mw::workflow
