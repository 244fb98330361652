// BVH root positions (issue 12): the writer puts OFFSET 0 0 0 with absolute channels; the reader tells absolute
// channels from displacements by where the feet are over the whole take, so a slice cut from the middle of an
// iClone export reads where the whole take puts it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/test_data.h"
#include "motion/bvh.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using mw::testing::data_path;
using mw::testing::read_data_file;

// The header and frames [first, first + count) of a BVH text, as a tool that cuts a take writes it.
std::string cut_bvh(const std::string& text, int first, int count) {
  const size_t motion = text.find("MOTION");
  const size_t frame_time = text.find("Frame Time:", motion);
  size_t line = text.find('\n', frame_time) + 1;
  for (int f = 0; f < first; ++f) line = text.find('\n', line) + 1;
  size_t end = line;
  for (int f = 0; f < count; ++f) end = text.find('\n', end) + 1;
  const std::string frame_time_line = text.substr(frame_time, text.find('\n', frame_time) + 1 - frame_time);
  return text.substr(0, motion) + "MOTION\nFrames: " + std::to_string(count) + "\n" + frame_time_line +
         text.substr(line, end - line);
}

// The median over frames of the body's lowest joint height, in metres.
float median_lowest_joint(const ParsedMotion& parsed) {
  const std::vector<float> positions = global_positions(parsed.skeleton, parsed.motion);
  const int joints = parsed.motion.joint_count;
  std::vector<float> lowest;
  for (int f = 0; f < parsed.motion.frame_count; ++f) {
    float low = positions[static_cast<size_t>(f) * joints * 3 + 1];
    for (int j = 0; j < joints; ++j) low = std::min(low, positions[(static_cast<size_t>(f) * joints + j) * 3 + 1]);
    lowest.push_back(low);
  }
  std::nth_element(lowest.begin(), lowest.begin() + lowest.size() / 2, lowest.end());
  return lowest[lowest.size() / 2];
}

TEST(BvhRootReading, ASliceCutFromTheMiddleOfAnICloneTakeReadsWhereTheWholeTakePutsIt) {
  const std::string text = read_data_file("bvh/cmu05/005_02.bvh");
  auto whole = read_bvh(text, "005_02.bvh");
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  EXPECT_EQ(whole->root_reading, RootReading::Displacement);
  EXPECT_NE(whole->unit_source.find("displacements from the root OFFSET"), std::string::npos) << whole->unit_source;
  // The frame farthest from where the take started, on the floor plane: there the first-frame rule failed.
  int far = 0;
  float farthest = 0.0f;
  for (int f = 0; f < whole->motion.frame_count; ++f) {
    Eigen::Vector3f d = whole->motion.root_position(f) - whole->motion.root_position(0);
    d.y() = 0.0f;
    if (d.norm() > farthest) {
      farthest = d.norm();
      far = f;
    }
  }
  ASSERT_GT(farthest, 0.5f) << "the take must travel for this test to mean something";
  const int first = std::max(0, std::min(far, whole->motion.frame_count - 240));
  const int count = std::min(240, whole->motion.frame_count - first);
  auto slice = read_bvh(cut_bvh(text, first, count), "005_02_slice.bvh");
  ASSERT_TRUE(slice.ok()) << slice.error().message;
  EXPECT_EQ(slice->root_reading, RootReading::Displacement);
  for (int f = 0; f < count; ++f) {
    ASSERT_LT((slice->motion.root_position(f) - whole->motion.root_position(first + f)).norm(), 0.01f)
        << "frame " << f << " of the slice (frame " << first + f << " of the take)";
  }
  // The feet on the floor (its lowest joints, the toes, a few centimetres above it), not 1.05 m below it.
  EXPECT_NEAR(median_lowest_joint(*slice), 0.0f, 0.15f);
  EXPECT_NEAR(median_lowest_joint(*whole), 0.0f, 0.15f);
}

TEST(BvhRootReading, WrittenFilesHaveAZeroRootOffsetAndReadBackWhereTheyWere) {
  for (const char* file : {"bvh/cmu05/005_02.bvh", "bvh/wspr/walk.bvh", "bvh/cmu131/131_03.bvh"}) {
    SCOPED_TRACE(file);
    auto source = read_bvh(read_data_file(file), file);
    ASSERT_TRUE(source.ok()) << source.error().message;
    const std::string written = write_bvh(source->skeleton, source->motion);
    const size_t offset = written.find("OFFSET");
    ASSERT_NE(offset, std::string::npos);
    EXPECT_EQ(written.substr(offset, written.find('\n', offset) - offset), "OFFSET 0 0 0");
    auto again = read_bvh(written, "written.bvh");
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(again->root_reading, RootReading::Absolute);
    for (int f = 0; f < source->motion.frame_count; f += 7) {
      ASSERT_LT((again->motion.root_position(f) - source->motion.root_position(f)).norm(), 1e-4f) << "frame " << f;
    }
  }
}

// What the writer wrote before issue 12 (the first frame's position as OFFSET, absolute channels) still reads
// right: added to the channels, that OFFSET would lift the feet a hip height off the floor.
TEST(BvhRootReading, TheOldWritersFirstFrameOffsetStillReadsAsAbsolute) {
  auto source = read_bvh(read_data_file("bvh/cmu05/005_02.bvh"), "005_02.bvh");
  ASSERT_TRUE(source.ok());
  std::string written = write_bvh(source->skeleton, source->motion);
  const size_t offset = written.find("OFFSET");
  char old_offset[96];
  const Eigen::Vector3f first = source->motion.root_position(0) / static_cast<float>(source->skeleton.unit_scale);
  std::snprintf(old_offset, sizeof old_offset, "OFFSET %.6f %.6f %.6f", first.x(), first.y(), first.z());
  written.replace(offset, written.find('\n', offset) - offset, old_offset);
  auto again = read_bvh(written, "old.bvh");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->root_reading, RootReading::Absolute);
  EXPECT_LT((again->motion.root_position(100) - source->motion.root_position(100)).norm(), 1e-4f);
}

}  // namespace
}  // namespace mw
