// Composition through the workflow: a pair of library references composed, saved with its joins pinned, and
// replayed from the library to the same motion.
#include "workflow/composition.h"

#include <gtest/gtest.h>

#include "workflow/motion_encoding.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

class CompositionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(mw::testing::open_new_library("compose"));
    a_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_02.bvh");
    b_ = mw::testing::import_data_file(*library_, "bvh/cmu05/005_06.bvh");
    ASSERT_GT(a_, 0);
    ASSERT_GT(b_, 0);
    access_ = [this]() -> const Library* { return &*library_; };
  }

  std::optional<Library> library_;
  int64_t a_ = 0;
  int64_t b_ = 0;
  LibraryAccess access_;
};

TEST_F(CompositionTest, ASavedCompositionReplaysToTheSameMotion) {
  JoinSettings settings;
  settings.join = JoinMode::End;
  const Recipe recipe =
      recipe_of_refs({"take:" + std::to_string(a_) + ":0-240", "take:" + std::to_string(b_) + ":0-240"}, settings);
  auto composed = compose_recipe(recipe, access_);
  ASSERT_TRUE(composed.ok()) << composed.error().message;
  ASSERT_EQ(composed->clips.size(), 2u);
  EXPECT_TRUE(composed->retarget_note.empty());
  ASSERT_EQ(composed->composition.joins.size(), 1u);
  EXPECT_EQ(measure_composition_seams(*composed).size(), 1u);

  auto id = save_composed_recipe(*library_, "phrase", recipe, composed->composition);
  ASSERT_TRUE(id.ok()) << id.error().message;
  auto stored = load_composition_recipe(*library_, *id);
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  EXPECT_EQ(stored->label, "composition " + std::to_string(*id) + " (phrase)");
  auto replayed = replay_composition(*library_, *stored);
  ASSERT_TRUE(replayed.ok()) << replayed.error().message;
  const Motion& first = composed->composition.motion;
  const Motion& again = replayed->composition.motion;
  ASSERT_EQ(again.frame_count, first.frame_count);
  EXPECT_EQ(again.local_rotations, first.local_rotations);
  EXPECT_EQ(again.root_positions, first.root_positions);

  // A file reference cannot be stored: it may change or vanish.
  const Recipe with_file =
      recipe_of_refs({mw::testing::data_path("bvh/cmu05/005_02.bvh").string(), "take:" + std::to_string(b_)}, settings);
  EXPECT_FALSE(save_composed_recipe(*library_, "file", with_file, composed->composition).ok());
  EXPECT_FALSE(load_composition_recipe(*library_, 999).ok());
}

// A composition of clips pins what it read: replacing the clips (new ids, other frames) leaves its replay exact,
// and a pin that no longer matches the take is refused by name.
TEST_F(CompositionTest, APinnedCompositionOutlivesItsClips) {
  auto clips = library_->replace_clips_made_by(a_, "energy", {{0, 200, "one", "energy"}, {200, 400, "two", "energy"}});
  ASSERT_TRUE(clips.ok()) << clips.error().message;
  JoinSettings settings;
  settings.join = JoinMode::End;
  const Recipe recipe =
      recipe_of_refs({"clip:" + std::to_string(clips->ids[0]), "clip:" + std::to_string(clips->ids[1])}, settings);
  auto composed = compose_recipe(recipe, access_);
  ASSERT_TRUE(composed.ok()) << composed.error().message;
  auto id = save_composed_recipe(*library_, "clips", recipe, composed->composition);
  ASSERT_TRUE(id.ok()) << id.error().message;
  auto stored = load_composition_recipe(*library_, *id);
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  ASSERT_EQ(stored->pins.size(), 2u);
  EXPECT_EQ(stored->pins[1].ref, "clip:" + std::to_string(clips->ids[1]));
  EXPECT_EQ(stored->pins[1].take_id, a_);
  EXPECT_EQ(stored->pins[1].begin_frame, 200);
  EXPECT_EQ(stored->pins[1].end_frame, 400);
  EXPECT_EQ(*stored->pins[1].clip_id, clips->ids[1]);

  auto replaced = library_->replace_clips_made_by(a_, "energy", {{0, 100, "x", "energy"}, {100, 400, "y", "energy"}});
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  EXPECT_GT(replaced->ids[0], clips->ids[1]);
  ASSERT_EQ(replaced->compositions.size(), 2u);
  EXPECT_TRUE(replaced->compositions[0].pinned);
  auto replayed = replay_composition(*library_, *load_composition_recipe(*library_, *id));
  ASSERT_TRUE(replayed.ok()) << replayed.error().message;
  EXPECT_EQ(replayed->composition.motion.local_rotations, composed->composition.motion.local_rotations);
  EXPECT_EQ(replayed->composition.motion.root_positions, composed->composition.motion.root_positions);

  StoredRecipe altered = *stored;
  altered.pins[1].motion_sha256 = std::string(64, '0');
  auto refused = replay_composition(*library_, altered);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find(
                "composition " + std::to_string(*id) + " (clips), step 2 (clip:" + std::to_string(clips->ids[1]) +
                "): frames 200-400 of take " + std::to_string(a_) + " changed since it was saved"),
            std::string::npos)
      << refused.error().message;
  altered.pins[1].take_id = 999;
  auto gone = replay_composition(*library_, altered);
  ASSERT_FALSE(gone.ok());
  EXPECT_NE(gone.error().message.find("take 999, which it read, is no longer"), std::string::npos)
      << gone.error().message;
}

TEST_F(CompositionTest, EncodesTheComposedMotionAsBvhAndOnABody) {
  JoinSettings settings;
  settings.join = JoinMode::End;
  auto composed = compose_recipe(
      recipe_of_refs({"take:" + std::to_string(a_) + ":0-120", "take:" + std::to_string(b_) + ":0-120"}, settings),
      access_);
  ASSERT_TRUE(composed.ok()) << composed.error().message;
  const Composition& c = composed->composition;
  auto bvh = encode_motion(&*library_, c.skeleton, c.motion, {}, "phrase");
  ASSERT_TRUE(bvh.ok()) << bvh.error().message;
  EXPECT_EQ(bvh->bytes.rfind("HIERARCHY", 0), 0u);
  EXPECT_EQ(bvh->frames, c.motion.frame_count);
  const auto bodies = library_->list_bodies().value();
  ASSERT_FALSE(bodies.empty());
  auto glb = encode_motion(&*library_, c.skeleton, c.motion, {.format = "glb", .body = bodies[0].name}, "phrase");
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  EXPECT_EQ(glb->bytes.substr(0, 4), "glTF");
  EXPECT_FALSE(glb->retarget_summary.empty());
  EXPECT_FALSE(encode_motion(nullptr, c.skeleton, c.motion, {.format = "glb", .body = bodies[0].name}, "x").ok());
}

TEST(CompositionTitle, SaysWhatTheScoreIs) {
  Recipe recipe = recipe_of_refs({"clip:3", "clip:7"}, JoinSettings{});
  EXPECT_EQ(composition_title(recipe), "composition: clip:3 + clip:7");
  recipe.title = "phrase";
  EXPECT_EQ(composition_title(recipe), "composition: phrase (clip:3 + clip:7)");
}

}  // namespace
}  // namespace mw::workflow
