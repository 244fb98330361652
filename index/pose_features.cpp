#include "index/pose_features.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "motion/body_frame.h"
#include "motion/body_root.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using R = JointRole;

constexpr std::array<JointRole, 14> kRequiredRoles = {
    R::Root,      R::LeftHip,    R::RightHip, R::LeftShoulder, R::RightShoulder, R::LeftWrist, R::RightWrist,
    R::LeftAnkle, R::RightAnkle, R::Head,     R::LeftElbow,    R::RightElbow,    R::LeftKnee,  R::RightKnee};

// The feature points' left/right partners by position in kPoseFeaturePoints (the head is its own).
constexpr std::array<int, kPoseFeaturePointCount> kMirrorPoint = {1, 0, 3, 2, 4, 6, 5, 8, 7};

constexpr int kPositionColumns = 3 * kPoseFeaturePointCount;

}  // namespace

std::span<const JointRole> pose_feature_required_roles() { return kRequiredRoles; }

std::string_view pose_feature_group_name(PoseFeatureGroup group) {
  switch (group) {
    case PoseFeatureGroup::Positions:
      return "positions";
    case PoseFeatureGroup::RootHeight:
      return "root_height";
    case PoseFeatureGroup::Velocities:
      return "velocities";
  }
  return "?";
}

int pose_feature_count(const PoseFeatureOptions& options) {
  return kPositionColumns + 1 + (options.velocities ? kPositionColumns : 0);
}

std::vector<PoseFeatureGroup> pose_feature_groups(const PoseFeatureOptions& options) {
  std::vector<PoseFeatureGroup> groups(kPositionColumns, PoseFeatureGroup::Positions);
  groups.push_back(PoseFeatureGroup::RootHeight);
  if (options.velocities) groups.insert(groups.end(), kPositionColumns, PoseFeatureGroup::Velocities);
  return groups;
}

std::vector<std::string> pose_feature_names(const PoseFeatureOptions& options) {
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  std::vector<std::string> names;
  for (const JointRole role : kPoseFeaturePoints) {
    for (const char* axis : kAxes) names.push_back(std::string(joint_role_name(role)) + "." + axis);
  }
  names.push_back("root.y");
  if (options.velocities) {
    for (const JointRole role : kPoseFeaturePoints) {
      for (const char* axis : kAxes) names.push_back(std::string(joint_role_name(role)) + ".v" + axis);
    }
  }
  return names;
}

float pose_feature_group_weight(PoseFeatureGroup group, const PoseFeatureOptions& options) {
  switch (group) {
    case PoseFeatureGroup::Positions:
      return options.position_weight;
    case PoseFeatureGroup::RootHeight:
      return options.root_height_weight;
    case PoseFeatureGroup::Velocities:
      return options.velocity_weight;
  }
  return 1.0f;
}

std::vector<int> pose_feature_points(const PoseFeatureOptions& options) {
  std::vector<int> points;
  for (int c = 0; c < kPositionColumns; ++c) points.push_back(c / 3);
  points.push_back(-1);
  if (options.velocities) {
    for (int c = 0; c < kPositionColumns; ++c) points.push_back(c / 3);
  }
  return points;
}

std::string pose_feature_missing_roles(const JointRoleMap& roles) {
  const std::vector<JointRole> missing = roles.missing(pose_feature_required_roles());
  if (missing.empty()) return {};
  std::string names;
  for (const JointRole role : missing) names += (names.empty() ? "" : ", ") + std::string(joint_role_name(role));
  return "no joint for " + names + " (rig convention: " + (roles.convention.empty() ? "none" : roles.convention) + ")";
}

double pose_feature_body_length_m(const Skeleton& skeleton, const JointRoleMap& roles) {
  if (!roles.missing(pose_feature_required_roles()).empty()) return 0.0;
  return rest_body_lengths(skeleton, roles).body_m();
}

Result<std::vector<float>> pose_features_from_positions(std::span<const float> global_positions, int joint_count,
                                                        double frame_rate, const JointRoleMap& roles,
                                                        double body_length_m, const PoseFeatureOptions& options) {
  if (const std::string missing = pose_feature_missing_roles(roles); !missing.empty()) return Error{missing};
  if (!(body_length_m > 0.0) || !std::isfinite(body_length_m)) {
    return Error{"the body length must be a positive number of metres"};
  }
  if (!(frame_rate > 0.0)) return Error{"the frame rate must be positive"};
  if (joint_count <= 0 || global_positions.size() % (3 * static_cast<size_t>(joint_count)) != 0) {
    return Error{"global positions are not [frames x joints x 3]"};
  }
  for (const JointRole role : pose_feature_required_roles()) {
    if (roles[role] >= joint_count) return Error{"joint role map does not fit the skeleton"};
  }
  const int frames = static_cast<int>(global_positions.size() / (3 * static_cast<size_t>(joint_count)));
  const int columns = pose_feature_count(options);
  const float inverse_length = static_cast<float>(1.0 / body_length_m);
  auto point = [&](int frame, int joint) {
    return Eigen::Vector3f(
        Eigen::Map<const Eigen::Vector3f>(&global_positions[3 * (static_cast<size_t>(frame) * joint_count + joint)]));
  };

  // Heading per frame (motion/body_frame.h): the lateral axis on the floor from the hips and shoulders; a body seen
  // edge-on from above keeps the last heading, and faces +Z until a frame says otherwise.
  const std::vector<BodyHeading> headings =
      body_headings(global_positions, joint_count, roles, HeadingLine::HipsAndShoulders);

  std::vector<float> features(static_cast<size_t>(frames) * columns);
  const int half_window = std::max(1, static_cast<int>(std::lround(0.5 * options.velocity_window_s * frame_rate)));
  for (int f = 0; f < frames; ++f) {
    float* row = &features[static_cast<size_t>(f) * columns];
    const Eigen::Vector3f lateral = headings[f].left;
    const Eigen::Vector3f forward = headings[f].forward();
    const Eigen::Vector3f root = point(f, roles[R::Root]);
    const Eigen::Vector3f origin(root.x(), 0.0f, root.z());
    for (int p = 0; p < kPoseFeaturePointCount; ++p) {
      const Eigen::Vector3f d = point(f, roles[kPoseFeaturePoints[p]]) - origin;
      row[3 * p + 0] = d.dot(lateral) * inverse_length;
      row[3 * p + 1] = d.y() * inverse_length;
      row[3 * p + 2] = d.dot(forward) * inverse_length;
    }
    row[kPositionColumns] = root.y() * inverse_length;
    if (!options.velocities) continue;
    const int f0 = std::max(0, f - half_window);
    const int f1 = std::min(frames - 1, f + half_window);
    const float rate = f1 > f0 ? static_cast<float>(frame_rate / (f1 - f0)) : 0.0f;
    float* velocity = row + kPositionColumns + 1;
    for (int p = 0; p < kPoseFeaturePointCount; ++p) {
      const int joint = roles[kPoseFeaturePoints[p]];
      const Eigen::Vector3f v = (point(f1, joint) - point(f0, joint)) * rate;
      velocity[3 * p + 0] = v.dot(lateral) * inverse_length;
      velocity[3 * p + 1] = v.y() * inverse_length;
      velocity[3 * p + 2] = v.dot(forward) * inverse_length;
    }
  }
  for (const float value : features) {
    if (!std::isfinite(value)) return Error{"the motion has non-finite joint positions"};
  }
  return features;
}

Result<std::vector<float>> pose_features_compute(const Skeleton& skeleton, const Motion& motion,
                                                 const PoseFeatureOptions& options) {
  if (skeleton.joint_count() != motion.joint_count) return Error{"the motion does not fit the skeleton"};
  if (motion.frame_count == 0) return Error{"the motion has no frames"};
  JointRoleMap roles = map_joint_roles(skeleton);
  if (const std::string missing = pose_feature_missing_roles(roles); !missing.empty()) return Error{missing};
  roles[JointRole::Root] = body_root_joint(skeleton);  // the body's root: its global position folds in every parent
  const double body_length_m = pose_feature_body_length_m(skeleton, roles);
  if (!(body_length_m > 0.0)) return Error{"the skeleton's bones from root to head or hip to ankle have no length"};
  return pose_features_from_positions(global_positions(skeleton, motion), skeleton.joint_count(), motion.frame_rate,
                                      roles, body_length_m, options);
}

void pose_features_mirror(std::span<float> features, const PoseFeatureOptions& options) {
  const int columns = pose_feature_count(options);
  const size_t rows = features.size() / columns;
  std::array<float, 3 * kPoseFeaturePointCount> block;
  auto mirror_block = [&](float* values) {
    std::copy(values, values + block.size(), block.begin());
    for (int p = 0; p < kPoseFeaturePointCount; ++p) {
      const int q = kMirrorPoint[p];
      values[3 * p + 0] = -block[3 * q + 0];
      values[3 * p + 1] = block[3 * q + 1];
      values[3 * p + 2] = block[3 * q + 2];
    }
  };
  for (size_t r = 0; r < rows; ++r) {
    float* row = features.data() + r * columns;
    mirror_block(row);
    if (options.velocities) mirror_block(row + kPositionColumns + 1);
  }
}

JointRoleMap joint_roles_mirrored(const JointRoleMap& roles) {
  static constexpr std::array<std::pair<JointRole, JointRole>, 8> kPairs = {{{R::LeftShoulder, R::RightShoulder},
                                                                             {R::LeftElbow, R::RightElbow},
                                                                             {R::LeftWrist, R::RightWrist},
                                                                             {R::LeftHand, R::RightHand},
                                                                             {R::LeftHip, R::RightHip},
                                                                             {R::LeftKnee, R::RightKnee},
                                                                             {R::LeftAnkle, R::RightAnkle},
                                                                             {R::LeftToe, R::RightToe}}};
  JointRoleMap mirrored = roles;
  for (const auto& [left, right] : kPairs) std::swap(mirrored[left], mirrored[right]);
  return mirrored;
}

}  // namespace mw
