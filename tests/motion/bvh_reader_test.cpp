#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "common/test_data.h"
#include "motion/bvh.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::read_data_file;

struct HeaderFacts {
  int frames = 0;
  double frame_time = 0;
  int joints = 0;
};

// What the file's own header says, read with a regular expression rather than the reader under test.
HeaderFacts header_facts(const std::string& text) {
  HeaderFacts facts;
  std::smatch match;
  if (std::regex_search(text, match, std::regex(R"(Frames:\s*(\d+))"))) facts.frames = std::stoi(match[1]);
  if (std::regex_search(text, match, std::regex(R"(Frame Time:\s*([0-9.eE+-]+))")))
    facts.frame_time = std::stod(match[1]);
  const std::string header = text.substr(0, text.find("MOTION"));
  const std::regex joint(R"((^|\n)\s*(ROOT|JOINT)\s)");
  facts.joints = static_cast<int>(std::distance(std::sregex_iterator(header.begin(), header.end(), joint), {}));
  return facts;
}

class BvhDataFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BvhDataFile, ReadsWithTheCountsItsHeaderStates) {
  const std::string text = read_data_file(GetParam());
  auto parsed = read_bvh(text, GetParam());
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  const HeaderFacts facts = header_facts(text);
  EXPECT_EQ(parsed->motion.frame_count, facts.frames);
  EXPECT_EQ(parsed->skeleton.joint_count(), facts.joints);
  EXPECT_EQ(parsed->motion.joint_count, facts.joints);
  EXPECT_NEAR(1.0 / parsed->motion.frame_rate, facts.frame_time, 1e-6);
  // Metres now: a standing human's height.
  std::vector<float> positions(parsed->skeleton.joint_count() * 3);
  std::vector<float> rotations(parsed->skeleton.joint_count() * 4);
  frame_global_pose(parsed->skeleton, parsed->motion, parsed->motion.frame_count / 2, positions.data(),
                    rotations.data());
  float lo = 1e9f, hi = -1e9f;
  for (int j = 0; j < parsed->skeleton.joint_count(); ++j) {
    lo = std::min(lo, positions[3 * j + 1]);
    hi = std::max(hi, positions[3 * j + 1]);
  }
  EXPECT_GT(hi - lo, 1.0f);
  EXPECT_LT(hi - lo, 2.3f);
  EXPECT_FALSE(parsed->unit_source.empty());
}

INSTANTIATE_TEST_SUITE_P(Data, BvhDataFile,
                         ::testing::Values("bvh/cmu05/005_02.bvh", "bvh/cmu05/005_06.bvh", "bvh/cmu05/005_11.bvh",
                                           "bvh/cmu131/131_03.bvh", "bvh/wspr/walk.bvh"),
                         [](const auto& param_info) {
                           std::string name = std::filesystem::path(param_info.param).stem().string();
                           return "f" + name;
                         });

// CMU's listing (descriptions.csv) gives each take's frame count at 60 fps. The shared data notes say frame 0 is a
// prepended T-pose, but these files hold no such frame: their counts equal CMU's and frame 0 is an upright stance
// with the arms down, which is what is checked here.
TEST(BvhReader, Cmu05TakesAre60FpsWithCmusFrameCountsAndStandUpright) {
  const std::string listing = read_data_file("bvh/cmu05/descriptions.csv");
  for (const std::string take : {"02", "06", "11"}) {
    const std::string file = "bvh/cmu05/005_" + take + ".bvh";
    auto parsed = read_skeleton_motion(data_path(file));
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    EXPECT_DOUBLE_EQ(parsed->motion.frame_rate, 60.0) << file;
    EXPECT_DOUBLE_EQ(parsed->skeleton.unit_scale, 0.01) << file;
    std::smatch match;
    const std::regex row("\\n5," + std::to_string(std::stoi(take)) + ",\"[^\"]*\",120,(\\d+),");
    ASSERT_TRUE(std::regex_search(listing, match, row)) << take;
    EXPECT_EQ(parsed->motion.frame_count, std::stoi(match[1])) << file;

    const Skeleton& skeleton = parsed->skeleton;
    const int head = skeleton.find_joint("CC_Base_Head");
    const int left_foot = skeleton.find_joint("CC_Base_L_Foot");
    const int right_foot = skeleton.find_joint("CC_Base_R_Foot");
    const int left_hand = skeleton.find_joint("CC_Base_L_Hand");
    ASSERT_GE(head, 0);
    ASSERT_GE(left_foot, 0);
    ASSERT_GE(right_foot, 0);
    ASSERT_GE(left_hand, 0);
    std::vector<float> p(skeleton.joint_count() * 3), r(skeleton.joint_count() * 4);
    frame_global_pose(skeleton, parsed->motion, 0, p.data(), r.data());
    EXPECT_GT(p[3 * head + 1], 1.4f) << file;
    EXPECT_LT(p[3 * left_foot + 1], 0.3f) << file;
    EXPECT_LT(p[3 * right_foot + 1], 0.3f) << file;
    // Hands between the floor and two arm lengths up (006 starts with the arms raised).
    EXPECT_GT(p[3 * left_hand + 1], 0.5f) << file;
    // The feet are apart sideways, not stacked.
    EXPECT_GT((Eigen::Vector3f(&p[3 * left_foot]) - Eigen::Vector3f(&p[3 * right_foot])).norm(), 0.1f) << file;
  }
}

// A standing height a little under 1.4 m (131_03's is 1.373 m) is no evidence of a wrong unit: no doubt,
// as for every take of data/; a unit that is wrong by a factor of 10 is.
TEST(BvhReader, OnlyEvidenceOfAWrongUnitIsDoubted) {
  for (const char* file : {"bvh/cmu131/131_03.bvh", "bvh/cmu05/005_02.bvh", "bvh/wspr/walk.bvh"}) {
    auto parsed = read_skeleton_motion(data_path(file));
    ASSERT_TRUE(parsed.ok()) << file;
    EXPECT_FALSE(parsed->unit_in_doubt) << file << ": " << parsed->unit_source;
  }
  EXPECT_FALSE(height_doubts_unit(1.2));
  EXPECT_TRUE(height_doubts_unit(0.79));  // HDM_bk.asf's stated length
  EXPECT_TRUE(height_doubts_unit(4.3));   // 1.7 m read in inches as centimetres' 2.54 times
  EXPECT_TRUE(height_doubts_unit(0.17));  // millimetres read as centimetres
}

TEST(BvhReader, CmuUnitsAreInferredForTheWalk) {
  auto parsed = read_skeleton_motion(data_path("bvh/wspr/walk.bvh"));
  ASSERT_TRUE(parsed.ok());
  EXPECT_NEAR(parsed->skeleton.unit_scale, 0.0254 / 0.45, 1e-9);
  EXPECT_DOUBLE_EQ(parsed->motion.frame_rate, 120.0);
  EXPECT_FALSE(parsed->unit_in_doubt);
  auto forced = read_skeleton_motion(data_path("bvh/wspr/walk.bvh"), ReadOptions{LengthUnit::Inch});
  ASSERT_TRUE(forced.ok());
  EXPECT_DOUBLE_EQ(forced->skeleton.unit_scale, 0.0254);
  EXPECT_NEAR(forced->motion.root_position(0).y() / parsed->motion.root_position(0).y(), 0.45, 1e-5);
}

// A small skeleton exercising the dialects: every rotation order, a 6-channel non-root joint, End Sites, names
// with colons, spaces and digits, tabs, CRLF, a frame time in exponent form and trailing blank lines.
std::string dialect_bvh(const std::string& line_end) {
  const char* orders[] = {"Xrotation Yrotation Zrotation", "Xrotation Zrotation Yrotation",
                          "Yrotation Xrotation Zrotation", "Yrotation Zrotation Xrotation",
                          "Zrotation Xrotation Yrotation", "Zrotation Yrotation Xrotation"};
  std::string s = "HIERARCHY" + line_end + "ROOT mixamorig:Hips" + line_end + "{" + line_end + "\tOFFSET 0 0 0" +
                  line_end + "\tCHANNELS 6 Xposition Yposition Zposition " + orders[5] + line_end;
  std::string close;
  for (int j = 0; j < 6; ++j) {
    const std::string name = j == 2 ? "Left Arm 2" : "joint" + std::to_string(j) + ":x";
    s += std::string(j + 1, '\t') + "JOINT " + name + line_end + std::string(j + 1, '\t') + "{" + line_end;
    s += std::string(j + 2, '\t') + "OFFSET 0  10\t0" + line_end;
    s += std::string(j + 2, '\t') + (j == 3 ? "CHANNELS 6 Xposition Yposition Zposition " : "CHANNELS 3 ") + orders[j] +
         line_end;
    close = std::string(j + 1, '\t') + "}" + line_end + close;
  }
  s += std::string(7, '\t') + "End Site" + line_end + std::string(7, '\t') + "{" + line_end + std::string(8, '\t') +
       "OFFSET 0 10 0" + line_end + std::string(7, '\t') + "}" + line_end + close + "}" + line_end;
  s += "MOTION" + line_end + "Frames: 2" + line_end + "Frame Time: 3.3333333e-02" + line_end;
  for (int f = 0; f < 2; ++f) {
    s += "0 90 0 0 0 0";
    for (int j = 0; j < 6; ++j) {
      if (j == 3) s += " 1 10 0";
      s += f == 0 ? " 0 0 0" : " 10 20 30";
    }
    s += line_end;
  }
  return s + line_end + line_end;
}

TEST(BvhReader, AcceptsTheDialects) {
  for (const std::string line_end : {"\n", "\r\n"}) {
    auto parsed = read_bvh(dialect_bvh(line_end), "dialect.bvh", ReadOptions{LengthUnit::Centimetre});
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    const Skeleton& skeleton = parsed->skeleton;
    ASSERT_EQ(skeleton.joint_count(), 7);
    EXPECT_EQ(skeleton.joints[0].name, "mixamorig:Hips");
    EXPECT_EQ(skeleton.joints[3].name, "Left Arm 2");
    EXPECT_EQ(skeleton.joints[1].rotation_order, EulerOrder::XYZ);
    EXPECT_EQ(skeleton.joints[2].rotation_order, EulerOrder::XZY);
    EXPECT_EQ(skeleton.joints[3].rotation_order, EulerOrder::YXZ);
    EXPECT_EQ(skeleton.joints[4].rotation_order, EulerOrder::YZX);
    EXPECT_EQ(skeleton.joints[5].rotation_order, EulerOrder::ZXY);
    EXPECT_EQ(skeleton.joints[6].rotation_order, EulerOrder::ZYX);
    ASSERT_TRUE(skeleton.joints[6].end_site.has_value());
    EXPECT_FLOAT_EQ(skeleton.joints[6].end_site->y(), 0.1f);
    EXPECT_NEAR(parsed->motion.frame_rate, 30.0, 1e-6);
    ASSERT_EQ(parsed->motion.translated_joints, std::vector<int>{4});
    EXPECT_FLOAT_EQ(parsed->motion.joint_translation(0, 0).x(), 0.01f);
    EXPECT_FLOAT_EQ(parsed->motion.root_position(0).y(), 0.9f);
    // Frame 1 rotates joint 1 by XYZ (10, 20, 30) degrees.
    const Eigen::Quaterniond expected =
        euler_to_quaternion(EulerOrder::XYZ, Eigen::Vector3d(10, 20, 30) * (M_PI / 180.0));
    EXPECT_NEAR(std::abs(parsed->motion.local_rotation(1, 1).cast<double>().dot(expected)), 1.0, 1e-6);
  }
}

TEST(BvhReader, RootPositionsRelativeToTheOffsetAreMadeAbsolute) {
  // The iClone export of CMU's data: OFFSET holds the hip height, channels small displacements from it.
  auto parsed = read_skeleton_motion(data_path("bvh/cmu05/005_02.bvh"));
  ASSERT_TRUE(parsed.ok());
  EXPECT_GT(parsed->motion.root_position(0).y(), 0.9f);
  EXPECT_LT(parsed->motion.root_position(0).y(), 1.2f);
  // An absolute file keeps its channel values.
  auto walk = read_skeleton_motion(data_path("bvh/wspr/walk.bvh"));
  ASSERT_TRUE(walk.ok());
  EXPECT_NEAR(walk->motion.root_position(0).y(), 16.7048f * 0.0254f / 0.45f, 1e-5f);
}

}  // namespace
}  // namespace mw

namespace mw {
namespace {

// The reader's fast path for plain decimals must give what strtod gives, for every form a file may hold.
TEST(BvhReader, NumbersReadAsStrtodReadsThem) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> digits(1, 18);
  std::uniform_int_distribution<int> digit(0, 9);
  std::vector<std::string> numbers = {"0",
                                      "-0",
                                      "+1.5",
                                      "12.",
                                      ".25",
                                      "-.5",
                                      "1e2",
                                      "-3.5E-1",
                                      "123456789012345",
                                      "1234567890123456789",
                                      "0.000000000000000000001"};
  while (numbers.size() < 3000) {
    std::string n = random() % 2 ? "-" : "";
    const int before = digits(random) % 6;
    for (int i = 0; i < before; ++i) n += char('0' + digit(random));
    n += '.';
    const int after = digits(random);
    for (int i = 0; i < after; ++i) n += char('0' + digit(random));
    if (n == "." || n == "-.") n = "7";
    numbers.push_back(n);
  }
  std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n"
      "  OFFSET 0 1.7 0\n }\n}\nMOTION\nFrames: " +
      std::to_string(numbers.size() / 3) + "\nFrame Time: 0.01\n";
  for (size_t i = 0; i < numbers.size(); i += 3)
    text += numbers[i] + " " + numbers[i + 1] + "\t" + numbers[i + 2] + "\n";
  auto parsed = read_bvh(text, "numbers.bvh", ReadOptions{LengthUnit::Metre});
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  for (size_t i = 0; i < numbers.size(); ++i) {
    const float expected = static_cast<float>(std::strtod(numbers[i].c_str(), nullptr));
    ASSERT_EQ(parsed->motion.root_positions[i], expected) << numbers[i];
  }
}

}  // namespace
}  // namespace mw
