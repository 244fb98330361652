// The pose index file (index/pose_index_file.cpp): saved and loaded indexes answer the same; damaged or foreign
// files are refused with a message.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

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

// A header number past int is damage, not a number wrapped to fit: "checks": 4294967297 was read as 1 check.
TEST(PoseIndex, AHeaderNumberPastIntIsDamageNotWrapped) {
  const PoseIndex index = sample_index();
  const auto dir = scratch_dir("wrapped");
  const auto path = dir / "lib.db.poseindex";
  ASSERT_TRUE(index.save(path).ok());
  std::string bytes = read_file_bytes(path).value();
  // The prefix: 8 bytes of magic, the format version and the byte-order marker (4 each), the header's length (8).
  constexpr size_t kPrefix = 24;
  uint64_t length = 0;
  std::memcpy(&length, bytes.data() + 16, 8);
  const auto rewrite = [&](const std::string& field, const nlohmann::json& value) {
    nlohmann::json header = nlohmann::json::parse(bytes.substr(kPrefix, length));
    header["index"][field] = value;
    const std::string text = header.dump();
    const uint64_t new_length = text.size();
    std::string out = bytes.substr(0, kPrefix) + text + bytes.substr(kPrefix + length);
    std::memcpy(out.data() + 16, &new_length, 8);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << out;
  };
  rewrite("checks", 32);
  auto fine = pose_index_read_info(path);
  ASSERT_TRUE(fine.ok()) << fine.error().message;
  EXPECT_EQ(fine->params.checks, 32);
  for (const nlohmann::json& value : {nlohmann::json(4294967297LL), nlohmann::json(-4294967296LL),
                                      nlohmann::json(18446744073709551615ULL), nlohmann::json(2.5)}) {
    rewrite("checks", value);
    auto read = pose_index_read_info(path);
    ASSERT_FALSE(read.ok()) << value.dump();
    EXPECT_EQ(read.error().message,
              path.string() + ": damaged header: checks: " + value.dump() + " is not a whole number in range");
  }
}

}  // namespace
}  // namespace mw
