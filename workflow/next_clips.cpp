#include "workflow/next_clips.h"

#include <algorithm>

#include "workflow/clip_source.h"
#include "workflow/next_candidates.h"

namespace mw::workflow {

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
  for (const std::string& ref : refs) {
    if (ref == a_ref) continue;
    MW_ASSIGN_OR_RETURN(const SourceClip b, resolve_clip_source(ref, access));
    auto candidate = find_best_join(a, b, best);
    if (!candidate) {
      ++out.skipped;
      continue;
    }
    out.ranked.push_back({ref, std::move(*candidate)});
  }
  std::stable_sort(out.ranked.begin(), out.ranked.end(), [](const RankedClip& x, const RankedClip& y) {
    return x.candidate.end_poses.distance_m2 < y.candidate.end_poses.distance_m2;
  });
  if (int(out.ranked.size()) > k) out.ranked.resize(size_t(k));
  return out;
}

}  // namespace mw::workflow
