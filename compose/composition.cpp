#include "compose/composition.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "compose/score_splice.h"
#include "motion/enum_names.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "motion/motion_ops.h"
#include "motion/text_scan.h"

namespace mw {

namespace {

constexpr EnumName<JoinMode> kJoinModes[] = {
    {JoinMode::Best, "best"}, {JoinMode::End, "end"}, {JoinMode::Fixed, "fixed"}};

}  // namespace

std::string_view join_mode_name(JoinMode mode) { return enum_name(kJoinModes, mode); }
Result<JoinMode> parse_join_mode(std::string_view name) { return parse_enum_name(kJoinModes, name, "join"); }
std::vector<std::string> join_mode_names() { return enum_names(kJoinModes); }

Status check_join_settings(const JoinSettings& settings) {
  if (settings.transition_frames < -1 || settings.transition_frames > kMaxTransitionFrames) {
    return Error{"frames must be a whole number 0-" + std::to_string(kMaxTransitionFrames) + ", not " +
                     std::to_string(settings.transition_frames),
                 ErrorKind::Invalid};
  }
  if (!std::isfinite(settings.search_window_s) || settings.search_window_s <= 0 || settings.search_window_s > 60) {
    return Error{"search_window_s must be more than 0 and at most 60 seconds", ErrorKind::Invalid};
  }
  if (settings.join == JoinMode::Fixed && (settings.fixed_join.a_frame < 0 || settings.fixed_join.b_frame < 0)) {
    return Error{"a fixed join's a_frame and b_frame must be frame numbers >= 0", ErrorKind::Invalid};
  }
  return {};
}

std::vector<int> comparison_joints(const Skeleton& skeleton) {
  const JointRoleMap roles = map_joint_roles(skeleton);
  std::set<int> distinct;
  for (int joint : roles.joints) {
    if (joint >= 0) distinct.insert(joint);
  }
  if (distinct.size() >= 6) return {distinct.begin(), distinct.end()};
  std::vector<int> all(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) all[j] = j;
  return all;
}

Status check_same_skeleton(const Skeleton& a, const Skeleton& b) {
  if (a.joint_count() != b.joint_count()) {
    return Error{"the skeletons differ: " + std::to_string(a.joint_count()) + " joints and " +
                 std::to_string(b.joint_count())};
  }
  for (int j = 0; j < a.joint_count(); ++j) {
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent) {
      return Error{"the skeletons differ at joint " + std::to_string(j) + ": '" + a.joints[j].name + "' and '" +
                   b.joints[j].name + "'"};
    }
  }
  return {};
}

namespace {

int resolve_transition_frames(const JoinSettings& settings, double frame_rate) {
  return settings.transition_frames >= 0 ? settings.transition_frames : int(std::lround(0.25 * frame_rate));
}

}  // namespace

Result<JoinSearchPlan> plan_join_search(int a_frame_count, int b_frame_count, double frame_rate,
                                        const JoinSettings& settings, const JoinNames& names) {
  JoinSearchPlan plan;
  const int h = plan.transition_frames = resolve_transition_frames(settings, frame_rate);
  if (!(settings.search_window_s > 0)) return Error{"the search window must be > 0 s"};
  const int window_frames = std::max(1, int(std::lround(settings.search_window_s * frame_rate)));
  // Join frames: A's in its last S seconds, B's in its first S seconds; the end poses follow from the policy.
  int a_begin = std::max(0, a_frame_count - window_frames), a_end = a_frame_count;
  int b_begin = 0, b_end = std::min(b_frame_count, window_frames);
  switch (settings.policy) {
    case InterpolationPolicy::FrontFrameMix:  // the interpolation starts h frames before A's join
      a_begin = std::max(0, a_begin - h);
      a_end = a_frame_count - h;
      break;
    case InterpolationPolicy::BackFrameMix:  // and ends h frames after B's
      b_begin = h;
      b_end = std::min(b_frame_count, b_end + h);
      break;
    case InterpolationPolicy::AddFrameMix:
      break;
  }
  // The clip that leaves no joining frame is named: A when the front policy takes its last h frames, B when the
  // back policy takes B's first h.
  const bool a_short = a_begin >= a_end;
  if (a_short || b_begin >= b_end) {
    const int frames = a_short ? a_frame_count : b_frame_count;
    return Error{std::string(a_short ? names.a : names.b) + " is too short to join " +
                     std::string(a_short ? names.b : names.a) + " with " + std::to_string(h) +
                     " interpolation frames and the " + std::string(policy_name(settings.policy)) + " policy: it has " +
                     std::to_string(frames) + (frames == 1 ? " frame" : " frames") +
                     "; give fewer interpolation frames or another policy",
                 ErrorKind::Invalid};
  }
  plan.range = {a_begin, a_end, b_begin, b_end};
  return plan;
}

namespace {

// Global positions of the frames [first, first + frames) of a motion: what a search over part of it and the windows
// around its end poses read. A part reaching `margin` frames beyond the frames asked for (or to the clip's edge)
// gives those frames the same windows and velocities as the whole clip would.
struct PositionsPart {
  int first = 0;
  int frames = 0;
  std::vector<float> positions;
};

Result<PositionsPart> positions_part(const Skeleton& skeleton, const Motion& motion, int begin, int end, int margin) {
  PositionsPart part;
  part.first = std::max(0, begin - margin);
  const int last = std::min(motion.frame_count, end + margin);
  part.frames = last - part.first;
  MW_ASSIGN_OR_RETURN(const Motion frames, extract_frames(motion, part.first, last));
  part.positions = global_positions(skeleton, frames);
  return part;
}

// How far a window (and the central difference of its velocities) reaches from its centre.
int window_margin(const WindowSampling& sampling) {
  int reach = 0;
  for (int offset : sampling.offsets_frames) reach = std::max(reach, std::abs(offset));
  return reach + 1;
}

struct ClipInput {
  const Skeleton& skeleton;
  const Motion& motion;
};

// The search over A's and B's parts in the plan's range only: the features of a whole 10,000-frame clip cost more
// than the search itself.
Result<JoinCandidate> search_best_join(const ClipInput& a, const ClipInput& b, const WindowSampling& sampling,
                                       const JoinSettings& settings) {
  const double frame_rate = a.motion.frame_rate;
  MW_ASSIGN_OR_RETURN(const JoinSearchPlan plan,
                      plan_join_search(a.motion.frame_count, b.motion.frame_count, frame_rate, settings));
  const int margin = window_margin(sampling);
  MW_ASSIGN_OR_RETURN(const PositionsPart a_part,
                      positions_part(a.skeleton, a.motion, plan.range.a_begin, plan.range.a_end, margin));
  MW_ASSIGN_OR_RETURN(const PositionsPart b_part,
                      positions_part(b.skeleton, b.motion, plan.range.b_begin, plan.range.b_end, margin));
  const WindowFeatures a_features =
      build_window_features(a_part.positions, a_part.frames, a.motion.joint_count, sampling);
  const WindowFeatures b_features =
      build_window_features(b_part.positions, b_part.frames, b.motion.joint_count, sampling);
  const TransitionSearchRange range{plan.range.a_begin - a_part.first, plan.range.a_end - a_part.first,
                                    plan.range.b_begin - b_part.first, plan.range.b_end - b_part.first};
  // Candidates in the parts' numbering; those outside the parts cannot be in the range.
  std::vector<TransitionCandidates> candidates;
  for (const TransitionCandidates& c : settings.candidates) {
    if (c.a_frame < a_part.first || c.a_frame >= a_part.first + a_part.frames) continue;
    TransitionCandidates shifted{c.a_frame - a_part.first, {}};
    for (int j : c.b_frames) {
      if (j >= b_part.first && j < b_part.first + b_part.frames) shifted.b_frames.push_back(j - b_part.first);
    }
    candidates.push_back(std::move(shifted));
  }
  if (!settings.candidates.empty() && candidates.empty())
    return Error{"none of the candidate pairs lies inside the search range"};
  TransitionSearchOptions search = settings.search;
  search.frame_rate = frame_rate;
  MW_ASSIGN_OR_RETURN(const TransitionSearchResult found,
                      find_transitions(a_features, b_features, range, search, candidates));
  if (found.transitions.empty()) return Error{"the transition search found no pair of end poses"};
  JoinCandidate candidate;
  candidate.end_poses = found.transitions.front();
  candidate.end_poses.a_frame += a_part.first;
  candidate.end_poses.b_frame += b_part.first;
  candidate.pairs_evaluated = found.pairs_evaluated;
  candidate.join = join_for_end_poses(settings.policy, plan.transition_frames, candidate.end_poses.a_frame,
                                      candidate.end_poses.b_frame);
  return candidate;
}

// The clip at the composition's frame rate; refused, before it is made, when it would be longer than a
// composition may be.
Result<Motion> at_frame_rate(const Motion& motion, double frame_rate) {
  const bool same_rate = std::abs(motion.frame_rate - frame_rate) <= 1e-6 * frame_rate;
  const int64_t frames = same_rate ? motion.frame_count : resampled_frame_count(motion, frame_rate);
  if (!same_rate && frame_rate > kMaxUpsampling * motion.frame_rate) {
    return Error{"resampling from " + format_fixed(motion.frame_rate, 2) + " to the composition's " +
                     format_fixed(frame_rate, 2) + " fps (A's rate) would make " + std::to_string(frames) +
                     " frames, " + format_fixed(frame_rate / motion.frame_rate, 1) +
                     " times its own rate; a clip is resampled to at most " + format_fixed(kMaxUpsampling, 0) +
                     " times its rate (put the clip of the higher rate second, or resample A first)",
                 ErrorKind::Invalid};
  }
  if (frames > kMaxCompositionFrames) {
    std::string what = std::to_string(frames) + " frames";
    if (!same_rate)
      what +=
          " when resampled from " + format_fixed(motion.frame_rate, 2) + " to " + format_fixed(frame_rate, 2) + " fps";
    return Error{what + ", more than the " + std::to_string(kMaxCompositionFrames) + " a composition may have"};
  }
  if (same_rate) return motion;
  return resample(motion, frame_rate);
}

// Refuses a join whose output would be longer than a composition may be, before it is made.
Status check_composed_length(const TransitionLayout& layout) {
  if (layout.output_frames <= kMaxCompositionFrames) return {};
  return Error{"the join would make " + std::to_string(layout.output_frames) + " frames, more than the " +
               std::to_string(kMaxCompositionFrames) + " a composition may have"};
}

WindowSampling sampling_for(const Skeleton& skeleton, const Motion& motion, const JoinSettings& settings) {
  WindowOptions window = settings.window;
  if (window.joints.empty()) window.joints = comparison_joints(skeleton);
  return make_window_sampling(motion.frame_rate, motion.joint_count, window);
}

Result<Score> score_or_generated(const SourceClip& clip, const Motion& motion, std::vector<std::string>& warnings) {
  if (clip.score) return *clip.score;
  auto generated = generate_motion_score(clip.skeleton, motion, 0, motion.frame_count, clip.name);
  if (generated) warnings.push_back(clip.name + ": no score given; generated one from the motion");
  return generated;
}

// The join frames the settings' mode chooses, and for a search the pairs it evaluated, into the report.
Status choose_join(JoinReport& report, const ClipInput& a, const ClipInput& b, const WindowSampling& sampling,
                   const JoinSettings& settings) {
  switch (settings.join) {
    case JoinMode::End:
      report.join = {a.motion.frame_count - 1, 0};
      break;
    case JoinMode::Fixed:
      report.join = settings.fixed_join;
      break;
    case JoinMode::Best: {
      auto best = search_best_join(a, b, sampling, settings);
      if (!best) return best.error();
      report.pairs_evaluated = best->pairs_evaluated;
      report.join = best->join;
      break;
    }
  }
  return {};
}

// A and B joined at `join` with the settings' interpolation of h frames; refused, before it is made, when it
// would be longer than a composition may be.
Result<ComposedMotion> compose_join(const Skeleton& skeleton, const Motion& a_motion, const Motion& b_motion,
                                    JoinFrames join, const JoinSettings& settings, int h) {
  auto layout = plan_transition(a_motion.frame_count, b_motion.frame_count, join, settings.policy, h);
  if (!layout) return layout.error();
  if (Status fits = check_composed_length(*layout); !fits) return fits.error();
  InterpolationOptions interpolation;
  interpolation.policy = settings.policy;
  interpolation.transition_frames = h;
  interpolation.root_motion = settings.root_motion;
  interpolation.blend = settings.blend;
  interpolation.body_root = find_body_root(skeleton);
  return compose_motions(a_motion, b_motion, join, interpolation);
}

// The window alignment at the report's end poses: closed form, then Ceres.
Status align_windows(JoinReport& report, const ClipInput& a, const ClipInput& b, const WindowSampling& sampling,
                     const JoinSettings& settings) {
  const double frame_rate = a.motion.frame_rate;
  const int margin = window_margin(sampling), a_pose = report.layout.a_pose_frame, b_pose = report.layout.b_pose_frame;
  auto a_part = positions_part(a.skeleton, a.motion, a_pose, a_pose + 1, margin);
  auto b_part = positions_part(b.skeleton, b.motion, b_pose, b_pose + 1, margin);
  if (!a_part || !b_part) return (a_part ? b_part : a_part).error();
  const WindowPoints points =
      sample_window_points(a_part->positions, a_part->frames, a_pose - a_part->first, b_part->positions, b_part->frames,
                           b_pose - b_part->first, a.motion.joint_count, frame_rate, sampling);
  const WindowMatch closed_form = fit_rigid_2d(points.a_positions, points.b_positions, points.weights);
  report.window_distance_m2 = closed_form.distance_m2;
  auto refined = refine_alignment(points, closed_form.alignment, settings.refinement);
  if (!refined) return refined.error();
  report.window_alignment = *refined;
  return {};
}

// The composition's score after the join, when it has one: A's so far, the transition's generated (h >= 2), B's
// given or generated. Without B's, the composition has none from here on.
void splice_composed_score(Composition& composition, const SourceClip& b, const Motion& b_motion,
                           const Motion& composed, const TransitionLayout& layout, int h, double frame_rate) {
  if (!composition.score) return;
  auto b_score = score_or_generated(b, b_motion, composition.warnings);
  Score transition_score;
  if (h >= 2) {
    auto generated = generate_motion_score(composition.skeleton, composed, layout.transition_begin_frame,
                                           layout.transition_end_frame, "transition to " + b.name);
    if (generated) {
      transition_score = std::move(*generated);
    } else {
      composition.warnings.push_back("transition to " + b.name + ": no score: " + generated.error().message);
    }
  }
  if (b_score) {
    composition.score = splice_scores(*composition.score, transition_score, *b_score, layout, frame_rate);
  } else {
    composition.warnings.push_back(b.name + ": no score: " + b_score.error().message);
    composition.score.reset();
  }
}

// Joins `b` to the composition so far, whose end is the clip named `a_name`. Errors of the join name both clips
// ("take:1 then take:2: ...", A first), and the search's "too short" names the clip that is.
Status join_into(Composition& composition, const std::string& a_name, const SourceClip& b,
                 const JoinSettings& settings) {
  if (Status same = check_same_skeleton(composition.skeleton, b.skeleton); !same) {
    return Error{b.name + ": " + same.error().message};
  }
  const Motion& a_motion = composition.motion;
  const double frame_rate = a_motion.frame_rate;
  auto resampled = at_frame_rate(b.motion, frame_rate);
  if (!resampled) return Error{b.name + ": " + resampled.error().message};
  if (resampled->frame_rate != b.motion.frame_rate) {
    composition.warnings.push_back(b.name + ": resampled from " + std::to_string(b.motion.frame_rate) + " to " +
                                   std::to_string(frame_rate) + " fps");
  }
  const Motion& b_motion = *resampled;
  const int h = resolve_transition_frames(settings, frame_rate);
  const ClipInput a_clip{composition.skeleton, a_motion};
  const ClipInput b_clip{b.skeleton, b_motion};

  const WindowSampling sampling = sampling_for(composition.skeleton, a_motion, settings);
  const std::string both = a_name + " then " + b.name + ": ";
  if (settings.join == JoinMode::Best) {
    const JoinNames names{a_name, b.name};
    if (auto plan = plan_join_search(a_motion.frame_count, b_motion.frame_count, frame_rate, settings, names); !plan)
      return plan.error();
  }

  JoinReport report;
  report.b_name = b.name;
  if (Status chosen = choose_join(report, a_clip, b_clip, sampling, settings); !chosen) {
    return with_context(both, chosen.error());
  }
  auto composed = compose_join(composition.skeleton, a_motion, b_motion, report.join, settings, h);
  if (!composed) return with_context(both, composed.error());
  report.layout = composed->layout;
  report.b_alignment = composed->b_alignment;
  report.blend = settings.blend;
  report.feet_policy = settings.feet;
  if (settings.feet == FeetPolicy::Keep)
    report.feet = plant_feet(composition.skeleton, composed->motion, report.layout);
  if (Status aligned = align_windows(report, a_clip, b_clip, sampling, settings); !aligned) {
    return with_context(both, aligned.error());
  }
  splice_composed_score(composition, b, b_motion, composed->motion, report.layout, h, frame_rate);
  composition.motion = std::move(composed->motion);
  composition.joins.push_back(std::move(report));
  return {};
}

}  // namespace

Result<Composition> compose_sequence(std::span<const SourceClip> clips, std::span<const JoinSettings> joins) {
  if (clips.empty()) return Error{"a composition needs at least one clip"};
  if (joins.size() + 1 != clips.size()) {
    return Error{std::to_string(clips.size()) + " clips need " + std::to_string(clips.size() - 1) +
                 " join settings, not " + std::to_string(joins.size())};
  }
  Composition composition;
  composition.skeleton = clips[0].skeleton;
  composition.motion = clips[0].motion;
  if (!(composition.motion.frame_rate > 0) || composition.motion.frame_count < 1) {
    return Error{clips[0].name + ": the motion is empty"};
  }
  auto first_score = score_or_generated(clips[0], composition.motion, composition.warnings);
  if (first_score) {
    composition.score = std::move(*first_score);
  } else {
    composition.warnings.push_back(clips[0].name + ": no score: " + first_score.error().message);
  }
  for (size_t k = 1; k < clips.size(); ++k) {
    if (Status joined = join_into(composition, clips[k - 1].name, clips[k], joins[k - 1]); !joined) {
      return joined.error();
    }
  }
  return composition;
}

Result<JoinCandidate> find_best_join(const SourceClip& a, const SourceClip& b, const JoinSettings& settings) {
  if (Status same = check_same_skeleton(a.skeleton, b.skeleton); !same) return same.error();
  if (!(a.motion.frame_rate > 0) || a.motion.frame_count < 1) return Error{a.name + ": the motion is empty"};
  auto b_motion = at_frame_rate(b.motion, a.motion.frame_rate);
  if (!b_motion) return b_motion.error();
  JoinSettings search_settings = settings;
  search_settings.join = JoinMode::Best;
  return search_best_join({a.skeleton, a.motion}, {b.skeleton, *b_motion}, sampling_for(a.skeleton, a.motion, settings),
                          search_settings);
}

Result<Composition> compose_clips(const SourceClip& a, const SourceClip& b, const JoinSettings& settings) {
  const SourceClip clips[] = {a, b};
  const JoinSettings joins[] = {settings};
  return compose_sequence(clips, joins);
}

}  // namespace mw
