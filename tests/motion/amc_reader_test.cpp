// AMC reading (motion/amc_reader.cpp, through read_asf_amc): CMU subject 86 and HDM05 motions, the Acclaim
// rotation convention checked by hand and by the pose of a standing human, and malformed AMC variants.
#include <gtest/gtest.h>

#include "motion/acclaim_test_support.h"

namespace mw::acclaim_test {
namespace {

TEST_F(AsfAmcCmu86, ReadsEveryFrameAt120Fps) {
  EXPECT_EQ(motion().frame_count, 4579);
  EXPECT_DOUBLE_EQ(motion().frame_rate, 120.0);  // CMU states no rate; 120 is its capture rate
  // 86.asf defines 30 bones (ids 1-30); with the root that is 31 joints.
  EXPECT_EQ(skeleton().joint_count(), 31);
  EXPECT_EQ(motion().joint_count, 31);
  EXPECT_EQ(motion().root_positions.size(), 4579u * 3);
  EXPECT_EQ(motion().local_rotations.size(), 4579u * 31 * 4);
  EXPECT_TRUE(motion().translated_joints.empty());
  EXPECT_EQ(skeleton().source_format, "asf");
  EXPECT_NEAR(skeleton().unit_scale, kCmuMetresPerUnit, 1e-12);
  EXPECT_EQ(parsed_->unit_source, "ASF units");
}

TEST_F(AsfAmcCmu86, FirstFrameStandsUpright) {
  const FramePose pose = pose_of(*parsed_, 0);
  const auto [low, high] = vertical_extent(*parsed_, pose);
  EXPECT_GE(high - low, 1.5);
  EXPECT_LE(high - low, 2.0);
  const double head_y = joint_position(pose.positions, joint("head")).y();
  for (int j = 0; j < skeleton().joint_count(); ++j) {
    if (j == joint("head")) continue;
    EXPECT_LT(joint_position(pose.positions, j).y(), head_y) << skeleton().joints[j].name;
  }
  for (const char* foot : {"lfoot", "rfoot", "ltoes", "rtoes"}) {
    EXPECT_LT(joint_position(pose.positions, joint(foot)).y() - low, 0.1) << foot;
  }
  const double hip_y = joint_position(pose.positions, 0).y() - low;
  EXPECT_GT(hip_y, 0.4 * (high - low));
  EXPECT_LT(hip_y, 0.65 * (high - low));
  // Hands hang below the shoulders; knees are between hips and ankles.
  EXPECT_LT(joint_position(pose.positions, joint("lhand")).y(), joint_position(pose.positions, joint("lhumerus")).y());
  EXPECT_LT(joint_position(pose.positions, joint("ltibia")).y(), joint_position(pose.positions, joint("lfemur")).y());
  EXPECT_GT(joint_position(pose.positions, joint("ltibia")).y(), joint_position(pose.positions, joint("lfoot")).y());
}

// Left bones lie on the body's left (+X of the root frame: the ASF rest pose faces +Z with Y up) and right bones on
// its right, all through the take; the toes point forward (+Z of the root frame) from the ankles.

TEST_F(AsfAmcCmu86, LeftAndRightStayOnTheirSides) {
  const std::vector<std::pair<const char*, const char*>> pairs = {
      {"lfemur", "rfemur"}, {"lhumerus", "rhumerus"}, {"ltibia", "rtibia"}, {"lradius", "rradius"}};
  for (int frame = 0; frame < motion().frame_count; frame += 229) {
    const FramePose pose = pose_of(*parsed_, frame);
    const Eigen::Quaterniond root = global_rotation(pose, 0);
    const Eigen::Vector3d left = root * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d forward = root * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d origin = joint_position(pose.positions, 0);
    for (const auto& [l, r] : pairs) {
      EXPECT_GT((joint_position(pose.positions, joint(l)) - origin).dot(left), 0.02) << l << " frame " << frame;
      EXPECT_LT((joint_position(pose.positions, joint(r)) - origin).dot(left), -0.02) << r << " frame " << frame;
    }
    for (const auto& [ankle, toes] : {std::pair{"lfoot", "ltoes"}, std::pair{"rfoot", "rtoes"}}) {
      const Eigen::Vector3d foot =
          joint_position(pose.positions, joint(toes)) - joint_position(pose.positions, joint(ankle));
      EXPECT_GT(foot.dot(forward), 0.0) << toes << " frame " << frame;
    }
  }
}

// Frame 1 of 86_01.amc through the left leg with Acclaim's per-bone frames, W = W_parent * C_parent^-1 * C * M and
// bone end = start + W * C^-1 * direction * length, written out from 86.asf: the reader folds this into
// local = C * M * C^-1 and must land on the same points.

TEST_F(AsfAmcCmu86, LeftLegMatchesAcclaimChainByHand) {
  struct Bone {
    const char* name;
    Eigen::Vector3d direction;
    double length;
    Eigen::Matrix3d axis;  // C
    Eigen::Matrix3d dof;   // M from frame 1
  };
  const Bone bones[] = {
      {"lhipjoint", {0.561145, -0.797705, 0.220866}, 2.46425, Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()},
      {"lfemur", {0.34202, -0.939693, 0}, 7.95556, xyz_rotation(0, 0, 20), xyz_rotation(-29.1974, 1.82053, -23.3363)},
      {"ltibia", {0.34202, -0.939693, 0}, 7.9832, xyz_rotation(0, 0, 20), xyz_rotation(40.0149, 0, 0)},
      {"lfoot",
       {0.0723927, -0.198897, 0.977343},
       2.23085,
       xyz_rotation(-90, 7.62852e-016, 20),
       xyz_rotation(-22.863, 0, 0.874378)},
      {"ltoes",
       {1.53826e-011, -4.21988e-011, 1},
       1.12127,
       xyz_rotation(-90, 7.62852e-016, 20),
       xyz_rotation(-5.96403, 0, 0)},
  };
  // root 17.3866 18.0959 0.17894 -88.1261 -87.8338 101.641: TX TY TZ then RX RY RZ about fixed axes.
  Eigen::Matrix3d parent_frame = xyz_rotation(-88.1261, -87.8338, 101.641);
  Eigen::Matrix3d parent_axis = Eigen::Matrix3d::Identity();
  Eigen::Vector3d start = Eigen::Vector3d(17.3866, 18.0959, 0.17894) * kCmuMetresPerUnit;

  const FramePose pose = pose_of(*parsed_, 0);
  for (const Bone& bone : bones) {
    const int j = joint(bone.name);
    EXPECT_LT((joint_position(pose.positions, j) - start).norm(), 1e-4) << bone.name << " start";
    const Eigen::Matrix3d frame = parent_frame * parent_axis.transpose() * bone.axis * bone.dof;
    start += frame * bone.axis.transpose() * bone.direction.normalized() * bone.length * kCmuMetresPerUnit;
    parent_frame = frame;
    parent_axis = bone.axis;
  }
  // The last bone's end is the toes' end site.
  const int toes = joint("ltoes");
  const Eigen::Vector3d toe_tip = joint_position(pose.positions, toes) +
                                  global_rotation(pose, toes) * skeleton().joints[toes].end_site->cast<double>();
  EXPECT_LT((toe_tip - start).norm(), 1e-4);
}

// One bone with a skewed axis (lhumerus: axis 180 -30 -90) against the same formula, from its parent's pose.

TEST_F(AsfAmcCmu86, UpperArmMatchesAcclaimFormulaByHand) {
  const FramePose pose = pose_of(*parsed_, 0);
  // The model's global rotation Q of a joint is the Acclaim bone frame W times C^-1, so W_parent * C_parent^-1 = Q.
  const Eigen::Matrix3d parent = global_rotation(pose, joint("lclavicle")).toRotationMatrix();
  const Eigen::Matrix3d axis = xyz_rotation(180, -30, -90);
  const Eigen::Matrix3d frame = parent * axis * xyz_rotation(-26.3015, 8.48882, 76.4191);  // lhumerus, frame 1
  const Eigen::Vector3d direction(1, -4.48941e-011, -2.05079e-027);
  const Eigen::Vector3d elbow = joint_position(pose.positions, joint("lhumerus")) +
                                frame * axis.transpose() * direction * 5.68236 * kCmuMetresPerUnit;
  EXPECT_LT((joint_position(pose.positions, joint("lradius")) - elbow).norm(), 1e-4);
}

TEST_F(AsfAmcHdm05, ReadsTheWalk) {
  auto result = read_asf_amc(*asf_text_, "HDM_bk.asf", *amc_text_, "HDM_bk_walk.amc");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->motion.frame_count, 542);  // as its `# Number of frames: 542` says
  EXPECT_DOUBLE_EQ(result->motion.frame_rate, 120.0);
  EXPECT_EQ(result->skeleton.joint_count(), 31);
  // Upright like the CMU take: head on top, toes at the bottom.
  const FramePose pose = pose_of(*result, 0);
  const auto [low, high] = vertical_extent(*result, pose);
  const int head = result->skeleton.find_joint("head");
  const int toes = result->skeleton.find_joint("ltoes");
  EXPECT_GT(joint_position(pose.positions, head).y() - low, 0.8 * (high - low));
  EXPECT_LT(joint_position(pose.positions, toes).y() - low, 0.1 * (high - low));
}

// HDM_bk.asf says `length 0.45` like CMU, but its bones are about 0.45 times CMU's (femur 3.55 units against
// 7.96): read as written, the actor is 0.79 m tall, and the reader says so instead of guessing.

TEST_F(AsfAmcHdm05, SamplingRateComesFromTheComment) {
  std::string amc = *amc_text_;
  const size_t at = amc.find("# Sampling rate: 120");
  ASSERT_NE(at, std::string::npos);
  amc.replace(at, 20, "# Sampling rate: 60");
  auto result = read_asf_amc(*asf_text_, "HDM_bk.asf", amc, "HDM_bk_walk.amc");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_DOUBLE_EQ(result->motion.frame_rate, 60.0);
  EXPECT_NEAR(result->motion.duration_s(), 542 / 60.0, 1e-9);
}

TEST_F(AsfAmcHdm05, MissingFramesAgainstTheStatedCountAreAnError) {
  std::vector<std::string> lines = split_lines(*amc_text_);
  const int last_frame = line_starting_with(lines, "542");
  lines.resize(last_frame - 1);  // drop the whole last frame, at a frame boundary
  auto result = read_asf_amc(*asf_text_, "HDM_bk.asf", join_lines(lines), "HDM_bk_walk.amc");
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().message, location("HDM_bk_walk.amc", last_frame - 1) +
                                        "the file ends after 541 frames; expected 542 as the comment on line 3 says");
}

TEST(AsfAmcSynthetic, DofOrderIsAppliedFirstListedFirst) {
  // a: rz 90 then rx 90 about fixed axes; a's direction +Y goes to -X under Rz and stays there under Rx
  // (rx first would give +Z).
  // b (axis 90 about Z) has dof rx = 0. Radians from the ASF's `angle rad`, as the AMC does not say.
  auto result = read_tiny("1\nroot 0 0 0 0 0 0\na 1.5707963267948966 1.5707963267948966 0 0 0\nb 0 0\n");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const FramePose pose = pose_of(*result, 0);
  const int b = result->skeleton.find_joint("b");
  const int c = result->skeleton.find_joint("c");
  EXPECT_TRUE(joint_position(pose.positions, b).isApprox(Eigen::Vector3d(-2, 0, 0), 1e-6))
      << joint_position(pose.positions, b).transpose();
  // b's +X bone, under a's Rx(90) * Rz(90), points to +Z (to +Y were rx applied first).
  EXPECT_TRUE(joint_position(pose.positions, c).isApprox(Eigen::Vector3d(-2, 0, 1), 1e-6))
      << joint_position(pose.positions, c).transpose();
  EXPECT_EQ(result->skeleton.joints[1].rotation_order, EulerOrder::ZXY);  // `dof rz rx ...`
  EXPECT_EQ(result->skeleton.joints[1].channels,
            (std::vector<Channel>{Channel::Zrotation, Channel::Xrotation, Channel::Xposition, Channel::Yposition,
                                  Channel::Zposition}));
}

TEST(AsfAmcSynthetic, DofRotatesAboutTheBoneAxis) {
  // b's axis is Rz(90), so its local x is world +Y: `rx 90` turns b's +X bone about world Y, to -Z.
  auto result = read_tiny(":RADIANS\n1\nroot 0 0 0 0 0 0\na 0 0 0 0 0\nb 1.5707963267948966 0\n");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const FramePose pose = pose_of(*result, 0);
  const int c = result->skeleton.find_joint("c");
  EXPECT_TRUE(joint_position(pose.positions, c).isApprox(Eigen::Vector3d(0, 2, -1), 1e-6))
      << joint_position(pose.positions, c).transpose();
}

TEST(AsfAmcSynthetic, TranslationsAndStretchBecomeJointTranslations) {
  // a: tx ty tz = 0.1 0.2 0.3 (its axis is the identity); b: l = 0.5 lengthens b, which moves c.
  auto result = read_tiny(":DEGREES\n1\nroot 1 2 3 0 0 0\na 0 0 0.1 0.2 0.3\nb 0 0.5\n");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Motion& motion = result->motion;
  const int a = result->skeleton.find_joint("a");
  const int c = result->skeleton.find_joint("c");
  ASSERT_EQ(motion.translated_joints, (std::vector<int>{a, c}));
  EXPECT_TRUE(motion.joint_translation(0, 0).isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));
  EXPECT_TRUE(motion.joint_translation(0, 1).isApprox(Eigen::Vector3f(1.5f, 0, 0)));
  const FramePose pose = pose_of(*result, 0);
  EXPECT_TRUE(joint_position(pose.positions, c).isApprox(Eigen::Vector3d(1.1 + 1.5, 2.2 + 2, 3.3), 1e-6))
      << joint_position(pose.positions, c).transpose();
}

TEST_F(AsfAmcMalformed, UnmodifiedPrefixReads) {
  auto result = read_asf_amc(join_lines(*asf_), "86.asf", join_lines(*amc_), "86_01.amc");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->motion.frame_count, 20);
}

TEST_F(AsfAmcMalformed, TruncatedFrame) {
  std::vector<std::string> amc = *amc_;
  amc.resize(amc.size() - 10);  // frame 20 loses its last 10 bones
  EXPECT_EQ(error_of(*asf_, amc), location("86_01.amc", static_cast<int>(amc.size())) +
                                      "frame 20 is cut off by the end of the file after 19 of 29 bones; expected "
                                      "'lfingers' (every frame lists the bones of the first)");
}

TEST_F(AsfAmcMalformed, TruncatedInsideALine) {
  std::string amc = join_lines(*amc_);
  amc.resize(amc.rfind("ltoes") + 5);  // the last line, "ltoes <value>", loses its value and line end
  EXPECT_EQ(error_of_text(join_lines(*asf_), amc), location("86_01.amc", static_cast<int>(amc_->size()), 6) +
                                                       "bone 'ltoes' has 0 values; expected 1 (dof rx)");
}

TEST_F(AsfAmcMalformed, NumberCorruptedToText) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "lfemur ", 3);
  const int column = replace_token(amc, line, 2, "abc");
  EXPECT_EQ(error_of(*asf_, amc),
            location("86_01.amc", line, column) + "expected a finite number for 'lfemur', got 'abc'");
}

TEST_F(AsfAmcMalformed, NotANumberOrInfinity) {
  for (const std::string bad : {"nan", "inf", "-inf", "1e999", "1.5x"}) {
    std::vector<std::string> amc = *amc_;
    const int line = line_starting_with(amc, "root ", 7);
    const int column = replace_token(amc, line, 4, bad);
    EXPECT_EQ(error_of(*asf_, amc),
              location("86_01.amc", line, column) + "expected a finite number for 'root', got '" + bad + "'");
  }
}

TEST_F(AsfAmcMalformed, DroppedValue) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "lhumerus ", 4);
  amc[line - 1] = amc[line - 1].substr(0, amc[line - 1].rfind(' '));
  EXPECT_EQ(error_of(*asf_, amc), location("86_01.amc", line, static_cast<int>(amc[line - 1].size()) + 1) +
                                      "bone 'lhumerus' has 2 values; expected 3 (dof rx ry rz)");
}

TEST_F(AsfAmcMalformed, ExtraValue) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "ltibia ", 2);
  const int column = static_cast<int>(amc[line - 1].size()) + 2;
  amc[line - 1] += " 1.0";
  EXPECT_EQ(error_of(*asf_, amc),
            location("86_01.amc", line, column) + "bone 'ltibia' has 2 values; expected 1 (dof rx)");
}

TEST_F(AsfAmcMalformed, UnknownBoneInAmc) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "head ", 5);
  replace_token(amc, line, 0, "skull");
  EXPECT_EQ(error_of(*asf_, amc),
            location("86_01.amc", line, 1) + "unknown bone 'skull'; expected root or a bone of the ASF");
}

TEST_F(AsfAmcMalformed, BoneMissingFromAFrame) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "rthumb ", 6);
  amc.erase(amc.begin() + (line - 1));
  const int next_frame = line_starting_with(amc, "7");
  EXPECT_EQ(error_of(*asf_, amc), location("86_01.amc", next_frame) +
                                      "frame 6 ends after 28 of 29 bones; expected 'rthumb' (every frame lists the "
                                      "bones of the first)");
}

TEST_F(AsfAmcMalformed, FrameNumbersOutOfSequence) {
  std::vector<std::string> amc = *amc_;
  const int line = line_starting_with(amc, "9");
  amc[line - 1] = "10";
  EXPECT_EQ(error_of(*asf_, amc), location("86_01.amc", line, 1) + "frame number 10; expected 9");
}

TEST_F(AsfAmcMalformed, NoFrames) {
  const std::vector<std::string> amc(amc_->begin(), amc_->begin() + 3);
  EXPECT_EQ(error_of(*asf_, amc),
            location("86_01.amc", 3) + "no frames; expected a frame number line followed by bone lines");
}

TEST_F(AsfAmcMalformed, UnknownAmcKeyword) {
  std::vector<std::string> amc = *amc_;
  amc[2] = ":GRADIANS";
  EXPECT_EQ(error_of(*asf_, amc), location("86_01.amc", 3, 1) +
                                      "unknown keyword ':GRADIANS'; expected :FULLY-SPECIFIED, :DEGREES or :RADIANS");
}

TEST_F(AsfAmcMalformed, EmptyFiles) {
  EXPECT_EQ(error_of_text("", join_lines(*amc_)), location("86.asf", 1, 1) + "empty file; expected an ASF skeleton");
  EXPECT_EQ(error_of_text(join_lines(*asf_), ""), location("86_01.amc", 1, 1) + "empty file; expected AMC motion");
}

TEST_F(AsfAmcMalformed, BinaryFiles) {
  std::string amc = join_lines(*amc_);
  amc[amc.find("lowerneck") + 3] = '\0';  // line 9: "lowerneck ..." of frame 1
  EXPECT_EQ(error_of_text(join_lines(*asf_), amc),
            location("86_01.amc", 9, 4) + "binary data (a NUL byte); expected AMC motion as text");
  std::string asf = join_lines(*asf_);
  asf[2] = '\0';
  EXPECT_EQ(error_of_text(asf, join_lines(*amc_)),
            location("86.asf", 1, 3) + "binary data (a NUL byte); expected an ASF skeleton as text");
}

}  // namespace
}  // namespace mw::acclaim_test
