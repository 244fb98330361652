// Clips: ranges inside their take, manual clips kept when a segmenter's are replaced, the generation counter.
#include <gtest/gtest.h>

#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

class ClipTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(test::create_library(test::temp_library_path()));
    auto imported = library_->import_take(test::sample_metadata(), "a.bvh", "a", test::synthetic_motion(100, 3));
    ASSERT_TRUE(imported) << imported.error().message;
    take_ = imported->take_id;
  }
  std::optional<Library> library_;
  int64_t take_ = 0;
};

TEST_F(ClipTest, AddsAndReadsClips) {
  const int64_t generation = library_->generation().value();
  auto id = library_->add_clip(take_, {.begin_frame = 10, .end_frame = 40, .label = "plie"});
  ASSERT_TRUE(id) << id.error().message;
  EXPECT_EQ(library_->generation().value(), generation + 1);
  auto clip = library_->get_clip(*id);
  ASSERT_TRUE(clip);
  EXPECT_EQ(clip->take_id, take_);
  EXPECT_EQ(clip->begin_frame, 10);
  EXPECT_EQ(clip->end_frame, 40);
  EXPECT_EQ(clip->label, "plie");
  EXPECT_EQ(clip->method, "manual");
  EXPECT_EQ(clip->parameters_json, "{}");
  EXPECT_EQ(library_->get_take(take_).value().clip_count, 1);
  ASSERT_TRUE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 100, .label = "whole"}));
  EXPECT_EQ(library_->list_clips({.take_id = take_}).value().size(), 2u);
  EXPECT_EQ(library_->list_clips({.label = "plie"}).value().size(), 1u);
  EXPECT_EQ(library_->list_clips().value()[0].label, "whole");  // ordered by begin frame
}

TEST_F(ClipTest, RefusesRangesOutsideTheTake) {
  const std::string before = library_->dump().value();
  for (auto [begin, end] : {std::pair{-1, 5}, std::pair{5, 5}, std::pair{6, 5}, std::pair{90, 101}}) {
    auto id = library_->add_clip(take_, {.begin_frame = begin, .end_frame = end});
    ASSERT_FALSE(id) << begin << " " << end;
    EXPECT_NE(id.error().message.find("inside the take's 100 frames"), std::string::npos) << id.error().message;
  }
  EXPECT_FALSE(library_->add_clip(999, {.begin_frame = 0, .end_frame = 5}));
  EXPECT_FALSE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 5, .method = ""}));
  EXPECT_FALSE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 5, .parameters_json = "[1]"}));
  EXPECT_FALSE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 5, .parameters_json = "{"}));
  EXPECT_EQ(library_->dump().value(), before);
}

TEST_F(ClipTest, ParametersAreStoredAsCanonicalJson) {
  auto id = library_->add_clip(
      take_,
      {.begin_frame = 0, .end_frame = 5, .method = "energy", .parameters_json = R"({ "min_s": 0.5, "a": [1, 2] })"});
  ASSERT_TRUE(id) << id.error().message;
  EXPECT_EQ(library_->get_clip(*id).value().parameters_json, R"({"a":[1,2],"min_s":0.5})");
}

TEST_F(ClipTest, ReplacingASegmentersClipsKeepsTheOthers) {
  ASSERT_TRUE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 50, .label = "by hand"}));
  const std::string parameters = R"({"min_length_s":0.25})";
  auto first = library_->replace_clips_made_by(
      take_, "energy", {{0, 30, "unit 1", "energy", parameters}, {30, 70, "unit 2", "energy", parameters}});
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_TRUE(library_->add_clip(take_, {.begin_frame = 5, .end_frame = 9, .method = "ppca"}));
  const int64_t generation = library_->generation().value();
  auto second = library_->replace_clips_made_by(take_, "energy", {{0, 100, "all", "energy", parameters}});
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(second->ids.size(), 1u);
  EXPECT_EQ(second->replaced, 2);
  EXPECT_EQ(library_->generation().value(), generation + 1);
  const auto clips = library_->list_clips({.take_id = take_}).value();
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_EQ(library_->list_clips({.method = "manual"}).value().size(), 1u);
  EXPECT_EQ(library_->list_clips({.method = "ppca"}).value().size(), 1u);
  const auto energy = library_->list_clips({.method = "energy"}).value();
  ASSERT_EQ(energy.size(), 1u);
  EXPECT_EQ(energy[0].label, "all");
  EXPECT_EQ(energy[0].parameters_json, parameters);
  EXPECT_FALSE(library_->get_clip(first->ids[0]));
}

TEST_F(ClipTest, AFailedReplacementChangesNothing) {
  ASSERT_TRUE(library_->replace_clips_made_by(take_, "energy", {{0, 30, "unit 1", "energy", "{}"}}));
  const std::string before = library_->dump().value();
  // The second clip is invalid: the first must not be written, the old one not deleted.
  auto failed = library_->replace_clips_made_by(take_, "energy",
                                                {{0, 10, "ok", "energy", "{}"}, {50, 200, "too long", "energy", "{}"}});
  EXPECT_FALSE(failed);
  EXPECT_FALSE(library_->replace_clips_made_by(take_, "energy", {{0, 10, "wrong method", "ppca", "{}"}}));
  EXPECT_FALSE(library_->replace_clips_made_by(take_, "manual", {}));
  EXPECT_FALSE(library_->replace_clips_made_by(999, "energy", {}));
  EXPECT_EQ(library_->dump().value(), before);
}

TEST_F(ClipTest, RemovesAClip) {
  auto id = library_->add_clip(take_, {.begin_frame = 0, .end_frame = 5});
  ASSERT_TRUE(id);
  const int64_t generation = library_->generation().value();
  EXPECT_TRUE(library_->remove_clip(*id));
  EXPECT_EQ(library_->generation().value(), generation + 1);
  EXPECT_FALSE(library_->remove_clip(*id));
  EXPECT_EQ(library_->generation().value(), generation + 1);
}

TEST_F(ClipTest, RawSqlCannotPutAClipOutsideItsTake) {
  const auto path = library_->path();
  library_.reset();
  // The schema's trigger refuses it even without the C++ checks.
  const std::string error = test::raw_sql_error(
      path, "INSERT INTO clip (take_id, begin_frame, end_frame, method) VALUES (1, 0, 101, 'manual')");
  EXPECT_NE(error.find("clip ends after the last frame of its take"), std::string::npos) << error;
  EXPECT_NE(test::raw_sql_error(path,
                                "INSERT INTO clip (take_id, begin_frame, end_frame, method, parameters) "
                                "VALUES (1, 0, 10, 'manual', 'not json')"),
            "");
  EXPECT_EQ(test::raw_sql_error(path,
                                "INSERT INTO clip (take_id, begin_frame, end_frame, method) "
                                "VALUES (1, 0, 100, 'manual')"),
            "");
}

// What `query laban` relies on: inside one read transaction every read sees the file as it was at the first, while
// another process (here another handle on the file) replaces the take's clips and their scores.
TEST_F(ClipTest, AReadTransactionSeesOneSnapshotWhileAnotherHandleWrites) {
  ASSERT_TRUE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 50, .label = "first"}));
  auto writer = Library::open(library_->path(), OpenMode::MustExist);
  ASSERT_TRUE(writer) << writer.error().message;
  size_t before = 0, inside_after_write = 0;
  const Status read = library_->read_transaction([&]() -> Status {
    MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> first, library_->list_clips());
    before = first.size();
    auto added = writer->add_clip(take_, {.begin_frame = 50, .end_frame = 100, .label = "second"});
    EXPECT_TRUE(added) << added.error().message;  // WAL: a writer is not blocked by a reader
    MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> second, library_->list_clips());
    inside_after_write = second.size();
    EXPECT_EQ(library_->get_take(take_).value().clip_count, 1);  // a method with its own transaction joins it
    return {};
  });
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(before, 1u);
  EXPECT_EQ(inside_after_write, 1u);                     // still the snapshot of the first read
  EXPECT_EQ(library_->list_clips().value().size(), 2u);  // after it, the other handle's clip
}

TEST_F(ClipTest, AReadTransactionRefusesWritesAndPassesTheBodysErrorOn) {
  const Status write = library_->read_transaction([&]() -> Status {
    MW_TRY(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 10}));
    return {};
  });
  ASSERT_FALSE(write);
  EXPECT_NE(write.error().message.find("inside a read transaction"), std::string::npos) << write.error().message;
  EXPECT_TRUE(library_->list_clips().value().empty());
  const Status failed = library_->read_transaction([]() -> Status { return Error{"the caller's own"}; });
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().message, "the caller's own");
  EXPECT_TRUE(library_->add_clip(take_, {.begin_frame = 0, .end_frame = 10}));  // no transaction left open
}

}  // namespace
}  // namespace mw
