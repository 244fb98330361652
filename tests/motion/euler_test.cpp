#include "motion/euler.h"

#include <gtest/gtest.h>

#include <random>

namespace mw {
namespace {

constexpr EulerOrder kOrders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                                  EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};

TEST(Euler, ParsesOrderNamesCaseInsensitively) {
  EXPECT_EQ(*parse_euler_order("xyz"), EulerOrder::XYZ);
  EXPECT_EQ(*parse_euler_order("ZXY"), EulerOrder::ZXY);
  EXPECT_FALSE(parse_euler_order("XY").ok());
  const Result<EulerOrder> bad = parse_euler_order("XXY");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "unknown Euler order 'XXY': expected XYZ, XZY, YXZ, YZX, ZXY or ZYX");
  for (EulerOrder order : kOrders) EXPECT_EQ(*parse_euler_order(euler_order_name(order)), order);
}

TEST(Euler, IntrinsicProductInListedOrder) {
  // ZYX with (90, 0, 0) degrees is a quarter turn about Z: X goes to Y.
  const Eigen::Quaterniond q = euler_to_quaternion(EulerOrder::ZYX, {M_PI / 2, 0, 0});
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  // XYZ (a, b, 0): R = Rx(a) Ry(b), so Z is first turned about Y, then about X.
  const Eigen::Quaterniond r = euler_to_quaternion(EulerOrder::XYZ, {M_PI / 2, M_PI / 2, 0});
  const Eigen::Vector3d expected = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
                                   (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ());
  EXPECT_TRUE((r * Eigen::Vector3d::UnitZ()).isApprox(expected, 1e-12));
}

TEST(Euler, RoundTripsEveryOrderIncludingGimbalLock) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> middle(-M_PI / 2, M_PI / 2);
  for (EulerOrder order : kOrders) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Vector3d angles(angle(random), middle(random), angle(random));
      if (trial == 0) angles[1] = M_PI / 2;
      if (trial == 1) angles[1] = -M_PI / 2;
      const Eigen::Quaterniond q = euler_to_quaternion(order, angles);
      const Eigen::Vector3d back = quaternion_to_euler(order, q);
      const Eigen::Quaterniond q2 = euler_to_quaternion(order, back);
      EXPECT_NEAR(std::abs(q.dot(q2)), 1.0, 1e-9) << euler_order_name(order) << " trial " << trial;
      EXPECT_LE(std::abs(back[1]), M_PI / 2 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace mw
