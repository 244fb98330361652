// Pose features: one fixed vector per frame that says where the body's extremities are, whatever the rig, the
// performer's size, the facing or the place on the floor. See docs/pose-index.md.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

// The body points of a feature vector, in column order: the hands (wrists), feet (ankles), head, elbows and knees.
inline constexpr std::array<JointRole, 9> kPoseFeaturePoints = {
    JointRole::LeftWrist, JointRole::RightWrist, JointRole::LeftAnkle, JointRole::RightAnkle, JointRole::Head,
    JointRole::LeftElbow, JointRole::RightElbow, JointRole::LeftKnee,  JointRole::RightKnee};
inline constexpr int kPoseFeaturePointCount = static_cast<int>(kPoseFeaturePoints.size());

// The roles a skeleton must have: the points, plus the root, hips and shoulders that define the heading frame.
std::span<const JointRole> pose_feature_required_roles();

// Columns come in groups; each group is normalised by its own spread (pose_normalisation.h).
enum class PoseFeatureGroup : unsigned char {
  Positions,   // 9 points x (lateral, up, forward), in body heights
  RootHeight,  // the root's height above Y = 0, in body heights
  Velocities,  // 9 points x (lateral, up, forward), in body heights per second (when enabled)
};
std::string_view pose_feature_group_name(PoseFeatureGroup group);  // "positions"

struct PoseFeatureOptions {
  bool velocities = true;          // append the points' velocities
  double velocity_window_s = 0.1;  // central difference over this span (at least one frame either side)
  float position_weight = 1.0f;    // the groups' weights after normalisation (distance contribution per column)
  float root_height_weight = 1.0f;
  float velocity_weight = 0.5f;
};

// The number of columns, their groups and their names ("left_wrist.x", "root.y", "left_wrist.vz").
int pose_feature_count(const PoseFeatureOptions& options);
std::vector<PoseFeatureGroup> pose_feature_groups(const PoseFeatureOptions& options);
std::vector<std::string> pose_feature_names(const PoseFeatureOptions& options);
float pose_feature_group_weight(PoseFeatureGroup group, const PoseFeatureOptions& options);
// The body point of each column: its index in kPoseFeaturePoints for positions and velocities, -1 for the root.
std::vector<int> pose_feature_points(const PoseFeatureOptions& options);

// The roles of pose_feature_required_roles() that `roles` lacks, as one message naming them ("no joint for
// left_knee, right_knee (rig convention: guessed)"); empty when nothing is missing.
std::string pose_feature_missing_roles(const JointRoleMap& roles);

// The performer's size, from the rest skeleton alone (so it is the same in every frame, at every frame rate and
// facing): the bone lengths from the root up to the head plus the mean of the two legs from hip to ankle, in
// metres. Zero when a needed role is missing.
double pose_feature_body_length_m(const Skeleton& skeleton, const JointRoleMap& roles);

// Features [frames x pose_feature_count(options)] from global positions [frames x joints x 3] in metres.
// The heading frame of each frame: origin the root projected on the floor, "lateral" the horizontal direction
// from the right to the left hip and shoulder (their sum), "forward" = lateral x up. Lengths are divided by
// `body_length_m`. Velocities are world velocities expressed in the frame's own heading frame.
Result<std::vector<float>> pose_features_from_positions(std::span<const float> global_positions, int joint_count,
                                                        double frame_rate, const JointRoleMap& roles,
                                                        double body_length_m, const PoseFeatureOptions& options);

// The same from a skeleton and motion: maps the joint roles, runs forward kinematics, measures the body.
// Fails, naming the missing roles, for a skeleton that cannot be mapped.
Result<std::vector<float>> pose_features_compute(const Skeleton& skeleton, const Motion& motion,
                                                 const PoseFeatureOptions& options);

// Replaces rows [rows x count] of features by those of the mirrored poses: left and right points swapped and the
// lateral axis negated. A motion mirrored through a vertical plane (and its left and right joints renamed) has
// exactly these features.
void pose_features_mirror(std::span<float> features, const PoseFeatureOptions& options);

// `roles` with every left role exchanged for its right one, for positions mirrored through a vertical plane.
JointRoleMap joint_roles_mirrored(const JointRoleMap& roles);

}  // namespace mw
