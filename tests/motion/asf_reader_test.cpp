// ASF reading (motion/asf_reader.cpp, through read_asf_amc): the skeleton, its channels and units, and
// malformed ASF variants of the real files.
#include <gtest/gtest.h>

#include "motion/acclaim_test_support.h"

namespace mw::acclaim_test {
namespace {

TEST_F(AsfAmcCmu86, JointsFollowTheHierarchyParentsFirst) {
  ASSERT_EQ(skeleton().joints[0].name, "root");
  EXPECT_EQ(skeleton().joints[0].parent, -1);
  for (int j = 1; j < skeleton().joint_count(); ++j) {
    EXPECT_GE(skeleton().joints[j].parent, 0) << skeleton().joints[j].name;
    EXPECT_LT(skeleton().joints[j].parent, j) << skeleton().joints[j].name;
  }
  EXPECT_EQ(skeleton().joints[joint("ltibia")].parent, joint("lfemur"));
  EXPECT_EQ(skeleton().joints[joint("lowerback")].parent, 0);
  EXPECT_EQ(skeleton().joints[joint("lthumb")].parent, joint("lwrist"));
  // The joint sits at its bone's start, the parent bone's end: ltibia's offset is lfemur's direction x length.
  const Eigen::Vector3f femur = Eigen::Vector3f(0.34202f, -0.939693f, 0.0f).normalized() * 7.95556f;
  EXPECT_TRUE(skeleton().joints[joint("ltibia")].offset.isApprox(femur * float(kCmuMetresPerUnit), 1e-5f));
  EXPECT_TRUE(skeleton().joints[joint("lhipjoint")].offset.isZero());  // the root's children start at the root
  // Leaf bones end in an end site (their own direction x length); inner bones do not.
  ASSERT_TRUE(skeleton().joints[joint("head")].end_site.has_value());
  EXPECT_FALSE(skeleton().joints[joint("thorax")].end_site.has_value());
  for (const char* leaf : {"ltoes", "rtoes", "lfingers", "rthumb"}) {
    EXPECT_TRUE(skeleton().joints[joint(leaf)].end_site.has_value()) << leaf;
  }
}

TEST_F(AsfAmcCmu86, ChannelsFollowTheDofLines) {
  const Joint& root = skeleton().joints[0];
  EXPECT_EQ(root.channels, (std::vector<Channel>{Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                                 Channel::Xrotation, Channel::Yrotation, Channel::Zrotation}));
  EXPECT_EQ(root.rotation_order, EulerOrder::XYZ);
  const Joint& femur = skeleton().joints[joint("lfemur")];
  EXPECT_EQ(femur.channels, (std::vector<Channel>{Channel::Xrotation, Channel::Yrotation, Channel::Zrotation}));
  EXPECT_EQ(femur.rotation_order, EulerOrder::XYZ);
  EXPECT_EQ(skeleton().joints[joint("ltibia")].channels, std::vector<Channel>{Channel::Xrotation});
  // `dof rx rz`: the listed axes first, then the missing one.
  EXPECT_EQ(skeleton().joints[joint("lfoot")].channels, (std::vector<Channel>{Channel::Xrotation, Channel::Zrotation}));
  EXPECT_EQ(skeleton().joints[joint("lfoot")].rotation_order, EulerOrder::XZY);
  EXPECT_EQ(skeleton().joints[joint("lclavicle")].rotation_order, EulerOrder::YZX);  // `dof ry rz`
  EXPECT_TRUE(skeleton().joints[joint("lhipjoint")].channels.empty());               // no dof line
}

TEST_F(AsfAmcCmu86, RestHeightIsAStandingHuman) {
  const double height_m = skeleton().rest_height();
  EXPECT_GE(height_m, kMinHumanHeightM);
  EXPECT_LE(height_m, kMaxHumanHeightM);
  EXPECT_NEAR(height_m, 1.59, 0.01);  // 28.16 units of 1/0.45 inch
}

// The first frame stands: the right height, head on top, feet at the bottom, hips at half height.

TEST_F(AsfAmcCmu86, GivenUnitOverridesTheAsfUnits) {
  // Only the first frames: the unit does not depend on the motion.
  const std::vector<std::string> lines = split_lines(*amc_text_);
  const std::string head = join_lines(std::vector<std::string>(lines.begin(), lines.begin() + 3 + 30 * 5));
  ReadOptions options;
  options.unit = LengthUnit::Centimetre;
  auto result = read_asf_amc(*asf_text_, "86.asf", head, "86_01.amc", options);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->motion.frame_count, 5);
  EXPECT_DOUBLE_EQ(result->skeleton.unit_scale, 0.01);
  EXPECT_EQ(result->unit_source.rfind("given", 0), 0u);
  EXPECT_FALSE(result->unit_in_doubt);  // given: the caller chose it
  EXPECT_NEAR(result->skeleton.rest_height(), skeleton().rest_height() * 0.01 / kCmuMetresPerUnit, 1e-4);
  EXPECT_NEAR(result->motion.root_position(0).y(), 18.0959 * 0.01, 1e-6);
}

TEST_F(AsfAmcHdm05, ImplausibleHeightIsReported) {
  auto result = read_asf_amc(*asf_text_, "HDM_bk.asf", *amc_text_, "HDM_bk_walk.amc");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_NEAR(result->skeleton.rest_height(), 0.79, 0.01);
  EXPECT_NE(result->unit_source.find("outside"), std::string::npos) << result->unit_source;
  EXPECT_TRUE(result->unit_in_doubt);
  EXPECT_EQ(result->unit_source.find("--"), std::string::npos) << result->unit_source;  // no command-line flag
}

TEST(AsfAmcSynthetic, LengthFactorGivesMetresPerUnit) {
  // `length 2.54`: file units are inches x 2.54, i.e. centimetres.
  std::string asf = kTinyAsf;
  asf.replace(asf.find("length 1.0"), 10, "length 2.54");
  auto result = read_asf_amc(asf, "tiny.asf", "1\nroot 100 0 0 0 0 0\na 0 0 0 0 0\nb 0 0\n", "tiny.amc");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_NEAR(result->skeleton.unit_scale, 0.01, 1e-12);
  EXPECT_NEAR(result->motion.root_position(0).x(), 1.0, 1e-6);
  EXPECT_NEAR(result->skeleton.joints[result->skeleton.find_joint("b")].offset.y(), 0.02, 1e-7);
}

TEST_F(AsfAmcMalformed, UnknownBoneInHierarchy) {
  std::vector<std::string> asf = *asf_;
  const int line = line_starting_with(asf, "    lfemur ltibia");
  replace_token(asf, line, 1, "lshin");
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", line, 12) + "unknown bone 'lshin' in :hierarchy; expected a bone of :bonedata");
}

TEST_F(AsfAmcMalformed, MissingBonedata) {
  std::vector<std::string> asf = *asf_;
  const int first = line_starting_with(asf, ":bonedata");
  const int last = line_starting_with(asf, ":hierarchy");
  asf.erase(asf.begin() + (first - 1), asf.begin() + (last - 1));
  const std::string message = error_of(asf, *amc_);
  EXPECT_EQ(message,
            location("86.asf", first, 1) + ":hierarchy before :bonedata; expected the bones to be defined first");
  // Without a hierarchy either, the end of the file is where :bonedata was expected.
  asf.resize(first - 1);
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", first - 1) + "no :bonedata section before the end of the file; expected one");
}

TEST_F(AsfAmcMalformed, UnknownSectionAndKeyword) {
  std::vector<std::string> asf = *asf_;
  const int units = line_starting_with(asf, ":units");
  asf[units - 1] = ":unitz";
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", units, 1) +
                "unknown section ':unitz'; expected :version, :name, :units, :documentation, :root, :bonedata or "
                ":hierarchy");
  asf = *asf_;
  const int dof = line_starting_with(asf, "    dof rx ry rz");
  replace_token(asf, dof, 0, "dofs");
  EXPECT_EQ(error_of(asf, *amc_), location("86.asf", dof, 5) +
                                      "unknown keyword 'dofs' in a bone; expected id, name, direction, length, axis, "
                                      "dof, limits, bodymass, cofmass or end");
}

TEST_F(AsfAmcMalformed, AsfNumberCorrupted) {
  std::vector<std::string> asf = *asf_;
  const int line = line_starting_with(asf, "     length 7.95556");
  const int column = replace_token(asf, line, 1, "nan");
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", line, column) + "expected a finite number for 'length', got 'nan'");
  asf = *asf_;
  const int direction = line_starting_with(asf, "     direction 0.34202");
  replace_token(asf, direction, 3, "");
  const int end_column = static_cast<int>(asf[direction - 1].size()) + 1;
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", direction, end_column) + "expected 3 numbers after 'direction', found 2");
}

TEST_F(AsfAmcMalformed, BoneOutsideTheHierarchy) {
  std::vector<std::string> asf = *asf_;
  const int line = line_starting_with(asf, "    rwrist rhand rthumb");
  asf[line - 1] = "    rwrist rhand";
  const int thumb_begin = line_starting_with(asf, "     name rthumb") - 2;
  EXPECT_EQ(error_of(asf, *amc_),
            location("86.asf", thumb_begin) + "bone 'rthumb' is not in the :hierarchy; expected it under root");
}

}  // namespace
}  // namespace mw::acclaim_test
