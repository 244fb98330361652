// Generation of a Labanotation score from global joint positions (any skeleton, through a joint-role map).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "laban/key_poses.h"
#include "motion/kinect_csv.h"
#include "laban/score.h"
#include "laban/supports.h"
#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

enum class KeyPoseMode : unsigned char {
  LimbRest,     // minima of smoothed limb speed, merged across limbs (the default)
  EveryNFrames  // naive, for comparison
};

struct GenerateOptions {
  KeyPoseMode key_pose_mode = KeyPoseMode::LimbRest;
  int every_n_frames = 10;
  KeyPoseOptions key_poses;
  bool whole_body = true;  // false: arms and head only, as LabanotationSuite notates
  // Steps, holds, jumps and turns: see laban/supports.h. Kinect foot joints jitter by 5 cm, within the 10 cm
  // contact height.
  SupportOptions supports;
  // A foot off the floor for less than this is a swing between steps, part of the step: no leg gesture is written.
  double min_gesture_s = 0.6;
  std::string title;
  std::string source;
};

// positions: [frames x joints x 3] global positions in metres (Y up); frame f is at f / frame_rate seconds.
// Arms need both shoulders, elbows and wrists, and a spine point (Spine, else Root); without them this fails and
// names the missing roles. Legs, support, turns and the body column need hips, knees and ankles; the head column
// needs neck and head; missing ones are skipped and reported in `warnings`.
//
// Each column's sign is computed every frame (upper arm: shoulder to elbow, forearm: elbow to wrist, both in the
// chest frame; thigh and lower leg in the pelvis frame while the foot is free; torso: root to neck in the pelvis
// frame; head: neck to head in the chest frame). At each key pose a column whose sign changed starts a new symbol;
// the symbol starts when the limb entered that sign (walking back from the key pose, not before the previous key
// pose) and lasts until the next change. The support columns, holds, jumps and turns come from foot contacts and
// the pelvis heading instead (laban/supports.h). See docs/laban_generation.md.
Result<Score> generate_score(std::span<const float> positions, int frame_count, int joint_count, double frame_rate,
                             const JointRoleMap& roles, const GenerateOptions& options = {},
                             std::vector<std::string>* warnings = nullptr);

// The score of a whole motion: its global joint positions (forward kinematics) through the skeleton's role map.
// The one "score from motion" of the library; cut the motion first for part of it.
Result<Score> generate_score(const Skeleton& skeleton, const Motion& motion, const GenerateOptions& options = {},
                             std::vector<std::string>* warnings = nullptr);

// A Kinect capture resampled at 30 fps (times from its first sample) through the Kinect v2 role map.
Result<Score> generate_score(const PositionCapture& capture, const GenerateOptions& options = {},
                             std::vector<std::string>* warnings = nullptr);

// The score of a file: a Kinect CSV capture (.csv), else a motion file (.bvh, or .amc with the ASF beside it:
// motion/motion_file.h).
Result<Score> generate_file_score(const std::filesystem::path& path, const GenerateOptions& options = {},
                                  std::vector<std::string>* warnings = nullptr);

}  // namespace mw
