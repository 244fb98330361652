// The pose index file (index/pose_index_file.cpp): saved and loaded indexes answer the same; damaged or foreign
// files are refused with a message.
#include <gtest/gtest.h>

#include <fstream>

#include "index/index_test_support.h"
#include "index/pose_index.h"

namespace mw {
namespace {

using mw::testing::read_data_motion;
using mw::testing::row_of;
using mw::testing::sample_index;
using mw::testing::scratch_dir;

TEST(PoseIndex, SavedAndLoadedAnswersTheSame) {
  PoseIndexSource source;
  source.library_path = "/somewhere/lib.db";
  source.library_generation = 42;
  source.clips = {{7, 1, 10, 20}};
  source.skipped_takes = {{9, "odd.bvh", 100, "no joint for left_knee"}};
  const PoseIndex index = sample_index({}, source);
  const auto path = scratch_dir("pose-index") / "lib.db.poseindex";
  ASSERT_TRUE(index.save(path).ok());
  auto info = pose_index_read_info(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->source.library_path, "/somewhere/lib.db");
  EXPECT_EQ(info->source.library_generation, 42);
  EXPECT_EQ(info->row_count, index.info().row_count);
  ASSERT_EQ(info->source.skipped_takes.size(), 1u);
  EXPECT_EQ(info->source.skipped_takes[0].reason, "no joint for left_knee");
  auto loaded = PoseIndex::load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->features().values, index.features().values);
  EXPECT_EQ(loaded->features().row_take_ids, index.features().row_take_ids);
  EXPECT_EQ(loaded->normalisation().scales, index.normalisation().scales);
  EXPECT_EQ(loaded->clip_at(1, 15), 7);
  for (const int row : {3, 1000, 2500}) {
    auto before = index.query(row_of(index, row), {});
    auto after = loaded->query(row_of(*loaded, row), {});
    ASSERT_TRUE(before.ok() && after.ok());
    ASSERT_EQ(before->size(), after->size());
    for (size_t i = 0; i < before->size(); ++i) EXPECT_EQ((*before)[i].row, (*after)[i].row);
  }
  // The same raw features normalise the same way after loading.
  const ParsedMotion walk = read_data_motion("amc/hdm05/HDM_bk_walk.amc");
  auto raw = pose_features_compute(walk.skeleton, walk.motion, {});
  ASSERT_TRUE(raw.ok());
  auto a = index.normalise(*raw);
  auto b = loaded->normalise(*raw);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
}

TEST(PoseIndex, DamagedOrForeignFilesAreRefusedWithAMessage) {
  const PoseIndex index = sample_index();
  const auto dir = scratch_dir("damaged");
  const auto path = dir / "lib.db.poseindex";
  ASSERT_TRUE(index.save(path).ok());
  const auto size = std::filesystem::file_size(path);

  std::filesystem::resize_file(path, size / 2);
  auto truncated = PoseIndex::load(path);
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().message.find(path.string()), std::string::npos) << truncated.error().message;

  std::ofstream(dir / "other.poseindex") << "SQLite format 3, or anything else";
  auto foreign = PoseIndex::load(dir / "other.poseindex");
  ASSERT_FALSE(foreign.ok());
  EXPECT_NE(foreign.error().message.find("not a MotionWave pose index"), std::string::npos);
  EXPECT_FALSE(PoseIndex::load(dir / "absent.poseindex").ok());
  EXPECT_FALSE(pose_index_read_info(dir / "other.poseindex").ok());
}

}  // namespace
}  // namespace mw
