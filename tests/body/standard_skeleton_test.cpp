#include "body/standard_skeleton.h"

#include <gtest/gtest.h>

#include <string>

namespace mw {
namespace {

TEST(StandardSkeleton, HasTheRootAnd28JointsWithTheBodyNames) {
  const Skeleton& skeleton = standard_skeleton();
  ASSERT_EQ(skeleton.joint_count(), 29);
  EXPECT_EQ(skeleton.joints[0].name, "Hips");
  EXPECT_EQ(skeleton.joints[0].parent, -1);
  for (const char* name : {"LowerBack", "Spine", "Spine1", "Neck", "Neck1", "Head", "LeftShoulder", "LeftArm",
                           "LeftForeArm", "LeftHand", "LeftFingerBase", "LeftHandFinger1", "LThumb", "LeftUpLeg",
                           "LeftLeg", "LeftFoot", "LeftToeBase", "RightToeBase", "RThumb"}) {
    EXPECT_GE(skeleton.find_joint(name), 0) << name;
  }
  // The zero-length hip bones of the rig are merged into Hips.
  EXPECT_EQ(skeleton.find_joint("LHipJoint"), -1);
  EXPECT_EQ(skeleton.joints[skeleton.find_joint("LeftUpLeg")].parent, 0);
  for (int j = 1; j < skeleton.joint_count(); ++j) EXPECT_LT(skeleton.joints[j].parent, j);
  EXPECT_EQ(standard_joint_names()[index_of(StandardJoint::RightHand)], "RightHand");
}

TEST(StandardSkeleton, RestIsATPoseStandingOnTheFloor) {
  const auto rest = standard_rest_positions();
  const Eigen::Vector3f arm = rest[index_of(StandardJoint::LeftHand)] - rest[index_of(StandardJoint::LeftArm)];
  EXPECT_GT(arm.normalized().x(), 0.999f);  // the left arm lies along +X
  EXPECT_NEAR(rest[index_of(StandardJoint::LeftFoot)].y(), 0.068f, 0.001f);
  EXPECT_NEAR(standard_skeleton().rest_height(), 1.569f, 0.002f);  // toe tip (y 0.021) to the head's tail (1.590)
  EXPECT_NEAR(rest[index_of(StandardJoint::LeftUpLeg)].x(), -rest[index_of(StandardJoint::RightUpLeg)].x(), 1e-6f);
}

}  // namespace
}  // namespace mw
