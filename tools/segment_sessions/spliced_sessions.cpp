#include "tools/segment_sessions/spliced_sessions.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "compose/composition.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace mw::sessions {
namespace {

struct PoolClip {
  const char* source;  // relative to the shared data folder
  const char* content;
};

// Bandai Namco Research Motiondataset 1: one content per file (the JSON beside it); the bows are one content in
// many styles. Clips shorter than SpliceSettings::min_part_s are dropped when the pool is read.
constexpr const char* kBandai = "bvh/bandai-dataset1/dataset-1_";
constexpr PoolClip kBandaiClips[] = {{"bow_active_001", "bow"},
                                     {"bow_angry_001", "bow"},
                                     {"bow_childish_001", "bow"},
                                     {"bow_chimpira_001", "bow"},
                                     {"bow_feminine_001", "bow"},
                                     {"bow_giant_001", "bow"},
                                     {"bow_happy_001", "bow"},
                                     {"bow_masculinity_001", "bow"},
                                     {"bow_musical_001", "bow"},
                                     {"bow_normal_001", "bow"},
                                     {"bow_not-confident_001", "bow"},
                                     {"bow_old_001", "bow"},
                                     {"bow_proud_001", "bow"},
                                     {"bow_sad_001", "bow"},
                                     {"bow_tired_001", "bow"},
                                     {"bye_normal_001", "bye"},
                                     {"byebye_normal_001", "byebye"},
                                     {"call_normal_001", "call"},
                                     {"call_normal_002", "call"},
                                     {"dance-short_normal_001", "dance"},
                                     {"guide_normal_001", "guide"},
                                     {"kick_normal_001", "kick"},
                                     {"punch_normal_001", "punch"},
                                     {"punch_normal_002", "punch"},
                                     {"respond_normal_001", "respond"},
                                     {"slash_normal_001", "slash"},
                                     {"slash_normal_002", "slash"},
                                     {"walk-left_normal_001", "walk-left"},
                                     {"walk-right_normal_001", "walk-right"},
                                     {"walk_normal_001", "walk"},
                                     {"dash_normal_001", "dash"},
                                     {"run_normal_001", "run"},
                                     {"walk-back_normal_001", "walk-back"},
                                     {"walk_normal_002", "walk"}};
// Other shared takes, on other rigs: retargeted onto the standard skeleton with the session's Bandai clips.
constexpr PoolClip kOtherClips[] = {{"bvh/cmu131/131_01.bvh", "start-walk-stop"},
                                    {"bvh/cmu131/131_03.bvh", "start-hop-stop"},
                                    {"bvh/wspr/walk.bvh", "walk"},
                                    {"bvh/cmu05-dance/005_02.bvh", "dance"},
                                    {"bvh/cmu05-dance/005_11.bvh", "dance"}};

struct LoadedClip {
  std::string source;
  std::string content;
  Skeleton skeleton;
  Motion motion;
};

// The Bandai clips first, then the other takes: a session that takes only Bandai clips draws from the first
// `bandai` entries.
struct Pool {
  std::vector<LoadedClip> clips;
  size_t bandai = 0;
};

Result<Pool> load_pool(const std::filesystem::path& shared, const SpliceSettings& settings) {
  std::vector<LoadedClip> pool;
  auto add = [&](const std::string& source, const char* content) -> Status {
    auto parsed = read_skeleton_motion(shared / source);
    if (!parsed) return parsed.error();
    if (parsed->motion.duration_s() < settings.min_part_s) return {};
    pool.push_back({source, content, std::move(parsed->skeleton), std::move(parsed->motion)});
    return {};
  };
  for (const PoolClip& clip : kBandaiClips) {
    if (auto status = add(std::string(kBandai) + clip.source + ".bvh", clip.content); !status) return status.error();
  }
  const size_t bandai = pool.size();
  for (const PoolClip& clip : kOtherClips) {
    if (auto status = add(clip.source, clip.content); !status) return status.error();
  }
  return Pool{std::move(pool), bandai};
}

// The clips of one session: a content unlike the one before (drawn uniformly among contents, then a clip of it),
// each clip once, long clips cut to a stretch of drawn length and start.
std::vector<SessionPart> draw_parts(std::span<const LoadedClip> pool, const SpliceSettings& settings, std::mt19937& rng,
                                    bool mixed, std::vector<int>& chosen) {
  std::vector<std::string> contents;
  for (const LoadedClip& clip : pool) {
    if (std::find(contents.begin(), contents.end(), clip.content) == contents.end()) contents.push_back(clip.content);
  }
  const int parts = std::uniform_int_distribution<int>(settings.min_parts, settings.max_parts)(rng);
  std::vector<SessionPart> out;
  chosen.clear();
  for (int k = 0; k < parts; ++k) {
    // A session starts with a Bandai clip (its frame rate, 30 fps, is the session's); a mixed session's second
    // clip is one of the other takes, so that every mixed session has one.
    std::vector<int> candidates;
    for (int i = 0; i < static_cast<int>(pool.size()); ++i) {
      const bool other = pool[i].source.rfind("bvh/bandai-dataset1/", 0) != 0;
      if ((k == 0 && other) || (mixed && k == 1 && !other)) continue;
      if (std::find(chosen.begin(), chosen.end(), i) != chosen.end()) continue;
      if (!out.empty() && pool[i].content == out.back().content) continue;
      candidates.push_back(i);
    }
    std::vector<std::string> open;
    for (int i : candidates) {
      if (std::find(open.begin(), open.end(), pool[i].content) == open.end()) open.push_back(pool[i].content);
    }
    const std::string content = open[std::uniform_int_distribution<size_t>(0, open.size() - 1)(rng)];
    std::vector<int> of_content;
    for (int i : candidates) {
      if (pool[i].content == content) of_content.push_back(i);
    }
    const int pick = of_content[std::uniform_int_distribution<size_t>(0, of_content.size() - 1)(rng)];
    const LoadedClip& clip = pool[pick];
    SessionPart part{clip.source, clip.content, 0, clip.motion.frame_count};
    if (clip.motion.duration_s() > settings.max_part_s) {
      const double length_s = std::uniform_real_distribution<double>(4.0, settings.max_part_s)(rng);
      const int length = static_cast<int>(std::lround(length_s * clip.motion.frame_rate));
      part.begin_frame = std::uniform_int_distribution<int>(0, clip.motion.frame_count - length)(rng);
      part.end_frame = part.begin_frame + length;
    }
    chosen.push_back(pick);
    out.push_back(part);
  }
  return out;
}

// Every clip onto the standard skeleton when the session mixes rigs.
Status retarget_if_mixed(std::vector<SourceClip>& clips) {
  bool mixed = false;
  for (const SourceClip& clip : clips)
    mixed = mixed || check_same_skeleton(clips[0].skeleton, clip.skeleton).ok() == false;
  if (!mixed) return {};
  for (SourceClip& clip : clips) {
    auto retargeted = retarget_to_standard(clip.skeleton, clip.motion, {}, clip.name);
    if (!retargeted) return retargeted.error();
    clip.skeleton = standard_skeleton();
    clip.motion = std::move(retargeted->motion);
  }
  return {};
}

Result<SplicedSession> splice_one(std::span<const LoadedClip> pool, const SpliceSettings& settings, int index,
                                  bool mixed) {
  std::mt19937 rng(settings.seed + static_cast<uint32_t>(index));
  std::vector<int> chosen;
  SplicedSession session;
  char name[32];
  std::snprintf(name, sizeof name, "spliced_%02d", index + 1);
  session.name = name;
  session.parts = draw_parts(pool, settings, rng, mixed, chosen);
  std::vector<SourceClip> clips;
  for (size_t k = 0; k < chosen.size(); ++k) {
    const LoadedClip& clip = pool[chosen[k]];
    auto stretch = extract_frames(clip.motion, session.parts[k].begin_frame, session.parts[k].end_frame);
    if (!stretch) return stretch.error();
    clips.push_back({clip.source, clip.skeleton, std::move(*stretch), std::nullopt});
  }
  if (auto status = retarget_if_mixed(clips); !status) return status.error();
  const double rate = clips[0].motion.frame_rate;
  std::vector<JoinSettings> joins(clips.size() - 1);
  for (JoinSettings& join : joins) {
    join.join = JoinMode::Best;
    join.search_window_s = 0.5;
    join.transition_frames =
        static_cast<int>(std::lround(std::uniform_real_distribution<double>(0.2, 0.4)(rng) * rate));
  }
  auto composed = compose_sequence(clips, joins);
  if (!composed) return Error{session.name + ": " + composed.error().message};
  session.skeleton = std::move(composed->skeleton);
  session.motion = std::move(composed->motion);
  const int band = static_cast<int>(std::lround(settings.tolerance_s * session.motion.frame_rate));
  session.labels.trial = session.name;
  session.labels.frame_count = session.motion.frame_count;
  for (size_t k = 0; k < composed->joins.size(); ++k) {
    const TransitionLayout& layout = composed->joins[k].layout;
    LabelledBoundary boundary;
    boundary.frame = (layout.transition_begin_frame + layout.transition_end_frame) / 2;
    boundary.window_lo = std::max(1, boundary.frame - band);
    boundary.window_hi = boundary.frame + band;
    boundary.label = session.parts[k].content;
    session.labels.boundaries.push_back(boundary);
  }
  return session;
}

}  // namespace

Result<std::vector<SplicedSession>> splice_sessions(const std::filesystem::path& shared_data,
                                                    const SpliceSettings& settings) {
  // Read once: the Bandai-only sessions draw from the pool's Bandai prefix.
  auto pool = load_pool(shared_data, settings);
  if (!pool) return pool.error();
  const std::span<const LoadedClip> mixed_pool(pool->clips);
  const std::span<const LoadedClip> bandai = mixed_pool.first(pool->bandai);
  std::vector<SplicedSession> sessions;
  for (int i = 0; i < settings.sessions; ++i) {
    const bool mixed = settings.mixed_every > 0 && (i + 1) % settings.mixed_every == 0;
    auto session = splice_one(mixed ? mixed_pool : bandai, settings, i, mixed);
    if (!session) return session.error();
    sessions.push_back(std::move(*session));
  }
  return sessions;
}

std::string write_session_labels(const std::vector<SplicedSession>& sessions) {
  std::string out = "trial,segment,label,start_frame,end_frame,end_window_lo,end_window_hi\n";
  for (const SplicedSession& session : sessions) {
    int start = 1;
    for (size_t k = 0; k < session.parts.size(); ++k) {
      const bool last = k == session.labels.boundaries.size();
      const int end = last ? session.labels.frame_count : session.labels.boundaries[k].frame;
      const int lo = last ? end : *session.labels.boundaries[k].window_lo;
      const int hi = last ? end : *session.labels.boundaries[k].window_hi;
      out += session.name + "," + std::to_string(k + 1) + "," + session.parts[k].content + "," + std::to_string(start) +
             "," + std::to_string(end) + "," + std::to_string(lo) + "," + std::to_string(hi) + "\n";
      start = end + 1;
    }
  }
  return out;
}

std::filesystem::path shared_data_beside(const std::filesystem::path& source_dir) {
  return source_dir.parent_path() / "shared" / "data";
}

}  // namespace mw::sessions
