// The viewer's motion cache: bounded by bytes, least recently used dropped first.
#include "view/motion_cache.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include "cli/cli_support.h"
#include "view/api.h"

namespace mw::view {
namespace {

std::shared_ptr<const std::string> text(const char* s) { return std::make_shared<const std::string>(s); }

TEST(MotionCache, KeepsWithinItsBytesDroppingTheLeastRecentlyUsed) {
  BoundedCache<std::string> cache(100);
  cache.insert("take/1/glb/female", text("a"), 40);
  cache.insert("take/2/glb/female", text("b"), 40);
  ASSERT_NE(cache.find("take/1/glb/female"), nullptr);  // take 1 is now the most recently used
  cache.insert("take/3/glb/female", text("c"), 40);     // 120 > 100: take 2 goes
  EXPECT_EQ(cache.find("take/2/glb/female"), nullptr);
  EXPECT_EQ(*cache.find("take/1/glb/female"), "a");
  EXPECT_EQ(*cache.find("take/3/glb/female"), "c");
  EXPECT_EQ(cache.used_bytes(), 80u);
  EXPECT_EQ(cache.size(), 2u);
}

TEST(MotionCache, RefusesWhatIsLargerThanItAllAndReplacesAKey) {
  BoundedCache<std::string> cache(100);
  cache.insert("take/1/frames", text("a"), 60);
  cache.insert("take/2/frames", text("huge"), 101);
  EXPECT_EQ(cache.find("take/2/frames"), nullptr);
  EXPECT_NE(cache.find("take/1/frames"), nullptr);  // what was kept stays
  cache.insert("take/1/frames", text("b"), 30);
  EXPECT_EQ(*cache.find("take/1/frames"), "b");
  EXPECT_EQ(cache.used_bytes(), 30u);
}

TEST(MotionCache, ErasesByPrefixAndClears) {
  BoundedCache<std::string> cache(1000);
  cache.insert("composition/1", text("m"), 10);
  cache.insert("composition/1/glb/stick/x", text("g"), 10);
  cache.insert("composition/12", text("other"), 10);
  cache.insert("take/1", text("t"), 10);
  cache.erase_prefix("composition/1/");
  cache.erase("composition/1");
  EXPECT_EQ(cache.find("composition/1/glb/stick/x"), nullptr);
  EXPECT_EQ(cache.find("composition/1"), nullptr);
  EXPECT_NE(cache.find("composition/12"), nullptr);
  EXPECT_EQ(cache.used_bytes(), 20u);
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.used_bytes(), 0u);
}

// The API keeps what it made for a take (its retargeted motion and the GLB) and sends the same bytes again.
TEST(MotionCache, TheApiKeepsWhatItSentAndSendsItAgain) {
  const std::filesystem::path dir = std::filesystem::path(MW_TEST_TMP) / ("MotionCache." + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string library = (dir / "lib.db").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--library", library, "init"},
        {"--library", library, "import", testing::data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"}}) {
    const testing::RunResult result = testing::run_motionwave(args, dir);
    ASSERT_EQ(result.status, 0) << result.err;
  }
  auto api = LibraryApi::open(library);
  ASSERT_TRUE(api.ok()) << api.error().message;
  EXPECT_EQ((*api)->cache_bytes(), std::make_pair(size_t(0), size_t(0)));
  const Reply made = (*api)->motion_glb(OwnerKind::Take, "1", "stick");
  ASSERT_EQ(made.status, 200) << made.body;
  ASSERT_NE(made.shared_body, nullptr);
  const auto [motions, replies] = (*api)->cache_bytes();
  EXPECT_EQ(motions, 344u * (29 * 4 + 3) * sizeof(float));  // walk.bvh's 344 frames on the standard skeleton
  EXPECT_EQ(replies, made.shared_body->size());
  const Reply kept = (*api)->motion_glb(OwnerKind::Take, "1", "stick");
  ASSERT_NE(kept.shared_body, nullptr);
  EXPECT_EQ(kept.shared_body.get(), made.shared_body.get());  // the same bytes, not made again
  EXPECT_EQ((*api)->cache_bytes().second, replies);
  EXPECT_EQ((*api)->motion_glb(OwnerKind::Take, "2", "stick").status, 404);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mw::view
