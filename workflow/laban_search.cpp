#include "workflow/laban_search.h"

#include <algorithm>
#include <map>

namespace mw::workflow {
namespace {

// Shorter than any frame (10,000 fps at most): spans closer than this touch, they do not overlap.
constexpr double kTimeEpsilonS = 1e-6;

// One match of one stored score, moved into its take's time.
struct TakeMatch {
  int64_t take_id = 0;
  int64_t score_id = 0;
  double begin_s = 0.0;
  double end_s = 0.0;
  double gap_s = 0.0;
};

bool better(double gap_a, double length_a, double gap_b, double length_b) {
  if (gap_a != gap_b) return gap_a < gap_b;
  return length_a > length_b;
}

// How much two spans share; a zero-length span shares its instant with a span that contains it.
double overlap_s(double begin_a, double end_a, double begin_b, double end_b) {
  const double shared = std::min(end_a, end_b) - std::max(begin_a, begin_b);
  if (shared > kTimeEpsilonS) return shared;
  const bool instant_a = end_a - begin_a <= kTimeEpsilonS, instant_b = end_b - begin_b <= kTimeEpsilonS;
  if ((instant_a || instant_b) && shared > -kTimeEpsilonS) return kTimeEpsilonS;  // an instant inside the other
  return 0.0;
}

struct Catalogue {
  std::map<int64_t, double> frame_rate;                        // take id -> frames per second
  std::map<int64_t, const ClipRecord*> clip;                   // clip id -> clip
  std::map<int64_t, std::vector<const ClipRecord*>> clips_of;  // take id -> its clips, by begin frame
  std::map<int64_t, int64_t> clip_of_score;                    // a clip's score id -> the clip id
};

Result<std::vector<TakeMatch>> matches_in_take_time(const std::vector<StoredScore>& scores, Catalogue& catalogue,
                                                    const Query& query, const LabanQueryOptions& options) {
  std::vector<TakeMatch> out;
  for (const StoredScore& stored : scores) {
    double offset_s = 0.0;  // where the score's time 0 is in its take
    if (stored.owner.kind == ScoreOwner::Kind::Clip) {
      const auto clip = catalogue.clip.find(stored.owner.id);
      const auto rate = catalogue.frame_rate.find(stored.take_id);
      if (clip == catalogue.clip.end() || rate == catalogue.frame_rate.end() || !(rate->second > 0)) {
        return Error{"score " + std::to_string(stored.id) + " belongs to clip " + std::to_string(stored.owner.id) +
                     ", which the library does not hold; run motionwave check"};
      }
      offset_s = clip->second->begin_frame / rate->second;
      catalogue.clip_of_score[stored.id] = stored.owner.id;
    }
    for (const QueryMatch& match : match_query(query, stored.score, options)) {
      out.push_back({stored.take_id, stored.id, match.begin_s + offset_s, match.end_s + offset_s, match.gap_s});
    }
  }
  // Best first, so that the best match of a moment founds it.
  std::stable_sort(out.begin(), out.end(), [](const TakeMatch& a, const TakeMatch& b) {
    if (a.gap_s != b.gap_s || a.end_s - a.begin_s != b.end_s - b.begin_s) {
      return better(a.gap_s, a.end_s - a.begin_s, b.gap_s, b.end_s - b.begin_s);
    }
    if (a.take_id != b.take_id) return a.take_id < b.take_id;
    return a.begin_s < b.begin_s;
  });
  return out;
}

// Merges each match into the moment of its take, from another score, that it overlaps most; a score's own matches
// stay apart (two `then` sequences of one score may overlap and are two moments).
std::vector<LabanMoment> merge_into_moments(const std::vector<TakeMatch>& matches) {
  std::vector<LabanMoment> moments;
  std::map<int64_t, std::vector<size_t>> moments_of;  // take id -> its moments
  for (const TakeMatch& match : matches) {
    LabanMoment* best = nullptr;
    double best_overlap = 0.0;
    std::vector<size_t>& of_take = moments_of[match.take_id];
    for (size_t index : of_take) {
      LabanMoment& moment = moments[index];
      if (std::find(moment.score_ids.begin(), moment.score_ids.end(), match.score_id) != moment.score_ids.end()) {
        continue;
      }
      const double shared = overlap_s(moment.begin_s, moment.end_s, match.begin_s, match.end_s);
      if (shared > best_overlap) {
        best_overlap = shared;
        best = &moment;
      }
    }
    if (!best) {
      of_take.push_back(moments.size());
      LabanMoment moment;
      moment.take_id = match.take_id;
      moment.begin_s = match.begin_s;
      moment.end_s = match.end_s;
      moment.gap_s = match.gap_s;
      moment.score_ids = {match.score_id};
      moment.matches = 1;
      moments.push_back(std::move(moment));
      continue;
    }
    best->begin_s = std::min(best->begin_s, match.begin_s);
    best->end_s = std::max(best->end_s, match.end_s);
    best->gap_s = std::min(best->gap_s, match.gap_s);
    best->score_ids.push_back(match.score_id);
    ++best->matches;
  }
  return moments;
}

void attach_clips(LabanMoment& moment, const Catalogue& catalogue) {
  std::sort(moment.score_ids.begin(), moment.score_ids.end());
  const auto rate = catalogue.frame_rate.find(moment.take_id);
  const auto clips = catalogue.clips_of.find(moment.take_id);
  if (rate == catalogue.frame_rate.end() || clips == catalogue.clips_of.end() || !(rate->second > 0)) return;
  for (const ClipRecord* clip : clips->second) {
    const double begin_s = clip->begin_frame / rate->second, end_s = clip->end_frame / rate->second;
    if (overlap_s(begin_s, end_s, moment.begin_s, moment.end_s) <= 0.0) continue;
    // Only the part inside the clip is of the clip: its time outside [0, duration] names no frame of it.
    moment.clips.push_back(
        {clip->id, std::max(moment.begin_s, begin_s) - begin_s, std::min(moment.end_s, end_s) - begin_s});
    if (!moment.clip_id && begin_s <= moment.begin_s + kTimeEpsilonS && moment.begin_s < end_s) {
      moment.clip_id = clip->id;
    }
  }
  for (int64_t score_id : moment.score_ids) {
    if (const auto scored = catalogue.clip_of_score.find(score_id); scored != catalogue.clip_of_score.end()) {
      moment.clip_id = scored->second;
      return;
    }
  }
  if (!moment.clip_id && !moment.clips.empty()) moment.clip_id = moment.clips.front().clip_id;
}

}  // namespace

Result<LabanSearch> find_laban_moments(const Library& library, const Query& query, const LabanQueryOptions& options,
                                       int limit) {
  std::vector<StoredScore> scores;
  std::vector<TakeRecord> takes;
  std::vector<ClipRecord> clips;
  // One snapshot: read apart, a `segment --force` between the reads leaves scores of clips the list lacks.
  MW_TRY(library.read_transaction([&]() -> Status {
    MW_ASSIGN_OR_RETURN(scores, library.list_scores());
    MW_ASSIGN_OR_RETURN(takes, library.list_takes());
    MW_ASSIGN_OR_RETURN(clips, library.list_clips());
    return {};
  }));
  Catalogue catalogue;
  for (const TakeRecord& take : takes) catalogue.frame_rate[take.id] = take.frame_rate;
  for (const ClipRecord& clip : clips) {  // list_clips orders by take, begin frame, id
    catalogue.clip[clip.id] = &clip;
    catalogue.clips_of[clip.take_id].push_back(&clip);
  }
  MW_ASSIGN_OR_RETURN(const std::vector<TakeMatch> matches, matches_in_take_time(scores, catalogue, query, options));
  LabanSearch search;
  search.score_count = static_cast<int>(scores.size());
  search.match_count = static_cast<int>(matches.size());
  search.moments = merge_into_moments(matches);
  std::stable_sort(search.moments.begin(), search.moments.end(), [](const LabanMoment& a, const LabanMoment& b) {
    if (a.gap_s != b.gap_s || a.end_s - a.begin_s != b.end_s - b.begin_s) {
      return better(a.gap_s, a.end_s - a.begin_s, b.gap_s, b.end_s - b.begin_s);
    }
    if (a.take_id != b.take_id) return a.take_id < b.take_id;
    return a.begin_s < b.begin_s;
  });
  if (search.moments.size() > static_cast<size_t>(std::max(limit, 0))) search.moments.resize(std::max(limit, 0));
  for (LabanMoment& moment : search.moments) attach_clips(moment, catalogue);
  return search;
}

}  // namespace mw::workflow
