// Ceres refinement of the window alignment: it never raises the cost, and against an outlier joint the robust
// loss lowers it. Residuals are compared, not parameters.
#include "compose/alignment_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "compose_test_support.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::load_sample;

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

TEST(RefineAlignment, NeverRaisesTheCostOnRealPairs) {
  const ParsedMotion a = load_sample("bvh/cmu05/005_02.bvh");
  const ParsedMotion b = load_sample("bvh/cmu05/005_11.bvh");
  const std::vector<float> pa = global_positions(a.skeleton, a.motion), pb = global_positions(b.skeleton, b.motion);
  const WindowSampling sampling = make_window_sampling(60.0, a.motion.joint_count, {});
  std::mt19937 random(1);
  int lowered = 0;
  for (RobustLoss loss : {RobustLoss::Huber, RobustLoss::Cauchy}) {
    for (int trial = 0; trial < 10; ++trial) {
      const int i = std::uniform_int_distribution<int>(0, a.motion.frame_count - 1)(random);
      const int j = std::uniform_int_distribution<int>(0, b.motion.frame_count - 1)(random);
      const WindowPoints points = sample_window_points(pa, a.motion.frame_count, i, pb, b.motion.frame_count, j,
                                                       a.motion.joint_count, 60.0, sampling);
      const WindowMatch closed_form = fit_rigid_2d(points.a_positions, points.b_positions, points.weights);
      RefinementOptions options;
      options.loss = loss;
      options.refine_height = trial % 2 == 1;
      auto refined = refine_alignment(points, closed_form.alignment, options);
      ASSERT_TRUE(refined.ok()) << refined.error().message;
      EXPECT_LE(refined->cost_refined, refined->cost_closed_form) << "pair " << i << ", " << j;
      if (refined->cost_refined < refined->cost_closed_form) ++lowered;
      EXPECT_NEAR(refined->cost_closed_form, alignment_cost(points, closed_form.alignment, options),
                  1e-12 + 1e-9 * refined->cost_closed_form);
      EXPECT_NEAR(refined->cost_refined, alignment_cost(points, refined->refined, options),
                  1e-12 + 1e-9 * refined->cost_refined);
      if (options.refine_height) {
        EXPECT_LE(std::abs(refined->refined.dy_m), options.max_height_offset_m + 1e-12);
      }
    }
  }
  // The solver does move: velocities and the robust loss are not what the closed form minimises.
  EXPECT_GE(lowered, 15);
}

TEST(RefineAlignment, RobustLossLowersTheCostAgainstAnOutlierJoint) {
  const ParsedMotion take = load_sample("amc/cmu86/86_01.amc");
  const std::vector<float> positions = global_positions(take.skeleton, take.motion);
  const JointRoleMap roles = map_joint_roles(take.skeleton);
  const WindowSampling sampling = make_window_sampling(take.motion.frame_rate, take.motion.joint_count, {});
  const int frame = 2000;
  WindowPoints points =
      sample_window_points(positions, take.motion.frame_count, frame, positions, take.motion.frame_count, frame,
                           take.motion.joint_count, take.motion.frame_rate, sampling);
  // A is B turned and moved; then A's left wrist is off by 0.8 m sideways in the whole window (a marker swap).
  const RootAlignment truth{0.9, 1.2, -0.4};
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(truth.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const int outlier = roles[JointRole::LeftWrist];
  ASSERT_GE(outlier, 0);
  std::vector<bool> is_outlier;
  for (size_t p = 0; p < points.weights.size(); ++p) {
    points.a_positions[p] = rotation * points.b_positions[p] + Eigen::Vector3d(truth.dx_m, 0.0, truth.dz_m);
    points.a_velocities[p] = rotation * points.b_velocities[p];
    const bool bad = sampling.joints[p % sampling.joints.size()] == outlier;
    if (bad) points.a_positions[p] += Eigen::Vector3d(0.8, 0.0, 0.3);
    is_outlier.push_back(bad);
  }
  const WindowMatch closed_form = fit_rigid_2d(points.a_positions, points.b_positions, points.weights);
  auto refined = refine_alignment(points, closed_form.alignment, {});
  ASSERT_TRUE(refined.ok()) << refined.error().message;
  // The outlier's own robust cost remains; the rest of the window fits again.
  EXPECT_LT(refined->cost_refined, 0.9 * refined->cost_closed_form);

  // The other joints' residuals: least squares spreads the outlier over them, the robust loss does not.
  auto inlier_residuals = [&](const RootAlignment& alignment) {
    const std::vector<double> all = position_residuals_m(points, alignment);
    std::vector<double> inliers;
    for (size_t p = 0; p < all.size(); ++p) {
      if (!is_outlier[p]) inliers.push_back(all[p]);
    }
    return inliers;
  };
  const double before = median(inlier_residuals(closed_form.alignment));
  const double after = median(inlier_residuals(refined->refined));
  EXPECT_GT(before, 0.005);
  EXPECT_LT(after, 0.25 * before);
}

TEST(RefineAlignment, RefusesAnEmptyWindow) { EXPECT_FALSE(refine_alignment({}, {}, {}).ok()); }

// The hardening issue: a Ceres failure is one line of text, without Ceres' report or pointer addresses.
TEST(RefineAlignment, ASolverFailureIsOneLine) {
  WindowPoints points;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 4; ++k) {
    points.a_positions.push_back({nan, 1.0, k * 0.1});
    points.b_positions.push_back({0.0, 1.0, k * 0.1});
    points.a_velocities.push_back({0.0, 0.0, 0.0});
    points.b_velocities.push_back({0.0, 0.0, 0.0});
    points.weights.push_back(1.0);
  }
  auto refined = refine_alignment(points, {}, {});
  ASSERT_FALSE(refined.ok());
  const std::string& message = refined.error().message;
  EXPECT_EQ(message.rfind("alignment refinement failed (", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.find("0x"), std::string::npos) << message;
  EXPECT_LE(message.size(), 220u) << message;
}

}  // namespace
}  // namespace mw
