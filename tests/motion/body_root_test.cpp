// The body's root (motion/body_root.h) on rigs whose motion is carried by a translated child of a static root:
// Bandai Namco takes from the shared data (read from there, never copied; skipped when absent). The root is the
// hips with the static root folded in, and setting its transform moves the body. How pose features, segmentation
// and composition read it: tests/compose/body_root_readers_test.cpp.
#include "motion/body_root.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_data.h"
#include "motion/body_frame.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using mw::testing::data_path;
using mw::testing::read_shared_take;
using mw::testing::shared_data_path;

fs::path bandai_folder() { return shared_data_path("bvh/bandai-dataset1"); }

std::optional<ParsedMotion> load_bandai(const std::string& name) {
  return read_shared_take("bvh/bandai-dataset1/" + name);
}

Eigen::Vector3f global_position(const std::vector<float>& positions, int joints, int frame, int joint) {
  return Eigen::Map<const Eigen::Vector3f>(&positions[(size_t(frame) * joints + joint) * 3]);
}

// The body root's forward axis points where the body walks: heading against the direction of travel.
double heading_error_rad(const ParsedMotion& take) {
  const BodyRoot root = find_body_root(take.skeleton);
  const Motion& m = take.motion;
  const Eigen::Vector3f travel =
      body_root_transform(root, m, m.frame_count - 1).position - body_root_transform(root, m, 0).position;
  const Eigen::Vector3f facing = body_root_transform(root, m, m.frame_count / 2).rotation * root.forward_local;
  return std::abs(wrap_heading_rad(std::atan2(facing.x(), facing.z()) - std::atan2(travel.x(), travel.z())));
}

TEST(BodyRoot, IsTheHipsWithTheStaticRootFoldedIn) {
  const auto take = load_bandai("dataset-1_walk_normal_001.bvh");
  if (!take) GTEST_SKIP() << "shared Bandai Namco takes not present at " << bandai_folder();
  const Skeleton& skeleton = take->skeleton;
  const BodyRoot root = find_body_root(skeleton);
  ASSERT_EQ(skeleton.joints[0].name, "joint_Root");
  EXPECT_EQ(skeleton.joints[root.joint].name, "Hips");
  EXPECT_EQ(root.chain, (std::vector<int>{0, root.joint}));
  EXPECT_EQ(body_root_joint(skeleton), root.joint);
  const std::vector<float> positions = global_positions(skeleton, take->motion);
  for (int f = 0; f < take->motion.frame_count; f += 17) {
    const RootTransform transform = body_root_transform(root, take->motion, f);
    EXPECT_LT((transform.position - global_position(positions, skeleton.joint_count(), f, root.joint)).norm(), 1e-4);
  }
  // Bandai's bones run along x: the hips' frame is not the world's, yet the heading follows the walk.
  EXPECT_LT(heading_error_rad(*take), 0.35);
  // The same definition on a rig whose joint 0 is the hips.
  auto walk_file = read_skeleton_motion(data_path("bvh/wspr/walk.bvh"));
  ASSERT_TRUE(walk_file.ok()) << walk_file.error().message;
  const ParsedMotion& walk = *walk_file;
  EXPECT_EQ(find_body_root(walk.skeleton).chain, std::vector<int>{0});
  EXPECT_LT(heading_error_rad(walk), 0.35);
}

TEST(BodyRoot, SettingTheTransformMovesTheHipsNotTheStaticRoot) {
  const auto take = load_bandai("dataset-1_walk_normal_001.bvh");
  if (!take) GTEST_SKIP() << "shared Bandai Namco takes not present";
  const BodyRoot root = find_body_root(take->skeleton);
  Motion motion = take->motion;
  const RootTransform wanted{Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitY())) *
                                 body_root_transform(root, motion, 10).rotation,
                             Eigen::Vector3f(1.0f, 0.9f, -2.0f)};
  const Eigen::Vector3f static_root(motion.root_position(10));
  set_body_root_transform(root, motion, 10, wanted);
  const RootTransform got = body_root_transform(root, motion, 10);
  EXPECT_LT((got.position - wanted.position).norm(), 1e-5);
  EXPECT_GT(std::abs(got.rotation.dot(wanted.rotation)), 1.0f - 1e-6f);
  EXPECT_EQ(Eigen::Vector3f(motion.root_position(10)), static_root);
}

}  // namespace
}  // namespace mw
