// The one front door for motion files: one table of kinds, each file read once and kept as read (an AMC with its
// ASF), joint-position captures told apart from skeletons, and files of unknown kinds refused by name.
#include "motion/motion_file.h"

#include <gtest/gtest.h>

#include "common/test_data.h"

namespace mw::testing {
namespace {

TEST(MotionFile, OneTableOfKinds) {
  std::vector<std::string> extensions;
  for (const MotionFormat& format : motion_formats()) extensions.emplace_back(format.extension);
  EXPECT_EQ(extensions, (std::vector<std::string>{".bvh", ".amc", ".csv", ".c3d", ".tsv"}));
  ASSERT_NE(find_motion_format("a/B.BVH"), nullptr);
  EXPECT_EQ(find_motion_format("a/B.BVH")->kind, "BVH");
  ASSERT_NE(find_motion_format("take.C3D"), nullptr);
  EXPECT_EQ(find_motion_format("take.C3D")->kind, "C3D");
  EXPECT_FALSE(find_motion_format("take.c3d")->has_skeleton);
  EXPECT_EQ(find_motion_format("session.tsv")->kind, "Qualisys TSV");
  EXPECT_EQ(find_motion_format("take.trc"), nullptr);
  EXPECT_EQ(motion_format_list(), "BVH (.bvh), ASF/AMC (.amc), Kinect CSV (.csv), C3D (.c3d) or Qualisys TSV (.tsv)");
  EXPECT_EQ(motion_format_list(true), "BVH (.bvh) or ASF/AMC (.amc)");
}

TEST(MotionFile, ReturnsEveryFileItReadAsRead) {
  auto bvh = read_motion_file(data_path("bvh/wspr/walk.bvh"));
  ASSERT_TRUE(bvh.ok()) << bvh.error().message;
  EXPECT_EQ(bvh->kind, "BVH");
  ASSERT_TRUE(bvh->motion);
  ASSERT_EQ(bvh->files.size(), 1u);
  EXPECT_EQ(bvh->files[0].name, "walk.bvh");
  EXPECT_TRUE(bvh->files[0].bytes == *read_file_bytes(data_path("bvh/wspr/walk.bvh")));

  auto amc = read_motion_file(data_path("amc/cmu86/86_01.amc"));
  ASSERT_TRUE(amc.ok()) << amc.error().message;
  EXPECT_EQ(amc->kind, "ASF/AMC");
  ASSERT_EQ(amc->files.size(), 2u);
  EXPECT_EQ(amc->files[0].name, "86_01.amc");
  EXPECT_EQ(amc->files[1].name, "86.asf");
  EXPECT_TRUE(amc->files[1].bytes == *read_file_bytes(data_path("amc/cmu86/86.asf")));
  // The same motion as the skeleton reader's own answer.
  auto parsed = read_skeleton_motion(data_path("amc/cmu86/86_01.amc"));
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(parsed->motion.frame_count, amc->motion->motion.frame_count);
  EXPECT_EQ(parsed->motion.local_rotations, amc->motion->motion.local_rotations);
}

TEST(MotionFile, JointPositionsAreNotASkeleton) {
  const std::filesystem::path csv = data_path("laban/labanotationsuite/kinect/Ges01_wavehand.csv");
  auto capture = read_motion_file(csv);
  ASSERT_TRUE(capture.ok()) << capture.error().message;
  EXPECT_EQ(capture->kind, "Kinect CSV");
  EXPECT_FALSE(capture->motion);
  ASSERT_TRUE(capture->positions);
  EXPECT_EQ(capture->positions->joint_count(), 25);
  auto skeleton = read_skeleton_motion(csv);
  ASSERT_FALSE(skeleton.ok());
  EXPECT_NE(skeleton.error().message.find("joint positions only, no skeleton"), std::string::npos)
      << skeleton.error().message;
}

TEST(MotionFile, UnknownKindsAreNamed) {
  for (const char* name : {"session.trc", "session.fbx", "session"}) {
    auto read = read_motion_file(name, std::string("HIERARCHY\n"));
    ASSERT_FALSE(read.ok()) << name;
    EXPECT_EQ(read.error().kind, ErrorKind::Invalid);
    const std::string& message = read.error().message;
    EXPECT_EQ(message.find("HIERARCHY"), std::string::npos) << message;  // not read as a BVH
    EXPECT_NE(message.find("no kind of motion file MotionWave reads"), std::string::npos) << message;
    EXPECT_NE(message.find("BVH (.bvh), ASF/AMC (.amc), Kinect CSV (.csv), C3D (.c3d) or Qualisys TSV (.tsv)"),
              std::string::npos)
        << message;
  }
  EXPECT_NE(read_motion_file("session.trc", std::string()).error().message.find("'.trc'"), std::string::npos);
}

}  // namespace
}  // namespace mw::testing
