// Retargeting a real take onto the standard skeleton and back onto its own rig keeps its limb directions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "body/retarget.h"
#include "body/retarget_back.h"
#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using R = JointRole;
using Vec3 = Eigen::Vector3f;

fs::path shared_data(const std::string& relative) {
  return fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data" / relative;
}

struct Limb {
  R from, to;
};
// Upper arms, forearms, hands (where the rig has a hand end), thighs, shins and feet.
constexpr Limb kLimbs[] = {
    {R::LeftShoulder, R::LeftElbow},   {R::LeftElbow, R::LeftWrist},   {R::LeftWrist, R::LeftHand},
    {R::RightShoulder, R::RightElbow}, {R::RightElbow, R::RightWrist}, {R::RightWrist, R::RightHand},
    {R::LeftHip, R::LeftKnee},         {R::LeftKnee, R::LeftAnkle},    {R::LeftAnkle, R::LeftToe},
    {R::RightHip, R::RightKnee},       {R::RightKnee, R::RightAnkle},  {R::RightAnkle, R::RightToe},
};

double angle_deg(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

struct Errors {
  double mean = 0, max = 0, hip_line_max = 0, shoulder_line_max = 0, heading_max = 0;
  int samples = 0;
};

Vec3 forward_of(const Vec3& left, const Vec3& right) {
  Vec3 forward = (left - right).cross(Vec3::UnitY());
  forward.y() = 0.0f;
  return forward.normalized();
}

// Limb-direction angles between two motions of one skeleton, over every frame.
Errors compare(const Skeleton& skeleton, const Motion& a, const Motion& b) {
  const JointRoleMap roles = map_joint_roles(skeleton);
  const auto pa = global_positions(skeleton, a), pb = global_positions(skeleton, b);
  const int joints = skeleton.joint_count();
  Errors errors;
  double sum = 0;
  for (int f = 0; f < a.frame_count; ++f) {
    auto point = [&](const std::vector<float>& p, R role) { return Vec3(&p[3 * (f * joints + roles[role])]); };
    for (const Limb& limb : kLimbs) {
      if (!roles.has(limb.from) || !roles.has(limb.to)) continue;
      const Vec3 source = point(pa, limb.to) - point(pa, limb.from);
      if (source.norm() < 0.01f) continue;  // a zero-length bone (some rigs' hand end sits on the wrist)
      const double angle = angle_deg(source, point(pb, limb.to) - point(pb, limb.from));
      sum += angle;
      errors.max = std::max(errors.max, angle);
      ++errors.samples;
    }
    auto line = [&](const std::vector<float>& p, R left, R right) -> Vec3 { return point(p, left) - point(p, right); };
    errors.hip_line_max =
        std::max(errors.hip_line_max, angle_deg(line(pa, R::LeftHip, R::RightHip), line(pb, R::LeftHip, R::RightHip)));
    errors.shoulder_line_max =
        std::max(errors.shoulder_line_max,
                 angle_deg(line(pa, R::LeftShoulder, R::RightShoulder), line(pb, R::LeftShoulder, R::RightShoulder)));
    errors.heading_max =
        std::max(errors.heading_max, angle_deg(forward_of(point(pa, R::LeftHip), point(pa, R::RightHip)),
                                               forward_of(point(pb, R::LeftHip), point(pb, R::RightHip))));
  }
  errors.mean = errors.samples ? sum / errors.samples : 0;
  return errors;
}

void round_trip(const std::string& label, const fs::path& path) {
  if (!fs::exists(path)) GTEST_SKIP() << "data not present: " << path;
  auto parsed = read_skeleton_motion(path);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  // The first 2,000 frames of each take (all of the shorter ones).
  auto take = extract_frames(parsed->motion, 0, std::min(parsed->motion.frame_count, 2000));
  ASSERT_TRUE(take.ok());
  auto standard = retarget_to_standard(parsed->skeleton, *take, {}, path.filename().string());
  ASSERT_TRUE(standard.ok()) << standard.error().message;
  auto back = retarget_from_standard(standard->motion, parsed->skeleton, path.filename().string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->frame_count, take->frame_count);
  ASSERT_EQ(back->joint_count, parsed->skeleton.joint_count());

  const Errors errors = compare(parsed->skeleton, *take, *back);
  std::cout << "[round trip] " << label << " (" << path.filename().string() << ", " << take->frame_count << " frames, "
            << standard->report.convention << "): limb direction error mean " << errors.mean << " deg, max "
            << errors.max << " deg over " << errors.samples << " limb samples; hip line max " << errors.hip_line_max
            << " deg, shoulder line max " << errors.shoulder_line_max << " deg, heading max " << errors.heading_max
            << " deg\n";
  EXPECT_GE(errors.samples, 8 * take->frame_count) << label;  // at least the arms and legs
  EXPECT_LT(errors.max, 3.0) << label;
  EXPECT_LT(errors.mean, 0.5) << label;
  EXPECT_LT(errors.hip_line_max, 3.0) << label;
  EXPECT_LT(errors.heading_max, 3.0) << label;
}

TEST(RoundTrip, Cmu131Bvh) { round_trip("CMU 131 BVH", mw::testing::data_path("bvh/cmu131/131_03.bvh")); }
TEST(RoundTrip, CmuAsfAmc) { round_trip("CMU ASF/AMC", mw::testing::data_path("amc/cmu86/86_01.amc")); }
TEST(RoundTrip, Hdm05AsfAmc) { round_trip("HDM05 ASF/AMC", mw::testing::data_path("amc/hdm05/HDM_bk_walk.amc")); }
TEST(RoundTrip, IcloneCmu05) { round_trip("iClone (cmu05)", mw::testing::data_path("bvh/cmu05/005_02.bvh")); }
TEST(RoundTrip, WsprWalk) { round_trip("wspr walk", mw::testing::data_path("bvh/wspr/walk.bvh")); }
TEST(RoundTrip, Bandai) {
  round_trip("Bandai", shared_data("bvh/bandai-dataset1/dataset-1_dance-short_normal_001.bvh"));
}
TEST(RoundTrip, MixamoStyle) { round_trip("Mixamo-style", shared_data("bvh/dialects/test_freebvh.bvh")); }
TEST(RoundTrip, MocapBank) { round_trip("MocapBank", shared_data("bvh/dialects/test_mocapbank.bvh")); }
TEST(RoundTrip, AvWalk) { round_trip("AV walk", shared_data("bvh/dialects/AV_8Walk_Meredith_HVHA_Rep1.bvh")); }

// A motion that is not on the standard skeleton is refused with one line naming the rig.
TEST(RoundTrip, RefusesAMotionOffTheStandardSkeleton) {
  auto parsed = read_skeleton_motion(mw::testing::data_path("bvh/cmu131/131_03.bvh"));
  ASSERT_TRUE(parsed.ok());
  auto back = retarget_from_standard(parsed->motion, parsed->skeleton, "131_03.bvh");
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("131_03.bvh"), std::string::npos) << back.error().message;
  EXPECT_NE(back.error().message.find("standard skeleton"), std::string::npos) << back.error().message;
}

}  // namespace
}  // namespace mw
