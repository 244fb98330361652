// Search ranks what carries the words itself above what inherits them: a take whose own text (notes, tags,
// performers, place, ...) holds the word, then the dance, then the dance's other takes, which repeat its text.
#include <gtest/gtest.h>

#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

class SearchRanking : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(test::create_library(test::temp_library_path()));
    // Three takes of one dance whose notes speak of a "solo"; only the second take's own notes do too.
    TakeMetadata dance;
    dance.dance = {"Study in three parts", "modern", "", "", "a solo for one dancer", {"study"}};
    first_ = library_->import_take(dance, "part1.bvh", "1", test::synthetic_motion(5, 2, 1)).value().take_id;
    TakeMetadata noted = dance;
    noted.notes = "the solo, danced by Ana";
    noted_ = library_->import_take(noted, "part2.bvh", "2", test::synthetic_motion(5, 2, 2)).value().take_id;
    third_ = library_->import_take(dance, "part3.bvh", "3", test::synthetic_motion(5, 2, 3)).value().take_id;
    dance_id_ = library_->get_take(first_).value().dance_id.value();
  }

  std::vector<std::string> order(std::string_view text) { return test::search_order(*library_, text); }
  std::string take(int64_t id) { return "take " + std::to_string(id); }

  std::optional<Library> library_;
  int64_t first_ = 0, noted_ = 0, third_ = 0, dance_id_ = 0;
};

TEST_F(SearchRanking, TheTakeThatCarriesTheWordComesBeforeTheDanceAndItsOtherTakes) {
  const std::vector<std::string> expected = {take(noted_), "dance " + std::to_string(dance_id_), take(first_),
                                             take(third_)};
  EXPECT_EQ(order("solo"), expected);
  // Words from the take and from its dance together find the take.
  EXPECT_EQ(order("study ana"), (std::vector<std::string>{take(noted_)}));
  // A word only the dance carries: the dance first, then its three takes, which inherit it.
  const std::vector<std::string> dancer = order("dancer");
  ASSERT_EQ(dancer.size(), 4u);
  EXPECT_EQ(dancer[0], "dance " + std::to_string(dance_id_));
  // A word in a take's own fields only.
  EXPECT_EQ(order("part3"), (std::vector<std::string>{take(third_)}));
}

TEST_F(SearchRanking, TheLimitKeepsTheTakesThatCarryTheWord) {
  auto hits = library_->search("solo", 1);
  ASSERT_TRUE(hits.ok());
  ASSERT_EQ(hits->size(), 1u);
  EXPECT_EQ((*hits)[0].id, noted_);
  EXPECT_EQ((*hits)[0].kind, SearchHit::Kind::Take);
}

}  // namespace
}  // namespace mw
