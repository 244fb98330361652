// The two-bone IK that keeps planted feet in place, on a real take's legs.
#include "compose/foot_planting.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/test_data.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

struct Frame {
  std::vector<float> p, q;
  Vec3 position(int j) const { return Vec3(&p[3 * j]); }
  Quat rotation(int j) const { return Quat(Eigen::Map<const Quat>(&q[4 * j])); }
};

Frame pose(const Skeleton& skeleton, const Motion& motion, int frame) {
  Frame out{std::vector<float>(3 * skeleton.joint_count()), std::vector<float>(4 * skeleton.joint_count())};
  frame_global_pose(skeleton, motion, frame, out.p.data(), out.q.data());
  return out;
}

class TwoBoneIk : public ::testing::Test {
 protected:
  void SetUp() override {
    auto parsed = read_skeleton_motion(mw::testing::data_path("bvh/cmu131/131_03.bvh"));
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    skeleton_ = parsed->skeleton;
    motion_ = parsed->motion;
    const JointRoleMap roles = map_joint_roles(skeleton_);
    leg_ = {roles[JointRole::LeftHip], roles[JointRole::LeftKnee], roles[JointRole::LeftAnkle]};
    other_ankle_ = roles[JointRole::RightAnkle];
    head_ = roles[JointRole::Head];
    ASSERT_GE(leg_.ankle, 0);
  }

  Skeleton skeleton_;
  Motion motion_;
  LegJoints leg_;
  int other_ankle_ = -1, head_ = -1;
  static constexpr int kFrame = 300;
};

TEST_F(TwoBoneIk, ReachesTheTargetKeepsTheKneePlaneAndTurnsTheFoot) {
  const Frame before = pose(skeleton_, motion_, kFrame);
  const Vec3 H = before.position(leg_.hip), K = before.position(leg_.knee), A = before.position(leg_.ankle);
  const Vec3 target = A + Vec3(0.06f, 0.04f, -0.05f);  // within reach: the leg bends more
  const Quat foot = Quat(Eigen::AngleAxisf(0.3f, Vec3::UnitY())) * before.rotation(leg_.ankle);
  ASSERT_TRUE(solve_two_bone_ik(skeleton_, motion_, kFrame, leg_, target, foot));
  const Frame after = pose(skeleton_, motion_, kFrame);

  EXPECT_LT((after.position(leg_.ankle) - target).norm(), 1e-4f);
  // The knee stays in the plane of the hip, the target and its old position.
  const Vec3 normal = (target - H).cross(K - H).normalized();
  EXPECT_LT(std::abs(normal.dot(after.position(leg_.knee) - H)), 1e-4f);
  // ... on the same side of the hip-target line (the knee does not flip backwards).
  const Vec3 axis = (target - H).normalized();
  const Vec3 old_side = (K - H) - (K - H).dot(axis) * axis,
             new_side = (after.position(leg_.knee) - H) - (after.position(leg_.knee) - H).dot(axis) * axis;
  EXPECT_GT(old_side.dot(new_side), 0.0f);
  // Bone lengths are those of the skeleton; the foot has the asked global rotation.
  EXPECT_NEAR((after.position(leg_.knee) - H).norm(), (K - H).norm(), 1e-4f);
  EXPECT_NEAR((after.position(leg_.ankle) - after.position(leg_.knee)).norm(), (A - K).norm(), 1e-4f);
  EXPECT_LT(after.rotation(leg_.ankle).angularDistance(foot), 1e-3f);
  // Nothing but the leg moved.
  EXPECT_LT((after.position(leg_.hip) - H).norm(), 1e-6f);
  EXPECT_LT((after.position(other_ankle_) - before.position(other_ankle_)).norm(), 1e-6f);
  EXPECT_LT((after.position(head_) - before.position(head_)).norm(), 1e-6f);
  const Frame next = pose(skeleton_, motion_, kFrame + 1);
  EXPECT_NE((next.position(leg_.ankle) - after.position(leg_.ankle)).norm(), 0.0f);  // other frames untouched
}

TEST_F(TwoBoneIk, AnOutOfReachTargetStretchesTheLegTowardIt) {
  const Frame before = pose(skeleton_, motion_, kFrame);
  const Vec3 H = before.position(leg_.hip), K = before.position(leg_.knee), A = before.position(leg_.ankle);
  const float length = (K - H).norm() + (A - K).norm();
  const Vec3 target = H + Vec3(0.3f, -1.0f, 0.4f).normalized() * (2.0f * length);
  ASSERT_TRUE(solve_two_bone_ik(skeleton_, motion_, kFrame, leg_, target, before.rotation(leg_.ankle), 0.99));
  const Frame after = pose(skeleton_, motion_, kFrame);
  const Vec3 reached = after.position(leg_.ankle) - H;
  EXPECT_NEAR(reached.norm(), 0.99f * length, 1e-3f);
  EXPECT_GT(reached.normalized().dot((target - H).normalized()), 0.99999f);
}

TEST_F(TwoBoneIk, DegenerateRequestsChangeNothing) {
  const std::vector<float> rotations = motion_.local_rotations;
  const Frame before = pose(skeleton_, motion_, kFrame);
  // The target on the hip itself, and a "leg" whose knee is not below its hip.
  EXPECT_FALSE(solve_two_bone_ik(skeleton_, motion_, kFrame, leg_, before.position(leg_.hip), Quat::Identity()));
  EXPECT_FALSE(solve_two_bone_ik(skeleton_, motion_, kFrame, {leg_.ankle, leg_.knee, leg_.hip},
                                 before.position(leg_.ankle), Quat::Identity()));
  EXPECT_FALSE(
      solve_two_bone_ik(skeleton_, motion_, kFrame, {-1, leg_.knee, leg_.ankle}, Vec3::Zero(), Quat::Identity()));
  EXPECT_EQ(motion_.local_rotations, rotations);
}

}  // namespace
}  // namespace mw
