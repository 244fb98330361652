#include "body/retarget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using S = StandardJoint;
using R = JointRole;

fs::path shared_data(const std::string& relative) {
  return fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data" / relative;
}

struct LimbPair {
  const char* name;
  R from, to;
  S std_from, std_to;
};

constexpr LimbPair kLimbs[] = {
    {"left upper arm", R::LeftShoulder, R::LeftElbow, S::LeftArm, S::LeftForeArm},
    {"left forearm", R::LeftElbow, R::LeftWrist, S::LeftForeArm, S::LeftHand},
    {"right upper arm", R::RightShoulder, R::RightElbow, S::RightArm, S::RightForeArm},
    {"right forearm", R::RightElbow, R::RightWrist, S::RightForeArm, S::RightHand},
    {"left thigh", R::LeftHip, R::LeftKnee, S::LeftUpLeg, S::LeftLeg},
    {"left shin", R::LeftKnee, R::LeftAnkle, S::LeftLeg, S::LeftFoot},
    {"right thigh", R::RightHip, R::RightKnee, S::RightUpLeg, S::RightLeg},
    {"right shin", R::RightKnee, R::RightAnkle, S::RightLeg, S::RightFoot},
    {"left foot", R::LeftAnkle, R::LeftToe, S::LeftFoot, S::LeftToeBase},
    {"right foot", R::RightAnkle, R::RightToe, S::RightFoot, S::RightToeBase},
    {"hip line", R::RightHip, R::LeftHip, S::RightUpLeg, S::LeftUpLeg},
};

struct DirectionErrors {
  double mean_deg = 0.0;
  double max_deg = 0.0;
  double shoulder_line_max_deg = 0.0;  // the chest's side axis: only approximately preserved
  int samples = 0;
};

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double c = std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// Angles between each limb of the source (from its role joints) and of the retargeted motion, over every frame.
DirectionErrors limb_direction_errors(const ParsedMotion& source, const Motion& retargeted) {
  const JointRoleMap roles = map_joint_roles(source.skeleton);
  const auto source_positions = global_positions(source.skeleton, source.motion);
  const auto target_positions = global_positions(standard_skeleton(), retargeted);
  const int sj = source.skeleton.joint_count();
  DirectionErrors errors;
  double sum = 0.0;
  for (int f = 0; f < retargeted.frame_count; ++f) {
    auto src = [&](R role) { return Eigen::Vector3f(&source_positions[3 * (f * sj + roles[role])]); };
    auto dst = [&](S joint) {
      return Eigen::Vector3f(&target_positions[3 * (f * kStandardJointCount + index_of(joint))]);
    };
    for (const LimbPair& limb : kLimbs) {
      if (!roles.has(limb.from) || !roles.has(limb.to)) continue;
      const double angle = angle_deg(src(limb.to) - src(limb.from), dst(limb.std_to) - dst(limb.std_from));
      sum += angle;
      errors.max_deg = std::max(errors.max_deg, angle);
      ++errors.samples;
    }
    errors.shoulder_line_max_deg =
        std::max(errors.shoulder_line_max_deg,
                 angle_deg(src(R::LeftShoulder) - src(R::RightShoulder), dst(S::LeftArm) - dst(S::RightArm)));
  }
  errors.mean_deg = errors.samples ? sum / errors.samples : 0.0;
  return errors;
}

// The facing of frame 0 (hip line turned a quarter about +Y), horizontal.
Eigen::Vector3f facing(const Eigen::Vector3f& left_hip, const Eigen::Vector3f& right_hip) {
  Eigen::Vector3f forward = (left_hip - right_hip).cross(Eigen::Vector3f::UnitY());
  forward.y() = 0.0f;
  return forward.normalized();
}

void check_rig(const std::string& label, const fs::path& path, const std::string& convention) {
  auto parsed = read_skeleton_motion(path);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  auto result = retarget_to_standard(parsed->skeleton, parsed->motion, {}, path.filename().string());
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Motion& motion = result->motion;
  EXPECT_EQ(motion.joint_count, kStandardJointCount);
  EXPECT_EQ(motion.frame_count, parsed->motion.frame_count);
  EXPECT_EQ(motion.frame_rate, parsed->motion.frame_rate);
  EXPECT_EQ(result->report.convention, convention);

  const DirectionErrors errors = limb_direction_errors(*parsed, motion);
  std::cout << "[retarget] " << label << " (" << path.filename().string() << ", " << parsed->motion.frame_count
            << " frames, " << result->report.summary() << "): limb direction error mean " << errors.mean_deg
            << " deg, max " << errors.max_deg << " deg over " << errors.samples << " limb samples; shoulder line max "
            << errors.shoulder_line_max_deg << " deg\n";
  EXPECT_GT(errors.samples, 0);
  EXPECT_LT(errors.max_deg, 3.0) << label;
  EXPECT_LT(errors.mean_deg, 0.5) << label;

  // Heading kept: the retargeted hips face where the source's hips face.
  const JointRoleMap roles = map_joint_roles(parsed->skeleton);
  std::vector<float> sp(3 * parsed->skeleton.joint_count()), sr(4 * parsed->skeleton.joint_count());
  std::vector<float> tp(3 * kStandardJointCount), tr(4 * kStandardJointCount);
  frame_global_pose(parsed->skeleton, parsed->motion, 0, sp.data(), sr.data());
  frame_global_pose(standard_skeleton(), motion, 0, tp.data(), tr.data());
  const Eigen::Vector3f source_facing =
      facing(Eigen::Vector3f(&sp[3 * roles[R::LeftHip]]), Eigen::Vector3f(&sp[3 * roles[R::RightHip]]));
  const Eigen::Vector3f target_facing =
      facing(Eigen::Vector3f(&tp[3 * index_of(S::LeftUpLeg)]), Eigen::Vector3f(&tp[3 * index_of(S::RightUpLeg)]));
  EXPECT_LT(angle_deg(source_facing, target_facing), 1.0) << label;

  // Feet on the floor: some frame has a foot at its rest height, none goes below it.
  const auto positions = global_positions(standard_skeleton(), motion);
  float lowest = 1e9f;
  for (int f = 0; f < motion.frame_count; ++f) {
    for (S foot : {S::LeftFoot, S::RightFoot}) {
      lowest = std::min(lowest, positions[3 * (f * kStandardJointCount + index_of(foot)) + 1] -
                                    standard_rest_positions()[index_of(foot)].y());
    }
  }
  EXPECT_GT(lowest, -0.08f) << label;  // toes may dip below when the heel lifts, ankles stay above
  EXPECT_LT(lowest, 0.15f) << label;
}

// CMU subject 131's BVH names its joints the Biovision way (LeftHip/LeftKnee, LeftShoulder/LeftElbow/LeftWrist).
TEST(Retarget, Cmu131Bvh) { check_rig("CMU 131 BVH", mw::testing::data_path("bvh/cmu131/131_03.bvh"), "biovision"); }

TEST(Retarget, CmuAsfAmc) { check_rig("CMU ASF/AMC", mw::testing::data_path("amc/cmu86/86_01.amc"), "cmu-asf"); }

TEST(Retarget, Hdm05AsfAmc) {
  check_rig("HDM05 ASF/AMC", mw::testing::data_path("amc/hdm05/HDM_bk_walk.amc"), "cmu-asf");
}

TEST(Retarget, IcloneCmu05) {
  check_rig("iClone (cmu05)", mw::testing::data_path("bvh/cmu05/005_02.bvh"), "iclone-cc");
}

TEST(Retarget, WsprWalk) { check_rig("wspr walk", mw::testing::data_path("bvh/wspr/walk.bvh"), "cmu-bvh"); }

TEST(Retarget, BandaiStaticRootAboveHips) {
  const fs::path path = shared_data("bvh/bandai-dataset1/dataset-1_walk_normal_001.bvh");
  if (!fs::exists(path)) GTEST_SKIP() << "shared Bandai data not present: " << path;
  check_rig("Bandai", path, "bandai");
}

TEST(Retarget, MixamoStyleDialect) {
  const fs::path path = shared_data("bvh/dialects/test_freebvh.bvh");
  if (!fs::exists(path)) GTEST_SKIP() << "shared dialect data not present: " << path;
  check_rig("Mixamo-style", path, "cmu-bvh");
}

TEST(Retarget, BiovisionStyleDialect) {
  const fs::path path = shared_data("bvh/dialects/test_mocapbank.bvh");
  if (!fs::exists(path)) GTEST_SKIP() << "shared dialect data not present: " << path;
  check_rig("MocapBank (LeftShoulder/LeftElbow/LeftWrist)", path, "biovision");
}

TEST(Retarget, ReportsMappedAndGuessedRoles) {
  auto parsed = read_skeleton_motion(mw::testing::data_path("bvh/cmu131/131_03.bvh"));
  ASSERT_TRUE(parsed.ok());
  auto result = retarget_to_standard(parsed->skeleton, parsed->motion);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->report.missing.empty());
  EXPECT_EQ(result->report.mapped.size() + result->report.guessed.size(), 20u);
  EXPECT_NEAR(result->report.root_scale, 1.0f, 0.5f);
}

// A rig without arms: refused with the missing roles named, or retargeted with the arms at rest when asked.
TEST(Retarget, MissingArmsAreNamedOrHeldAtRest) {
  auto parsed = read_skeleton_motion(mw::testing::data_path("bvh/cmu131/131_03.bvh"));
  ASSERT_TRUE(parsed.ok());
  Skeleton armless = parsed->skeleton;
  for (Joint& joint : armless.joints) {
    for (const char* arm : {"LeftElbow", "RightElbow", "LeftWrist", "RightWrist"}) {
      if (joint.name == arm) joint.name = std::string("Prop") + std::to_string(&joint - armless.joints.data());
    }
  }
  auto refused = retarget_to_standard(armless, parsed->motion, {}, "131_03.bvh");
  ASSERT_FALSE(refused.ok());
  const std::string& message = refused.error().message;
  EXPECT_NE(message.find("131_03.bvh"), std::string::npos) << message;
  EXPECT_NE(message.find("left_wrist"), std::string::npos) << message;
  EXPECT_NE(message.find("right_wrist"), std::string::npos) << message;
  EXPECT_NE(message.find("allow_partial"), std::string::npos) << message;
  EXPECT_EQ(message.find("--"), std::string::npos) << message;  // the library names no command-line flag

  RetargetOptions options;
  options.allow_partial = true;
  auto partial = retarget_to_standard(armless, parsed->motion, options, "131_03.bvh");
  ASSERT_TRUE(partial.ok()) << partial.error().message;
  EXPECT_TRUE(partial->report.partial);
  // The forearm the rig lacks keeps its rest pose relative to the upper arm.
  const int forearm = index_of(S::LeftForeArm);
  for (int f = 0; f < partial->motion.frame_count; f += 50) {
    EXPECT_NEAR(partial->motion.local_rotation(f, forearm).angularDistance(Eigen::Quaternionf::Identity()), 0.0f,
                1e-4f);
  }
}

}  // namespace
}  // namespace mw
