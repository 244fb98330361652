// The viewer's motion cache: bounded by bytes, least recently used dropped first.
#include "view/motion_cache.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mw::view
