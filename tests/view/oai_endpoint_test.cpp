// GET /oai over a real server on a library the motionwave command builds from real takes: Identify, a harvest
// through resumption tokens, GetRecord's Dublin Core from the catalogue's fields, sets per dance and genre, from/
// until from the records' change dates, and a deleted take reported as deleted. Replies parsed with libxml2.
#include <gtest/gtest.h>

#include <set>

#include "cli/cli_support.h"
#include "view/http_get.h"
#include "view/oai_xml.h"
#include "view/server.h"
#include "view/suite_server.h"

namespace mw::testing {
namespace {

class OaiEndpointTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_.start("OaiEndpointTest", {{"init"},
                                     {"import", data_path("bvh/cmu05/005_02.bvh").string(), "--dance", "Modern study",
                                      "--genre", "modern dance", "--choreographer", "Ann Lee", "--performer",
                                      "CMU subject 5", "--licence", "CMU terms", "--music-title", "Bolero"},
                                     {"import", data_path("bvh/cmu05/005_06.bvh").string(), "--dance", "Modern study"},
                                     {"import", data_path("bvh/cmu05/005_11.bvh").string()},
                                     {"import", data_path("bvh/wspr/walk.bvh").string(), "--dance", "Walk"},
                                     {"delete", "take", "3"}});
  }
  static void TearDownTestSuite() { suite_.stop(); }
  static Xml get(const std::string& query) {
    const HttpReply reply = http_get(suite_.port(), "/oai?" + query);
    EXPECT_EQ(reply.status, 200) << query << ": " << reply.body.substr(0, 300);
    EXPECT_EQ(reply.header("content-type").rfind("text/xml", 0), 0u) << reply.header("content-type");
    Xml xml(reply.body);
    EXPECT_TRUE(xml.ok()) << reply.body.substr(0, 300);
    return xml;
  }
  static SuiteServer suite_;
};

SuiteServer OaiEndpointTest::suite_;

TEST_F(OaiEndpointTest, IdentifyNamesTheEndpointAndItsPolicies) {
  const Xml xml = get("verb=Identify");
  EXPECT_EQ(xml.text("/oai:OAI-PMH/oai:Identify/oai:protocolVersion"), "2.0");
  EXPECT_EQ(xml.text("/oai:OAI-PMH/oai:Identify/oai:baseURL"),
            "http://127.0.0.1:" + std::to_string(suite_.port()) + "/oai");
  EXPECT_EQ(xml.text("/oai:OAI-PMH/oai:Identify/oai:deletedRecord"), "persistent");
}

TEST_F(OaiEndpointTest, ListRecordsHarvestsEveryRecordOnceWithTheDeletedTakeMarked) {
  const Xml xml = get("verb=ListRecords&metadataPrefix=oai_dc");
  const std::vector<std::string> ids = xml.texts("//oai:record/oai:header/oai:identifier");
  // Four takes (one deleted) and two dances.
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()),
            (std::set<std::string>{"oai:motionwave:take:1", "oai:motionwave:take:2", "oai:motionwave:take:3",
                                   "oai:motionwave:take:4", "oai:motionwave:dance:1", "oai:motionwave:dance:2"}));
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(xml.texts("//oai:record/oai:header[@status='deleted']/oai:identifier"),
            std::vector<std::string>{"oai:motionwave:take:3"});
  EXPECT_EQ(xml.count("//oai:record[oai:header/@status='deleted']/oai:metadata"), 0u);
}

TEST_F(OaiEndpointTest, GetRecordCarriesTheCataloguesDublinCore) {
  const Xml xml = get("verb=GetRecord&metadataPrefix=oai_dc&identifier=oai:motionwave:take:1");
  const std::string dc = "//oai:metadata/oai_dc:dc/";
  EXPECT_EQ(xml.text(dc + "dc:title"), "Modern study: take 1 (005_02.bvh)");
  EXPECT_EQ(xml.text(dc + "dc:creator"), "CMU subject 5");
  const std::vector<std::string> contributors = xml.texts(dc + "dc:contributor");
  EXPECT_EQ(contributors, std::vector<std::string>{"Ann Lee (choreographer)"});
  EXPECT_EQ(xml.text(dc + "dc:rights"), "CMU terms");
  const std::vector<std::string> relations = xml.texts(dc + "dc:relation");
  EXPECT_NE(std::find(relations.begin(), relations.end(), "take:2"), relations.end());  // same dance
  const std::vector<std::string> subjects = xml.texts(dc + "dc:subject");
  EXPECT_NE(std::find(subjects.begin(), subjects.end(), "modern dance"), subjects.end());
  EXPECT_EQ(xml.texts("//oai:header/oai:setSpec"), (std::vector<std::string>{"dance:1", "genre:modern_dance"}));
  const Xml missing = get("verb=GetRecord&metadataPrefix=oai_dc&identifier=oai:motionwave:take:99");
  EXPECT_EQ(missing.texts("//oai:error/@code"), std::vector<std::string>{"idDoesNotExist"});
}

TEST_F(OaiEndpointTest, SetsSelectADanceOrAGenre) {
  const Xml sets = get("verb=ListSets");
  const std::vector<std::string> specs = sets.texts("//oai:set/oai:setSpec");
  EXPECT_EQ(std::set<std::string>(specs.begin(), specs.end()),
            (std::set<std::string>{"dance:1", "dance:2", "genre:modern_dance"}));
  const Xml dance = get("verb=ListIdentifiers&metadataPrefix=oai_dc&set=dance:1");
  const std::vector<std::string> ids = dance.texts("//oai:header/oai:identifier");
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()),
            (std::set<std::string>{"oai:motionwave:take:1", "oai:motionwave:take:2", "oai:motionwave:dance:1"}));
  const Xml genre = get("verb=ListIdentifiers&metadataPrefix=oai_dc&set=genre:modern_dance");
  EXPECT_EQ(genre.count("//oai:header"), 3u);
}

TEST_F(OaiEndpointTest, FromAndUntilSelectByChangeDate) {
  const Xml future = get("verb=ListIdentifiers&metadataPrefix=oai_dc&from=2999-01-01");
  EXPECT_EQ(future.texts("//oai:error/@code"), std::vector<std::string>{"noRecordsMatch"});
  const Xml past = get("verb=ListIdentifiers&metadataPrefix=oai_dc&until=2000-01-01");
  EXPECT_EQ(past.texts("//oai:error/@code"), std::vector<std::string>{"noRecordsMatch"});
  const Xml all = get("verb=ListIdentifiers&metadataPrefix=oai_dc&from=2000-01-01&until=2999-01-01");
  EXPECT_EQ(all.count("//oai:header"), 6u);
}

TEST_F(OaiEndpointTest, APostedFormIsAnsweredAsTheSameGet) {
  const HttpReply posted = http_request(suite_.port(), "POST", "/oai",
                                        "verb=GetRecord&metadataPrefix=oai_dc&identifier=oai%3Amotionwave%3Atake%3A1",
                                        {{"Content-Type", "application/x-www-form-urlencoded"}});
  ASSERT_EQ(posted.status, 200) << posted.body.substr(0, 300);
  const Xml xml(posted.body);
  ASSERT_TRUE(xml.ok());
  EXPECT_EQ(xml.text("//oai:metadata/oai_dc:dc/dc:title"), "Modern study: take 1 (005_02.bvh)");
  EXPECT_EQ(xml.texts("/oai:OAI-PMH/oai:request/@verb"), std::vector<std::string>{"GetRecord"});
}

TEST_F(OaiEndpointTest, ProtocolErrorsAreRepliedInXml) {
  EXPECT_EQ(get("verb=Dance").texts("//oai:error/@code"), std::vector<std::string>{"badVerb"});
  EXPECT_EQ(get("verb=ListRecords&metadataPrefix=mods").texts("//oai:error/@code"),
            std::vector<std::string>{"cannotDisseminateFormat"});
  EXPECT_EQ(get("verb=ListRecords&resumptionToken=nonsense").texts("//oai:error/@code"),
            std::vector<std::string>{"badResumptionToken"});
}

}  // namespace
}  // namespace mw::testing
