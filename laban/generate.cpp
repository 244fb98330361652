#include "laban/generate.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "laban/body_frame.h"
#include "motion/body_frame.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

using R = JointRole;
using P = BodyPart;
using Sign = std::optional<DirectionSign>;

class Positions {
 public:
  Positions(std::span<const float> data, int joints) : data_(data), joints_(joints) {}
  Eigen::Vector3f at(int frame, int joint) const {
    const float* p = &data_[3 * (static_cast<size_t>(frame) * joints_ + joint)];
    return {p[0], p[1], p[2]};
  }

  std::span<const float> data() const { return data_; }
  int joints() const { return joints_; }

 private:
  std::span<const float> data_;
  int joints_;
};

// Trajectory of `end` relative to `anchor`, [frames x 3]: a limb's own motion, without the body's travel.
std::vector<float> relative_trajectory(const Positions& positions, int frames, int end, int anchor) {
  std::vector<float> out(3 * frames);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3f v = positions.at(f, end) - positions.at(f, anchor);
    for (int c = 0; c < 3; ++c) out[3 * f + c] = v[c];
  }
  return out;
}

std::vector<float> absolute_trajectory(const Positions& positions, int frames, int joint) {
  std::vector<float> out(3 * frames);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3f v = positions.at(f, joint);
    for (int c = 0; c < 3; ++c) out[3 * f + c] = v[c];
  }
  return out;
}

std::string role_list(const std::vector<JointRole>& roles) {
  std::string out;
  for (JointRole role : roles) {
    if (!out.empty()) out += ", ";
    out += joint_role_name(role);
  }
  return out;
}

// Symbols of one column from its per-frame signs: a new symbol at each key pose where the sign changed, starting
// where the limb entered the new sign (not before the previous key pose).
void assemble_column(BodyPart part, const std::vector<Sign>& signs, const std::vector<int>& keys, double frame_rate,
                     std::vector<Symbol>& out) {
  const int frames = static_cast<int>(signs.size());
  Sign current = signs[0];
  int start = 0;
  auto close = [&](int end) {
    if (current && end > start) {
      out.push_back(Symbol{part, current->direction, current->level, start / frame_rate, (end - start) / frame_rate});
    }
  };
  for (size_t k = 1; k < keys.size(); ++k) {
    const int key = keys[k];
    const Sign sign = signs[key];
    if (sign == current) continue;
    int entry = key;
    const int bound = keys[k - 1] + 1;
    while (entry - 1 >= bound && signs[entry - 1] == sign) --entry;
    close(entry);
    current = sign;
    start = entry;
  }
  close(frames);
}

// Runs of one sign shorter than min_hold frames are absorbed by the run before them.
std::vector<Sign> debounce(const std::vector<Sign>& signs, int min_hold) {
  std::vector<Sign> out = signs;
  const int frames = static_cast<int>(signs.size());
  int run_start = 0;
  for (int f = 1; f <= frames; ++f) {
    if (f < frames && signs[f] == signs[run_start]) continue;
    if (f - run_start < min_hold && run_start > 0) {
      for (int g = run_start; g < f; ++g) out[g] = out[run_start - 1];
    }
    run_start = f;
  }
  return out;
}

// The frames where a (debounced) column changes sign.
std::vector<int> sign_changes(const std::vector<Sign>& signs) {
  std::vector<int> out;
  for (size_t f = 1; f < signs.size(); ++f) {
    if (signs[f] != signs[f - 1]) out.push_back(static_cast<int>(f));
  }
  return out;
}

// The support columns (steps, holds, jumps: laban/supports.h), the leg gestures of a foot off the floor long
// enough to be more than a swing (thigh and lower leg in the pelvis frame).
void add_leg_columns(const Positions& positions, const JointRoleMap& roles, int frames, double frame_rate,
                     const std::vector<BodyFrame>& pelvis, const GenerateOptions& options,
                     std::vector<std::vector<Sign>>& signs, std::vector<bool>& active, Supports& supports) {
  auto at = [&](int f, JointRole role) { return positions.at(f, roles[role]); };
  struct Foot {
    JointRole hip, knee, ankle, toe;
    BodyPart upper, lower;
  };
  const Foot feet[2] = {{R::LeftHip, R::LeftKnee, R::LeftAnkle, R::LeftToe, P::LegUpperLeft, P::LegLowerLeft},
                        {R::RightHip, R::RightKnee, R::RightAnkle, R::RightToe, P::LegUpperRight, P::LegLowerRight}};
  SupportInput input;
  input.frames = frames;
  input.frame_rate = frame_rate;
  input.centre.resize(frames);
  input.pelvis = pelvis;
  const double sigma_s = options.supports.contact_smoothing_s;
  for (int f = 0; f < frames; ++f) {
    input.centre[f] = roles.has(R::Root) ? at(f, R::Root) : 0.5f * (at(f, R::LeftHip) + at(f, R::RightHip));
  }
  input.leg_length_m = static_cast<float>(posed_leg_length_m(positions.data(), positions.joints(), roles));
  for (int k = 0; k < 2; ++k) {
    const Foot& foot = feet[k];
    FootTrack& track = input.feet[k];
    track.lowest_y.resize(frames);
    track.speed_m_s =
        smoothed_speed(absolute_trajectory(positions, frames, roles[foot.ankle]), frames, frame_rate, sigma_s);
    std::vector<float> toe_speed;
    if (roles.has(foot.toe)) {
      toe_speed = smoothed_speed(absolute_trajectory(positions, frames, roles[foot.toe]), frames, frame_rate, sigma_s);
    }
    for (int f = 0; f < frames; ++f) {
      track.lowest_y[f] = at(f, foot.ankle).y();
      // On the ball of the foot (a pivot, a releve) the toe stays still while the ankle moves.
      if (roles.has(foot.toe)) {
        track.lowest_y[f] = std::min(track.lowest_y[f], at(f, foot.toe).y());
        track.speed_m_s[f] = std::min(track.speed_m_s[f], toe_speed[f]);
      }
    }
  }
  supports = notate_supports(input, options.supports);

  const int min_gesture = static_cast<int>(std::lround(options.min_gesture_s * frame_rate));
  for (int k = 0; k < 2; ++k) {
    const Foot& foot = feet[k];
    active[static_cast<int>(foot.upper)] = active[static_cast<int>(foot.lower)] = true;
    const std::vector<bool>& contact = supports.contact[k];
    for (int f = 0; f < frames;) {
      int end = f;
      while (end < frames && contact[end] == contact[f]) ++end;
      if (!contact[f] && end - f >= min_gesture) {
        for (int g = f; g < end; ++g) {
          signs[static_cast<int>(foot.upper)][g] = quantize(pelvis[g], at(g, foot.knee) - at(g, foot.hip));
          signs[static_cast<int>(foot.lower)][g] = quantize(pelvis[g], at(g, foot.ankle) - at(g, foot.knee));
        }
      }
      f = end;
    }
  }
}

constexpr JointRole kArmRoles[] = {R::LeftShoulder, R::RightShoulder, R::LeftElbow,
                                   R::RightElbow,   R::LeftWrist,     R::RightWrist};
constexpr JointRole kLegRoles[] = {R::LeftHip, R::RightHip, R::LeftKnee, R::RightKnee, R::LeftAnkle, R::RightAnkle};

// The point on the spine the chest frame is built with: Spine, else Root (-1 when there is neither).
int spine_joint(const JointRoleMap& roles) { return roles.has(R::Spine) ? roles[R::Spine] : roles[R::Root]; }

// The shape of the input, and the joints the arms and the chest need.
Status check_input(std::span<const float> positions_data, int frame_count, int joint_count, double frame_rate,
                   const JointRoleMap& roles) {
  if (frame_count < 2) return Error{"generate: need at least 2 frames, got " + std::to_string(frame_count)};
  if (!(frame_rate > 0)) return Error{"generate: frame rate must be > 0"};
  if (positions_data.size() != static_cast<size_t>(frame_count) * joint_count * 3) {
    return Error{"generate: positions hold " + std::to_string(positions_data.size()) + " values, expected frames x " +
                 "joints x 3 = " + std::to_string(static_cast<size_t>(frame_count) * joint_count * 3)};
  }
  for (int joint : roles.joints) {
    if (joint >= joint_count)
      return Error{"generate: role map names joint " + std::to_string(joint) + " of " + std::to_string(joint_count)};
  }
  if (const auto missing = roles.missing(kArmRoles); !missing.empty()) {
    return Error{"generate: the skeleton has no joint for " + role_list(missing)};
  }
  if (spine_joint(roles) < 0) return Error{"generate: the skeleton has no joint for spine or root"};
  return {};
}

// The columns left out for want of joints, reported.
void warn_missing_columns(const JointRoleMap& roles, bool missing_legs, bool head, std::vector<std::string>* warnings) {
  auto warn = [&](const std::string& text) {
    if (warnings != nullptr) warnings->push_back(text);
  };
  if (missing_legs) {
    warn("generate: no leg, support, body or turn columns: the skeleton has no joint for " +
         role_list(roles.missing(kLegRoles)));
  }
  if (!head) warn("generate: no head column: the skeleton has no joint for neck or head");
}

// The chest frame of each frame; a degenerate frame keeps the previous one.
std::vector<BodyFrame> chest_frames(const Positions& positions, const JointRoleMap& roles, int frames) {
  const int spine = spine_joint(roles);
  std::vector<BodyFrame> chest(frames);
  for (int f = 0; f < frames; ++f) {
    if (auto frame = chest_frame(positions.at(f, roles[R::LeftShoulder]), positions.at(f, roles[R::RightShoulder]),
                                 positions.at(f, spine))) {
      chest[f] = *frame;
    } else if (f > 0) {
      chest[f] = chest[f - 1];
    }
  }
  return chest;
}

// The columns being notated with their sign per frame, and the rest frames of each limb the key poses come from.
class ColumnSigns {
 public:
  ColumnSigns(const Positions& positions, const JointRoleMap& roles, int frames, double frame_rate,
              const GenerateOptions& options)
      : positions_(positions),
        roles_(roles),
        frames_(frames),
        frame_rate_(frame_rate),
        options_(options),
        signs_(kBodyPartCount, std::vector<Sign>(frames)),
        active_(kBodyPartCount, false) {}

  // Upper arms and forearms (and the head when it has its joints) in the chest frame, and their rests.
  void add_arms_and_head(const std::vector<BodyFrame>& chest, bool head) {
    add_segment(P::ArmUpperLeft, chest, R::LeftShoulder, R::LeftElbow);
    add_segment(P::ArmUpperRight, chest, R::RightShoulder, R::RightElbow);
    add_segment(P::ArmLowerLeft, chest, R::LeftElbow, R::LeftWrist);
    add_segment(P::ArmLowerRight, chest, R::RightElbow, R::RightWrist);
    if (head) add_segment(P::Head, chest, R::Neck, R::Head);

    add_limb(roles_[R::LeftWrist], roles_[R::LeftShoulder]);
    add_limb(roles_[R::RightWrist], roles_[R::RightShoulder]);
    if (head) add_limb(roles_[R::Head], roles_[R::Neck]);
  }

  // The body column, the leg gestures and their rests; returns the supports (steps, holds, contacts).
  Supports add_torso_and_legs(const std::vector<BodyFrame>& pelvis) {
    add_torso(pelvis);
    if (roles_.has(R::Neck)) add_limb(roles_[R::Neck], roles_.has(R::Root) ? roles_[R::Root] : roles_[R::LeftHip]);

    Supports supports;
    add_leg_columns(positions_, roles_, frames_, frame_rate_, pelvis, options_, signs_, active_, supports);
    for (JointRole ankle : {R::LeftAnkle, R::RightAnkle}) {
      add_limb(roles_[ankle], roles_[ankle == R::LeftAnkle ? R::LeftHip : R::RightHip]);
    }
    return supports;
  }

  // Signs held too briefly are absorbed; with passing directions, each remaining change may be a key pose.
  void debounce_columns() {
    const int min_hold = std::max(1, static_cast<int>(std::lround(options_.key_poses.min_sign_hold_s * frame_rate_)));
    for (BodyPart part : all_body_parts()) {
      if (!active_[static_cast<int>(part)]) continue;
      signs_[static_cast<int>(part)] = debounce(signs_[static_cast<int>(part)], min_hold);
      if (options_.key_poses.passing_directions) rests_.push_back(sign_changes(signs_[static_cast<int>(part)]));
    }
  }

  // The key poses, frame 0 the first.
  std::vector<int> key_poses() const {
    std::vector<int> keys;
    if (options_.key_pose_mode == KeyPoseMode::EveryNFrames) {
      keys = every_n_frames(frames_, options_.every_n_frames);
    } else {
      const int window = static_cast<int>(std::lround(options_.key_poses.merge_window_s * frame_rate_));
      keys = merge_rest_frames(rests_, window);
    }
    if (keys.empty() || keys.front() != 0) keys.insert(keys.begin(), 0);
    return keys;
  }

  // The symbols of every column notated, column by column.
  void assemble(const std::vector<int>& keys, std::vector<Symbol>& out) const {
    for (BodyPart part : all_body_parts()) {
      if (active_[static_cast<int>(part)])
        assemble_column(part, signs_[static_cast<int>(part)], keys, frame_rate_, out);
    }
  }

 private:
  Eigen::Vector3f at(int f, JointRole role) const { return positions_.at(f, roles_[role]); }

  void add_segment(BodyPart part, const std::vector<BodyFrame>& frame, JointRole from, JointRole to) {
    active_[static_cast<int>(part)] = true;
    for (int f = 0; f < frames_; ++f) signs_[static_cast<int>(part)][f] = quantize(frame[f], at(f, to) - at(f, from));
  }

  void add_limb(int end, int anchor) {
    const double sigma_s = options_.key_poses.smoothing_sigma_s;
    const float rise = static_cast<float>(options_.key_poses.min_rise_m_s);
    rests_.push_back(rest_frames(
        smoothed_speed(relative_trajectory(positions_, frames_, end, anchor), frames_, frame_rate_, sigma_s), rise));
  }

  // Torso: root (or the hips' midpoint) to neck (or the shoulders' midpoint), in the pelvis frame.
  void add_torso(const std::vector<BodyFrame>& pelvis) {
    active_[static_cast<int>(P::BodyLeft)] = active_[static_cast<int>(P::BodyRight)] = true;
    for (int f = 0; f < frames_; ++f) {
      const Eigen::Vector3f base =
          roles_.has(R::Root) ? at(f, R::Root) : 0.5f * (at(f, R::LeftHip) + at(f, R::RightHip));
      const Eigen::Vector3f top =
          roles_.has(R::Neck) ? at(f, R::Neck) : 0.5f * (at(f, R::LeftShoulder) + at(f, R::RightShoulder));
      const Sign torso = quantize(pelvis[f], top - base);
      signs_[static_cast<int>(P::BodyLeft)][f] = signs_[static_cast<int>(P::BodyRight)][f] = torso;
    }
  }

  const Positions& positions_;
  const JointRoleMap& roles_;
  const int frames_;
  const double frame_rate_;
  const GenerateOptions& options_;
  std::vector<std::vector<Sign>> signs_;
  std::vector<bool> active_;
  std::vector<std::vector<int>> rests_;
};

}  // namespace

Result<Score> generate_score(std::span<const float> positions_data, int frame_count, int joint_count, double frame_rate,
                             const JointRoleMap& roles, const GenerateOptions& options,
                             std::vector<std::string>* warnings) {
  if (Status valid = check_input(positions_data, frame_count, joint_count, frame_rate, roles); !valid) {
    return valid.error();
  }
  const bool legs = options.whole_body && roles.missing(kLegRoles).empty();
  const bool head = roles.has(R::Neck) && roles.has(R::Head);
  warn_missing_columns(roles, options.whole_body && !legs, head, warnings);

  // Frames, per frame (the pelvis: the body's heading from the hips).
  const Positions positions(positions_data, joint_count);
  const int frames = frame_count;
  const std::vector<BodyFrame> chest = chest_frames(positions, roles, frames);
  std::vector<BodyFrame> pelvis(frames);
  std::vector<BodyHeading> pelvis_headings;
  if (legs) {
    pelvis_headings = body_headings(positions_data, joint_count, roles, HeadingLine::Hips);
    for (int f = 0; f < frames; ++f) pelvis[f] = pelvis_frame(pelvis_headings[f]);
  }

  ColumnSigns columns(positions, roles, frames, frame_rate, options);
  columns.add_arms_and_head(chest, head);
  Supports score_supports;
  if (legs) score_supports = columns.add_torso_and_legs(pelvis);
  columns.debounce_columns();
  const std::vector<int> keys = columns.key_poses();

  Score score;
  score.title = options.title;
  score.source = options.source;
  columns.assemble(keys, score.symbols);
  score.symbols.insert(score.symbols.end(), score_supports.steps.begin(), score_supports.steps.end());
  score.holds = score_supports.holds;
  // Turns from the pelvis heading about +Y (counter-clockwise seen from above is positive), unwrapped.
  if (legs) {
    score.turns =
        notate_turns(unwrap_headings_rad(pelvis_headings), score_supports.contact, frame_rate, options.supports);
  }

  score.normalize();
  if (Status valid = validate_score(score); !valid) return Error{"generate: " + valid.error().message};
  return score;
}

Result<Score> generate_score(const Skeleton& skeleton, const Motion& motion, const GenerateOptions& options,
                             std::vector<std::string>* warnings) {
  const std::vector<float> positions = global_positions(skeleton, motion);
  return generate_score(positions, motion.frame_count, motion.joint_count, motion.frame_rate, map_joint_roles(skeleton),
                        options, warnings);
}

Result<Score> generate_score(const PositionCapture& capture, const GenerateOptions& options,
                             std::vector<std::string>* warnings) {
  constexpr double kRate = 30.0;
  int frames = 0;
  const std::vector<float> positions = resample_positions(capture, kRate, frames);
  return generate_score(positions, frames, capture.joint_count(), kRate, map_joint_roles(capture.joint_names), options,
                        warnings);
}

Result<Score> generate_file_score(const std::filesystem::path& path, const GenerateOptions& options,
                                  std::vector<std::string>* warnings) {
  // Any kind of motion file: a skeleton's motion, or joint positions (a Kinect CSV).
  MW_ASSIGN_OR_RETURN(const MotionFile file, read_motion_file(path));
  if (file.positions) return generate_score(*file.positions, options, warnings);
  if (!file.motion) {
    // Marker tracks (C3D, Qualisys TSV) give a score once a skeleton is solved from them.
    return Error{path.string() + ": a " + std::string(file.kind) +
                     " file holds marker tracks, no skeleton or joint positions to generate a score from",
                 ErrorKind::Invalid};
  }
  return generate_score(file.motion->skeleton, file.motion->motion, options, warnings);
}

}  // namespace mw
