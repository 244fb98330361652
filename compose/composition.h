// Composition of clips into one dance: per join, the transition search (or the paper's end-to-start join), the
// Ceres refinement of the window alignment, the interpolation policy and the spliced score.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "compose/alignment_refinement.h"
#include "compose/foot_planting.h"
#include "compose/interpolation.h"
#include "compose/transition_search.h"
#include "compose/window_alignment.h"
#include "laban/score.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

// The most frames a composition may have: 1,000,000, over two hours at 120 fps (so an hour-long take composes),
// and the most a clip is resampled up to meet the composition's rate (A's): 4 times its own (a 30 fps capture
// joined to a 120 fps one). Both are checked before any of the work is done: a short take at 10,000 fps once had a
// 120 fps B resampled to 400,000 frames (805 MB, more than two minutes).
inline constexpr int kMaxCompositionFrames = 1000000;
inline constexpr double kMaxUpsampling = 4.0;

// A clip to compose: its motion and, when it has one, its score (generated otherwise).
struct SourceClip {
  std::string name;  // "clip:3", "walk.bvh": names it in reports and generated scores
  Skeleton skeleton;
  Motion motion;
  std::optional<Score> score;
};

enum class JoinMode : unsigned char {
  Best,   // search the pair of end poses (A's last S seconds, B's first S seconds)
  End,    // the paper: A's last frame to B's first
  Fixed,  // the join frames given (a pinned recipe reproduces its result exactly)
};
std::string_view join_mode_name(JoinMode mode);  // "best", "end", "fixed"
Result<JoinMode> parse_join_mode(std::string_view name);
std::vector<std::string> join_mode_names();

// The most interpolation frames a join may ask for (83 s at 120 fps), for the command, recipes and the viewer.
inline constexpr int kMaxTransitionFrames = 10000;

// How one clip joins the one before. These defaults are the defaults of the command, of a recipe's join and of
// the viewer's POST /api/compose alike (docs/composition.md).
struct JoinSettings {
  InterpolationPolicy policy = InterpolationPolicy::AddFrameMix;
  int transition_frames = -1;  // h; -1: a quarter of a second at the motion's frame rate
  JoinMode join = JoinMode::Best;
  double search_window_s = 1.0;               // S
  RootMotion root_motion = RootMotion::Auto;  // hold with the linear blend, carry with the others
  TransitionBlend blend = TransitionBlend::Hermite;
  FeetPolicy feet = FeetPolicy::Keep;  // keep feet planted on both sides of the transition in place
  JoinFrames fixed_join;               // JoinMode::Fixed only
  WindowOptions window;                // joints empty: the body's key joints (joint roles), else all
  RefinementOptions refinement;
  TransitionSearchOptions search;  // frame_rate is set from the motion
  // Candidate end poses from the pose index (A's frame numbers in the motion composed so far); empty: a scan.
  std::vector<TransitionCandidates> candidates;
};

// Whether the settings are within their limits: frames -1 (the default) or 0-kMaxTransitionFrames, a search
// window of (0, 60] seconds, a fixed join's frames >= 0. Invalid otherwise, naming the field.
Status check_join_settings(const JoinSettings& settings);

// The frames in A for the transition's end pose, as a search range, for a policy and a search window.
struct JoinSearchPlan {
  TransitionSearchRange range;
  int transition_frames = 0;
};
// The clips' names for the errors: the one too short for the policy's frames is named ("take:1 is too short to join
// take:2 with 30 interpolation frames and the front policy: it has 20 frames; ...").
struct JoinNames {
  std::string_view a = "A";
  std::string_view b = "B";
};
Result<JoinSearchPlan> plan_join_search(int a_frame_count, int b_frame_count, double frame_rate,
                                        const JoinSettings& settings, const JoinNames& names = {});

struct JoinReport {
  std::string b_name;
  JoinFrames join;                    // A kept up to a_frame (frames of the motion composed so far), B from b_frame
  TransitionLayout layout;            // in the output's numbering
  RootAlignment b_alignment;          // applied to B: section 6.3 at the end poses
  double window_distance_m2 = 0.0;    // closed-form window distance at the end poses
  RefinedAlignment window_alignment;  // closed form and Ceres refinement of B's window onto A's
  int64_t pairs_evaluated = 0;        // by the search (0 for end and fixed joins)
  TransitionBlend blend = TransitionBlend::Hermite;
  FeetPolicy feet_policy = FeetPolicy::Keep;
  FootPlantReport feet;  // what FeetPolicy::Keep did
};

struct Composition {
  Skeleton skeleton;
  Motion motion;
  std::optional<Score> score;  // absent only when no score could be generated (see warnings)
  std::vector<JoinReport> joins;
  std::vector<std::string> warnings;
};

// The best join of B after A by the search alone (no refinement, no motion made): for ranking clips.
struct JoinCandidate {
  JoinFrames join;
  Transition end_poses;
  int64_t pairs_evaluated = 0;
};
Result<JoinCandidate> find_best_join(const SourceClip& a, const SourceClip& b, const JoinSettings& settings);

// The first clip, then each next one joined with its settings: joins.size() == clips.size() - 1. All clips must
// share A's skeleton (joint names and parents); a clip at another frame rate is resampled to the first's.
Result<Composition> compose_sequence(std::span<const SourceClip> clips, std::span<const JoinSettings> joins);

Result<Composition> compose_clips(const SourceClip& a, const SourceClip& b, const JoinSettings& settings);

// The comparison joints for windows: the distinct joints of the body's roles when at least six are known, else
// every joint.
std::vector<int> comparison_joints(const Skeleton& skeleton);

// Whether B can be joined to A: the same joints, by name, with the same parents. The message says what differs.
Status check_same_skeleton(const Skeleton& a, const Skeleton& b);

}  // namespace mw
