#include "motion/units.h"

#include <gtest/gtest.h>

namespace mw {
namespace {

TEST(Units, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(*parse_length_unit("cm"), LengthUnit::Centimetre);
  EXPECT_EQ(*parse_length_unit("inch"), LengthUnit::Inch);
  EXPECT_EQ(*parse_length_unit("cmu"), LengthUnit::Cmu);
  auto bad = parse_length_unit("furlong");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "unknown length unit 'furlong': expected m, cm, mm, inch or cmu");
}

TEST(Units, InfersTheUnitThatMakesAStandingHuman) {
  EXPECT_EQ(infer_length_unit(172.0).unit, LengthUnit::Centimetre);
  EXPECT_EQ(infer_length_unit(1.72).unit, LengthUnit::Metre);
  EXPECT_EQ(infer_length_unit(1720.0).unit, LengthUnit::Millimetre);
  EXPECT_EQ(infer_length_unit(67.0).unit, LengthUnit::Inch);
  EXPECT_EQ(infer_length_unit(30.0).unit, LengthUnit::Cmu);  // CMU units: 30 x 0.0564 m = 1.69 m
  EXPECT_TRUE(infer_length_unit(172.0).plausible);
  const UnitGuess odd = infer_length_unit(5.0);
  EXPECT_FALSE(odd.plausible);
}

TEST(Units, ScalesEveryLengthOnce) {
  Skeleton skeleton;
  skeleton.joints.resize(2);
  skeleton.joints[1].parent = 0;
  skeleton.joints[1].offset = {0, 50, 0};
  skeleton.joints[1].end_site = Eigen::Vector3f(0, 10, 0);
  Motion motion;
  motion.frame_rate = 1;
  motion.allocate(1, 2);
  motion.root_position(0) = Eigen::Vector3f(100, 90, 0);
  scale_to_metres(skeleton, motion, 0.01);
  EXPECT_FLOAT_EQ(skeleton.joints[1].offset.y(), 0.5f);
  EXPECT_FLOAT_EQ(skeleton.joints[1].end_site->y(), 0.1f);
  EXPECT_FLOAT_EQ(motion.root_position(0).x(), 1.0f);
  EXPECT_DOUBLE_EQ(skeleton.unit_scale, 0.01);
}

}  // namespace
}  // namespace mw
