// Full-text search over dances and takes, and hostile query text.
#include <gtest/gtest.h>

#include "db/library.h"
#include "db_test_support.h"

namespace mw {
namespace {

class SearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_.emplace(test::create_library(test::temp_library_path()));
    TakeMetadata swan = test::sample_metadata();
    swan_take_ = library_->import_take(swan, "swan_01.bvh", "swan", test::synthetic_motion(5, 2, 1)).value().take_id;
    TakeMetadata bolero;
    bolero.dance = {"Boléro", "modern", "Maurice Béjart", "", "a pirouette at the end", {"solo", "ravel"}};
    bolero.performers = {"Jorge Donn"};
    bolero.place = "Lausanne";
    bolero.licence = "CMU terms";
    bolero_take_ =
        library_->import_take(bolero, "bolero.amc", "bolero", test::synthetic_motion(5, 2, 2)).value().take_id;
    untitled_take_ = library_->import_take({}, "walk.bvh", "walk", test::synthetic_motion(5, 2, 3)).value().take_id;
  }

  // The ids of the take hits for `text`.
  std::vector<int64_t> takes_for(std::string_view text) {
    auto hits = library_->search(text);
    EXPECT_TRUE(hits) << text << ": " << hits.error().message;
    std::vector<int64_t> ids;
    if (!hits) return ids;
    for (const SearchHit& hit : *hits) {
      if (hit.kind == SearchHit::Kind::Take) ids.push_back(hit.id);
    }
    std::sort(ids.begin(), ids.end());
    return ids;
  }

  std::optional<Library> library_;
  int64_t swan_take_ = 0;
  int64_t bolero_take_ = 0;
  int64_t untitled_take_ = 0;
};

using Ids = std::vector<int64_t>;

TEST_F(SearchTest, FindsTakesByDanceTitlePerformerAndTag) {
  EXPECT_EQ(takes_for("swan lake"), Ids{swan_take_});
  EXPECT_EQ(takes_for("Pavlova"), Ids{swan_take_});
  EXPECT_EQ(takes_for("adagio"), Ids{swan_take_});
  EXPECT_EQ(takes_for("solo"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("Lausanne"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("walk"), Ids{untitled_take_});      // the source name
  EXPECT_EQ(takes_for("CMU"), Ids{bolero_take_});         // the licence
  EXPECT_EQ(takes_for("Vicon"), Ids{swan_take_});         // the capture system
  EXPECT_EQ(takes_for("swan pavlova"), Ids{swan_take_});  // words from the dance and the take
  EXPECT_EQ(takes_for("swan donn"), Ids{});               // every word must match
}

TEST_F(SearchTest, FindsDancesWithASnippet) {
  auto hits = library_->search("petipa");
  ASSERT_TRUE(hits);
  ASSERT_EQ(hits->size(), 2u);
  const auto dance =
      std::find_if(hits->begin(), hits->end(), [](const SearchHit& hit) { return hit.kind == SearchHit::Kind::Dance; });
  ASSERT_NE(dance, hits->end());
  EXPECT_EQ(dance->title, "Swan Lake");
  EXPECT_EQ(dance->snippet, "Marius [Petipa]");
  const auto take =
      std::find_if(hits->begin(), hits->end(), [](const SearchHit& hit) { return hit.kind == SearchHit::Kind::Take; });
  ASSERT_NE(take, hits->end());
  EXPECT_EQ(take->title, "Swan Lake");
  EXPECT_EQ(take->source_name, "swan_01.bvh");
  EXPECT_LT(take->rank, 0.0);  // bm25: lower is better
}

TEST_F(SearchTest, IgnoresCaseAndDiacriticsAndSupportsPrefixes) {
  EXPECT_EQ(takes_for("BEJART"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("bolero"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("Boléro"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("pirou*"), Ids{bolero_take_});
  EXPECT_EQ(takes_for("pirou"), Ids{});
}

TEST_F(SearchTest, HostileTextIsPlainText) {
  // FTS5 syntax, SQL and stray bytes: none may produce an error.
  const std::vector<std::string> texts = {"pirouette\"",
                                          "\"",
                                          "\"\"",
                                          "AND",
                                          "OR",
                                          "NOT",
                                          "swan AND",
                                          "NEAR(swan lake)",
                                          "title:swan",
                                          "-swan",
                                          "^swan",
                                          "swan*lake",
                                          "*",
                                          "**",
                                          "\"*",
                                          "(((",
                                          ")",
                                          "{title genre}: swan",
                                          "'; DROP TABLE take; --",
                                          std::string("swan\0lake", 9),
                                          "\xff\xfe",
                                          "\t\n",
                                          "",
                                          "+",
                                          "a:b:c",
                                          "\\",
                                          "%",
                                          "_",
                                          std::string(5000, '"'),
                                          std::string(10000, 'a')};
  for (const std::string& text : texts) {
    auto hits = library_->search(text);
    EXPECT_TRUE(hits) << text << ": " << (hits ? "" : hits.error().message);
  }
  EXPECT_EQ(takes_for("pirouette\""), Ids{bolero_take_});  // the quote is punctuation
  EXPECT_EQ(takes_for("swan AND"), Ids{});                 // "and" is a word to find, not an operator
  EXPECT_EQ(takes_for("title:swan"), Ids{});               // no column filter: the phrase "title swan"
  EXPECT_EQ(takes_for(std::string("swan\0lake", 9)), Ids{swan_take_});
  EXPECT_EQ(library_->list_takes().value().size(), 3u);  // and the tables are all still there
}

TEST_F(SearchTest, QueryTextIsQuotedWordByWord) {
  EXPECT_EQ(fts_query_from_text("swan lake"), "\"swan\" \"lake\"");
  EXPECT_EQ(fts_query_from_text("pirouette\""), "\"pirouette\"\"\"");
  EXPECT_EQ(fts_query_from_text("  pir*  "), "\"pir\"*");
  EXPECT_EQ(fts_query_from_text("*"), "");
  EXPECT_EQ(fts_query_from_text("\t\n "), "");
  EXPECT_EQ(fts_query_from_text(std::string("a\0b", 3)), "\"a\" \"b\"");
}

TEST_F(SearchTest, EmptyTextAndLimits) {
  EXPECT_TRUE(library_->search("").value().empty());
  EXPECT_TRUE(library_->search("swan", 0).value().empty());
  EXPECT_EQ(library_->search("swan", 1).value().size(), 1u);
  EXPECT_EQ(library_->search("swan").value().size(), 2u);
}

}  // namespace
}  // namespace mw
