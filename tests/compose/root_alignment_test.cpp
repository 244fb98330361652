// Root alignment (section 6.3): heading equal at the joining frames, root on root in X-Z, height kept.
#include "compose/root_alignment.h"

#include <gtest/gtest.h>

#include <numbers>

#include "compose_test_support.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::angle_difference;
using mw::testing::load_sample;

TEST(RootHeading, IsTheYawAboutUpOfTheForwardAxis) {
  for (double yaw : {0.0, 0.5, -2.0, 3.0}) {
    EXPECT_NEAR(rotation_heading_rad(heading_rotation(yaw)), yaw, 1e-6);
    // Tilting (pitch about x, roll about z) after turning does not change the heading.
    const Eigen::Quaternionf tilted = heading_rotation(yaw) *
                                      Eigen::Quaternionf(Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitX())) *
                                      Eigen::Quaternionf(Eigen::AngleAxisf(-0.3f, Eigen::Vector3f::UnitZ()));
    EXPECT_NEAR(angle_difference(rotation_heading_rad(tilted), yaw), 0.0, 1e-6);
  }
  // yaw θ turns +z into (sin θ, 0, cos θ): a quarter turn faces +x.
  EXPECT_NEAR((heading_rotation(0.5 * std::numbers::pi) * Eigen::Vector3f::UnitZ()).x(), 1.0, 1e-6);
}

TEST(RootHeading, FollowsTheHipsOnRealData) {
  const ParsedMotion parsed = load_sample("bvh/cmu05/005_02.bvh");
  const JointRoleMap roles = map_joint_roles(parsed.skeleton);
  const Eigen::Vector3f forward = body_forward_axis(parsed.skeleton);
  const std::vector<float> positions = global_positions(parsed.skeleton, parsed.motion);
  const int joints = parsed.motion.joint_count;
  for (int f = 0; f < parsed.motion.frame_count; f += 50) {
    auto at = [&](JointRole role) { return Eigen::Vector3f(&positions[(size_t(f) * joints + roles[role]) * 3]); };
    const Eigen::Vector3f facing = (at(JointRole::LeftHip) - at(JointRole::RightHip)).cross(Eigen::Vector3f::UnitY());
    EXPECT_LT(angle_difference(rotation_heading_rad(parsed.motion.local_rotation(f, 0), forward),
                               std::atan2(facing.x(), facing.z())),
              0.15)
        << "frame " << f;
  }
}

TEST(AlignRoot, GivesBTheHeadingAndRootOfAAtTheJoin) {
  const ParsedMotion a = load_sample("bvh/cmu05/005_02.bvh");
  const ParsedMotion b = load_sample("bvh/cmu05/005_06.bvh");
  const int a_frame = 300, b_frame = 40;
  const RootAlignment alignment = align_root(a.motion, a_frame, b.motion, b_frame);
  Motion aligned = b.motion;
  apply_root_alignment(aligned, alignment);
  EXPECT_LT(angle_difference(rotation_heading_rad(aligned.local_rotation(b_frame, 0)),
                             rotation_heading_rad(a.motion.local_rotation(a_frame, 0))),
            1e-5);
  EXPECT_NEAR(aligned.root_position(b_frame).x(), a.motion.root_position(a_frame).x(), 1e-5);
  EXPECT_NEAR(aligned.root_position(b_frame).z(), a.motion.root_position(a_frame).z(), 1e-5);
  for (int f = 0; f < b.motion.frame_count; f += 37) {
    EXPECT_FLOAT_EQ(aligned.root_position(f).y(), b.motion.root_position(f).y()) << "height is kept";
  }
}

TEST(RootAlignment, ComposesAndInverts) {
  const RootAlignment first{0.7, 1.0, -2.0, 0.1}, second{-1.9, 0.3, 0.4, 0.0};
  const Eigen::Vector3f p(0.2f, 1.1f, -0.7f);
  const Eigen::Vector3f twice = second.apply(first.apply(p)), once = second.after(first).apply(p);
  EXPECT_LT((twice - once).norm(), 1e-5f);
  const RootAlignment back = mw::testing::inverse(first);
  EXPECT_LT((back.apply(first.apply(p)) - p).norm(), 1e-5f);
}

}  // namespace
}  // namespace mw
