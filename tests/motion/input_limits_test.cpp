// The limits every motion reader applies (issue 16): claimed frame counts bounded by the bytes that follow,
// frame rates in 1-10,000 fps, skeleton depth and joint count, and frame numbers near the end of an int.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "common/test_data.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/skeleton.h"

namespace mw {
namespace {

// A one-joint BVH with the given MOTION header and frame lines.
std::string one_joint_bvh(const std::string& frames, const std::string& frame_time, const std::string& lines) {
  return "HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
         "Yrotation\n  End Site\n  {\n    OFFSET 0 170 0\n  }\n}\nMOTION\nFrames: " +
         frames + "\nFrame Time: " + frame_time + "\n" + lines;
}

// A BVH whose joints form one chain `depth` joints long under the root.
std::string chain_bvh(int depth) {
  std::string text =
      "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n";
  for (int d = 1; d <= depth; ++d)
    text += "JOINT j" + std::to_string(d) +
            "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation "
            "Xrotation Yrotation\n";
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int d = 0; d <= depth; ++d) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int c = 0; c < 6 + 3 * depth; ++c) text += "0 ";
  return text + "\n";
}

bool one_line(const std::string& message) { return message.find('\n') == std::string::npos; }

TEST(BvhLimits, ClaimedFramesAreBoundedByTheBytesLeft) {
  // 100 real frames of 6 channels claim 10 million: refused before the 10 million frames are allocated.
  std::string lines;
  for (int f = 0; f < 100; ++f) lines += "0 90 0 0 0 0\n";
  const auto start = std::chrono::steady_clock::now();
  auto parsed = read_bvh(one_joint_bvh("10000000", "0.008333", lines), "claims.bvh");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("'Frames: 10000000' cannot fit in the"), std::string::npos)
      << parsed.error().message;
  EXPECT_TRUE(one_line(parsed.error().message));
  // Not a speed assertion: a refusal that allocated 10 million frames would take seconds under the sanitizer.
  EXPECT_LT(seconds, 60.0);
  // The same file with its true count reads.
  EXPECT_TRUE(read_bvh(one_joint_bvh("100", "0.008333", lines), "true.bvh").ok());
}

TEST(BvhLimits, FrameRatesOutside1To10000FpsAreRefused) {
  const std::string line = "0 90 0 0 0 0\n";
  for (const char* frame_time : {"1e-300", "0.00001", "3600000", "2"}) {
    auto parsed = read_bvh(one_joint_bvh("1", frame_time, line), "rate.bvh");
    ASSERT_FALSE(parsed.ok()) << frame_time;
    EXPECT_NE(parsed.error().message.find("is outside 1-10000 fps"), std::string::npos) << parsed.error().message;
    EXPECT_EQ(parsed.error().message.rfind("rate.bvh:", 0), 0u) << parsed.error().message;
  }
  for (const char* frame_time : {"1", "0.0001", "0.033333"}) {
    EXPECT_TRUE(read_bvh(one_joint_bvh("1", frame_time, line), "rate.bvh").ok()) << frame_time;
  }
}

TEST(BvhLimits, DepthOverTheLimitIsRefusedAndTheLimitItselfReads) {
  auto deep = read_bvh(chain_bvh(kMaxSkeletonDepth + 1), "deep.bvh");
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().message.find("nested deeper than 256"), std::string::npos) << deep.error().message;
  auto limit = read_bvh(chain_bvh(kMaxSkeletonDepth), "limit.bvh");
  ASSERT_TRUE(limit.ok()) << limit.error().message;
  EXPECT_FALSE(skeleton_limits_problem(limit->skeleton).has_value());
  // What the reader accepts, the writer writes and the reader reads back.
  auto again = read_bvh(write_bvh(limit->skeleton, limit->motion), "again.bvh");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->skeleton.joint_count(), kMaxSkeletonDepth + 1);
}

TEST(BvhLimits, JointCountOverTheLimitIsRefused) {
  // A flat skeleton: every joint a child of the root.
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  for (int j = 0; j < kMaxJointCount; ++j) {
    text +=
        "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n";
  }
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int c = 0; c < 3 + kMaxJointCount; ++c) text += "0 ";
  auto parsed = read_bvh(text + "\n", "wide.bvh");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("more than 1024 joints"), std::string::npos) << parsed.error().message;
}

TEST(SkeletonLimits, NamesTheJointThatIsTooDeep) {
  Skeleton skeleton;
  for (int j = 0; j <= kMaxSkeletonDepth + 1; ++j) {
    Joint joint;
    joint.name = "j" + std::to_string(j);
    joint.parent = j - 1;
    skeleton.joints.push_back(joint);
  }
  const auto problem = skeleton_limits_problem(skeleton);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("'j257'"), std::string::npos) << *problem;
  skeleton.joints.pop_back();
  EXPECT_FALSE(skeleton_limits_problem(skeleton).has_value());
}

// ---- ASF/AMC -----------------------------------------------------------------------------------------------

// An ASF whose bones form one chain of `bones` under the root.
std::string chain_asf(int bones) {
  std::string text =
      ":version 1.10\n:name chain\n:units\n  mass 1.0\n  length 1.0\n  angle deg\n:root\n  order TX TY TZ "
      "RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (int b = 1; b <= bones; ++b) {
    text += "  begin\n    id " + std::to_string(b) + "\n    name b" + std::to_string(b) +
            "\n    direction 0 1 0\n    length 0.01\n    axis 0 0 0 XYZ\n  end\n";
  }
  text += ":hierarchy\n  begin\n    root b1\n";
  for (int b = 1; b < bones; ++b) text += "    b" + std::to_string(b) + " b" + std::to_string(b + 1) + "\n";
  return text + "  end\n";
}

TEST(AsfAmcLimits, ADeepBoneChainIsRefusedWithTheReason) {
  auto parsed = read_asf_amc(chain_asf(10000), "chain.asf", "1\nroot 0 0 0 0 0 0\n", "chain.amc");
  ASSERT_FALSE(parsed.ok());
  const std::string& message = parsed.error().message;
  // Refused at the bone past the limit, before the hierarchy is read.
  EXPECT_EQ(message.rfind("chain.asf:", 0), 0u) << message;
  EXPECT_NE(message.find("more than 1023 bones; at most 1024 joints"), std::string::npos) << message;
  auto deep = read_asf_amc(chain_asf(300), "chain.asf", "1\nroot 0 0 0 0 0 0\n", "chain.amc");
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().message.find("nested deeper than 256"), std::string::npos) << deep.error().message;
  EXPECT_TRUE(read_asf_amc(chain_asf(200), "chain.asf", "1\nroot 0 0 0 0 0 0\n", "chain.amc").ok());
}

TEST(AsfAmcLimits, SamplingRateOutsideTheRangeIsRefused) {
  for (const char* rate : {"1e300", "2.8e-7", "0.5", "20000"}) {
    auto parsed = read_asf_amc(chain_asf(1), "one.asf",
                               std::string("# Sampling rate: ") + rate + "\n1\nroot 0 0 0 0 0 0\n", "one.amc");
    ASSERT_FALSE(parsed.ok()) << rate;
    EXPECT_NE(parsed.error().message.find("one.amc:1:"), std::string::npos) << parsed.error().message;
    EXPECT_NE(parsed.error().message.find("is outside 1-10000 fps"), std::string::npos) << parsed.error().message;
  }
  auto ok = read_asf_amc(chain_asf(1), "one.asf", "# Sampling rate: 240\n1\nroot 0 0 0 0 0 0\n", "one.amc");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->motion.frame_rate, 240.0);
}

TEST(AsfAmcLimits, FrameNumbersAtTheEndOfAnIntAreAnErrorNotAnOverflow) {
  // 2147483647 is the last frame number an int holds; the next line can only be wrong, and says so.
  auto parsed =
      read_asf_amc(chain_asf(1), "one.asf", "2147483647\nroot 0 0 0 0 0 0\n2147483648\nroot 0 0 0 0 0 0\n", "one.amc");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("one.amc:3:"), std::string::npos) << parsed.error().message;
  auto wrapped =
      read_asf_amc(chain_asf(1), "one.asf", "2147483647\nroot 0 0 0 0 0 0\n1\nroot 0 0 0 0 0 0\n", "one.amc");
  ASSERT_FALSE(wrapped.ok());
  // Before the fix the check computed 2147483647 + 1 in int (undefined; the sanitizer reports it).
  EXPECT_NE(wrapped.error().message.find("frame number 1; expected 2147483648"), std::string::npos)
      << wrapped.error().message;
}

// The hardening issue: values finite as doubles but not as floats (a rotation of 1e300, a position of 1e39) were
// stored as inf or NaN in the float motion. Each reader refuses them where they are, on one line.
std::string replace_first(std::string text, const std::string& what, const std::string& with) {
  const size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return at == std::string::npos ? text : text.replace(at, what.size(), with);
}

TEST(FloatRange, BvhRefusesValuesNoFloatHolds) {
  const std::string bvh = testing::read_data_file("bvh/cmu05/005_02.bvh");
  // The first frame line (line 669): 0.692115 -2.003822 1.204242 -3.637916 25.714600 ...
  const std::string first_frame = "\n0.692115 -2.003822 1.204242 -3.637916 ";
  auto rotation = read_bvh(replace_first(bvh, first_frame, "\n0.692115 -2.003822 1.204242 1e300 "), "005_02.bvh");
  ASSERT_FALSE(rotation.ok());
  EXPECT_EQ(rotation.error().message,
            "005_02.bvh:669:29: channel 4 of frame 0: 1e+300 is outside the range of a 32-bit float (+-3.4e+38)");
  auto position = read_bvh(replace_first(bvh, first_frame, "\n1e39 -2.003822 1.204242 -3.637916 "), "005_02.bvh");
  ASSERT_FALSE(position.ok());
  EXPECT_EQ(position.error().message,
            "005_02.bvh:669:1: channel 1 of frame 0: 1e+39 is outside the range of a 32-bit float (+-3.4e+38)");
  auto offset = read_bvh(replace_first(bvh, "OFFSET 0.000000 105.214226 0.000021", "OFFSET 0.000000 -4e38 0.000021"),
                         "005_02.bvh");
  ASSERT_FALSE(offset.ok());
  EXPECT_NE(offset.error().message.find("OFFSET: -4e+38 is outside the range of a 32-bit float"), std::string::npos)
      << offset.error().message;
  EXPECT_TRUE(one_line(offset.error().message));
  // The largest float itself is a value like any other.
  EXPECT_TRUE(read_bvh(replace_first(bvh, first_frame, "\n0.692115 -2.003822 1.204242 3.4e38 "), "005_02.bvh").ok());
}

TEST(FloatRange, AsfAmcRefusesValuesNoFloatHolds) {
  const std::string asf = testing::read_data_file("amc/cmu86/86.asf");
  const std::string amc = testing::read_data_file("amc/cmu86/86_01.amc");
  const std::string root = "root 17.3866 18.0959 0.17894 -88.1261 -87.8338 101.641";
  auto position = read_asf_amc(
      asf, "86.asf", replace_first(amc, root, "root 1e39 18.0959 0.17894 -88.1261 -87.8338 101.641"), "86_01.amc");
  ASSERT_FALSE(position.ok());
  EXPECT_EQ(position.error().message,
            "86_01.amc:5:6: 'root': 1e+39 is outside the range of a 32-bit float (+-3.4e+38)");
  auto rotation = read_asf_amc(
      asf, "86.asf", replace_first(amc, root, "root 17.3866 18.0959 0.17894 1e300 -87.8338 101.641"), "86_01.amc");
  ASSERT_FALSE(rotation.ok());
  EXPECT_EQ(rotation.error().message,
            "86_01.amc:5:30: 'root': 1e+300 is outside the range of a 32-bit float (+-3.4e+38)");
  const std::string length = "length 2.46425";
  ASSERT_NE(asf.find(length), std::string::npos);
  auto bone = read_asf_amc(replace_first(asf, length, "length 2e300"), "86.asf", amc, "86_01.amc");
  ASSERT_FALSE(bone.ok());
  EXPECT_NE(bone.error().message.find("'length': 2e+300 is outside the range of a 32-bit float"), std::string::npos)
      << bone.error().message;
  EXPECT_TRUE(one_line(bone.error().message));
}

}  // namespace
}  // namespace mw
