#include "motion/body_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/test_data.h"
#include "motion/body_root.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

using mw::testing::data_path;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

// The heading of a body whose left points at angle `theta` from the convention's frame: heading θ has its left at
// (cos θ, 0, -sin θ).
Eigen::Vector3f left_at(double theta) { return {float(std::cos(theta)), 0.0f, float(-std::sin(theta))}; }

TEST(BodyHeading, FollowsTheAxesConvention) {
  const BodyHeading facing_z;
  EXPECT_TRUE(facing_z.forward().isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_DOUBLE_EQ(facing_z.heading_rad(), 0.0);
  // Left along -z: the body faces +x, heading +90 degrees (counter-clockwise seen from above).
  const std::optional<BodyHeading> facing_x = heading_from_across(Eigen::Vector3f(0.0f, 0.3f, -0.25f));
  ASSERT_TRUE(facing_x);
  EXPECT_TRUE(facing_x->left.isApprox(-Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE(facing_x->forward().isApprox(Eigen::Vector3f::UnitX()));
  EXPECT_NEAR(facing_x->heading_rad(), 0.5 * kPi, 1e-6);
  for (double theta : {-3.0, -1.2, 0.4, 2.9}) {
    const std::optional<BodyHeading> heading = heading_from_across(0.31f * left_at(theta));
    ASSERT_TRUE(heading);
    EXPECT_NEAR(heading->heading_rad(), theta, 1e-6) << theta;
    EXPECT_NEAR(heading->forward().x(), std::sin(theta), 1e-6);
    EXPECT_NEAR(heading->forward().z(), std::cos(theta), 1e-6);
  }
  // In the heading frame the body's left is +x and its front +z.
  const BodyHeading turned = *heading_from_across(left_at(0.7));
  EXPECT_TRUE(turned.to_heading_frame(turned.left).isApprox(Eigen::Vector3f::UnitX()));
  EXPECT_TRUE(turned.to_heading_frame(turned.forward()).isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_FLOAT_EQ(turned.to_heading_frame(Eigen::Vector3f(0, 2, 0)).y(), 2.0f);
}

TEST(BodyHeading, EdgeOnHasNone) {
  EXPECT_FALSE(heading_from_across(Eigen::Vector3f(0.0f, 0.4f, 0.0f)));     // lying along the line: vertical
  EXPECT_FALSE(heading_from_across(Eigen::Vector3f(5e-7f, 0.4f, -5e-7f)));  // within 1e-6 of vertical
  EXPECT_FALSE(heading_from_across(Eigen::Vector3f(NAN, 0.0f, 1.0f)));      // not finite
  EXPECT_TRUE(heading_from_across(Eigen::Vector3f(2e-6f, 0.4f, 0.0f)));
}

TEST(HeadingTracker, KeepsTheLastHeadingThroughEdgeOnFrames) {
  HeadingTracker tracker;
  EXPECT_TRUE(tracker.update(Eigen::Vector3f::UnitY()).forward().isApprox(Eigen::Vector3f::UnitZ()));  // before any
  EXPECT_NEAR(tracker.update(left_at(1.0)).heading_rad(), 1.0, 1e-6);
  EXPECT_NEAR(tracker.update(Eigen::Vector3f::UnitY()).heading_rad(), 1.0, 1e-6);
  EXPECT_NEAR(tracker.update(Eigen::Vector3f::Zero()).heading_rad(), 1.0, 1e-6);
  EXPECT_NEAR(tracker.update(left_at(-0.5)).heading_rad(), -0.5, 1e-6);
  EXPECT_NEAR(tracker.current().heading_rad(), -0.5, 1e-6);
}

TEST(BodyHeading, UnwrapsAcrossHalfATurn) {
  std::vector<BodyHeading> headings;
  for (int f = 0; f < 40; ++f) headings.push_back(*heading_from_across(left_at(2.5 + 0.1 * f)));  // 2.5 to 6.4 rad
  const std::vector<double> unwrapped = unwrap_headings_rad(headings);
  ASSERT_EQ(unwrapped.size(), headings.size());
  for (int f = 0; f < 40; ++f) EXPECT_NEAR(unwrapped[f], 2.5 + 0.1 * f, 1e-5) << f;
  EXPECT_NEAR(wrap_heading_rad(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_heading_rad(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_heading_rad(-0.25), -0.25, 1e-12);
}

TEST(RotationHeading, ReadsTheYawOfTheForwardAxis) {
  for (double theta : {-2.0, 0.0, 0.6, 3.0}) {
    EXPECT_NEAR(rotation_heading_rad(heading_rotation(theta)), theta, 1e-6) << theta;
    // A rig whose forward is its local +x: the rest pose has heading 0, the same turn gives the same heading.
    EXPECT_NEAR(
        rotation_heading_rad(heading_rotation(theta) * Eigen::Quaternionf::Identity(), Eigen::Vector3f::UnitX()), theta,
        1e-6);
    // Tilted forward by 30 degrees: the floor projection keeps the heading.
    const Eigen::Quaternionf tilted = heading_rotation(theta) * Eigen::AngleAxisf(0.5236f, Eigen::Vector3f::UnitX());
    EXPECT_NEAR(rotation_heading_rad(tilted), theta, 1e-5);
    // Lying on its back (forward turned to +y): the side axis gives the heading.
    const Eigen::Quaternionf lying =
        heading_rotation(theta) * Eigen::AngleAxisf(-0.5f * float(kPi), Eigen::Vector3f::UnitX());
    EXPECT_NEAR(std::abs(wrap_heading_rad(rotation_heading_rad(lying) - theta)), 0.0, 1e-5) << theta;
  }
}

struct RealTake {
  ParsedMotion parsed;
  JointRoleMap roles;
  std::vector<float> positions;
};

RealTake read_take(const std::string& relative) {
  auto parsed = read_skeleton_motion(data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  RealTake take;
  if (!parsed.ok()) return take;
  take.parsed = std::move(*parsed);
  take.roles = map_joint_roles(take.parsed.skeleton);
  take.positions = global_positions(take.parsed.skeleton, take.parsed.motion);
  return take;
}

// On real takes the heading from the hips line and the heading from the body root's rotation are two readings of
// one pelvis: they agree within a few degrees on every frame.
TEST(BodyHeading, HipsLineAgreesWithTheBodyRootOnRealTakes) {
  for (const char* file : {"bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh", "amc/cmu86/86_01.amc"}) {
    const RealTake take = read_take(file);
    ASSERT_GT(take.parsed.motion.frame_count, 100) << file;
    const int joints = take.parsed.motion.joint_count;
    const std::vector<BodyHeading> hips = body_headings(take.positions, joints, take.roles, HeadingLine::Hips);
    ASSERT_EQ(int(hips.size()), take.parsed.motion.frame_count);
    const BodyRoot root = find_body_root(take.parsed.skeleton);
    // rotation_heading_rad measures from the rest pose; the hips line from +z. At rest the body root's frame is the
    // world's, so the two differ by the yaw of forward_local.
    const double rest_yaw = std::atan2(root.forward_local.x(), root.forward_local.z());
    double worst = 0.0;
    for (int f = 0; f < take.parsed.motion.frame_count; ++f) {
      const double from_rotation =
          rotation_heading_rad(body_root_transform(root, take.parsed.motion, f).rotation, root.forward_local);
      worst = std::max(worst, std::abs(wrap_heading_rad(hips[f].heading_rad() - rest_yaw - from_rotation)));
    }
    // The pelvis tilts little, so the floor projections of its forward axis and of its hip line differ by little.
    EXPECT_LT(worst, 12.0 * kDegree) << file;
    std::cout << file << ": hips line vs body root heading, worst " << worst / kDegree << " degrees\n";

    // The shoulders turn with the hips but not rigidly: within 60 degrees of the hips' heading on every frame.
    const std::vector<BodyHeading> both =
        body_headings(take.positions, joints, take.roles, HeadingLine::HipsAndShoulders);
    for (size_t f = 0; f < both.size(); ++f) {
      ASSERT_LT(std::abs(wrap_heading_rad(both[f].heading_rad() - hips[f].heading_rad())), 60.0 * kDegree) << f;
    }
  }
}

// The rest lengths are sums of bone offsets; a posed leg has the same bones, so its length is the rest length.
TEST(BodyLengths, RestAndPosedLegsAgreeOnRealTakes) {
  for (const char* file : {"bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh", "amc/cmu86/86_01.amc"}) {
    const RealTake take = read_take(file);
    const BodyLengths rest = rest_body_lengths(take.parsed.skeleton, take.roles);
    ASSERT_TRUE(rest.known()) << file;
    EXPECT_GT(rest.leg_m, 0.6) << file;
    EXPECT_LT(rest.leg_m, 1.1) << file;
    EXPECT_GT(rest.trunk_m, 0.4) << file;
    // Standing height is about trunk plus leg plus the foot: close to the rest pose's vertical extent.
    EXPECT_NEAR(rest.body_m(), take.parsed.skeleton.rest_height(), 0.25 * take.parsed.skeleton.rest_height()) << file;
    const double posed = posed_leg_length_m(take.positions, take.parsed.motion.joint_count, take.roles);
    EXPECT_NEAR(posed, rest.leg_m, 0.02 * rest.leg_m) << file;
    std::cout << file << ": trunk " << rest.trunk_m << " m, leg " << rest.leg_m << " m (posed " << posed
              << " m), rest height " << take.parsed.skeleton.rest_height() << " m\n";
  }
}

TEST(BodyLengths, UnknownWithoutTheRoles) {
  const RealTake take = read_take("bvh/cmu131/131_03.bvh");
  JointRoleMap roles = take.roles;
  roles[JointRole::Head] = -1;
  const BodyLengths lengths = rest_body_lengths(take.parsed.skeleton, roles);
  EXPECT_FALSE(lengths.known());
  EXPECT_EQ(lengths.trunk_m, 0.0);
  EXPECT_GT(lengths.leg_m, 0.0);
  EXPECT_EQ(lengths.body_m(), 0.0);
  // The head's chain does not reach the left hip: not a trunk.
  roles = take.roles;
  roles[JointRole::Root] = roles[JointRole::LeftHip];
  EXPECT_EQ(rest_body_lengths(take.parsed.skeleton, roles).trunk_m, 0.0);
}

}  // namespace
}  // namespace mw
