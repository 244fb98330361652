// The OAI-PMH engine (view/oai.h) against an in-memory repository: every reply is parsed with libxml2 and read
// with XPath, so the tests check the protocol's structure (namespaces, required children, attributes), never the
// reply's spelling. Harvests follow resumption tokens as a harvester would, including while records are added.
#include "view/oai.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <regex>
#include <tuple>

#include "view/oai_xml.h"

namespace mw::testing {
namespace {

namespace oai = view::oai;
using oai::ListQuery;
using oai::Record;
using Arguments = std::vector<std::pair<std::string, std::string>>;

constexpr const char* kBaseUrl = "http://archive.example.org/oai";
constexpr const char* kNow = "2026-12-25T10:00:00Z";

// The catalogue as a list, filtered as the adapter over the library will: inclusive dates at seconds, a set
// with its descendants.
class MemoryRepository : public oai::Repository {
 public:
  oai::RepositoryInfo repository_info{"MotionWave test archive", kBaseUrl, "archivist@example.org",
                                      "2020-01-01T00:00:00Z"};
  std::vector<oai::Set> set_list;
  std::vector<Record> record_list;
  bool fail = false;  // every call returns an error

  Result<oai::RepositoryInfo> info() const override {
    if (fail) return Error{"cannot open /srv/secret/library.db"};
    return repository_info;
  }
  Result<std::vector<oai::Set>> sets() const override { return set_list; }
  Result<std::vector<Record>> records(const ListQuery& query) const override {
    std::vector<Record> out;
    for (const Record& record : record_list) {
      if (query.from && record.datestamp < *query.from) continue;
      if (query.until && record.datestamp > *query.until) continue;
      if (query.set && !in_set(record, *query.set)) continue;
      out.push_back(record);
    }
    std::sort(out.begin(), out.end(), [](const Record& a, const Record& b) {
      return std::tie(a.datestamp, a.identifier) < std::tie(b.datestamp, b.identifier);
    });
    return out;
  }
  Result<std::optional<Record>> record(std::string_view identifier) const override {
    for (const Record& record : record_list) {
      if (record.identifier == identifier) return std::optional<Record>(record);
    }
    return std::optional<Record>();
  }

 private:
  static bool in_set(const Record& record, const std::string& spec) {
    return std::any_of(record.sets.begin(), record.sets.end(),
                       [&](const std::string& s) { return s == spec || s.rfind(spec + ":", 0) == 0; });
  }
};

// "2024-03-01T00:00:00Z" plus `seconds` (under a day).
std::string time_of_day(const std::string& day, int seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%sT%02d:%02d:%02dZ", day.c_str(), seconds / 3600, seconds / 60 % 60, seconds % 60);
  return text;
}

Record take_record(int id, std::string datestamp, std::vector<std::string> sets = {}) {
  Record record;
  record.identifier = "oai:motionwave:take:" + std::to_string(id);
  record.datestamp = std::move(datestamp);
  record.sets = std::move(sets);
  record.dc = {{"title", "take " + std::to_string(id)}, {"type", "Dataset"}};
  return record;
}

// `count` takes on 2024-03-01, seven to a second: page boundaries fall inside runs of equal datestamps, where
// only the identifier orders records.
void add_takes(MemoryRepository& repository, int first_id, int count, int first_second) {
  for (int k = 0; k < count; ++k) {
    repository.record_list.push_back(take_record(first_id + k, time_of_day("2024-03-01", first_second + k / 7)));
  }
}

// The (datestamp, identifier) order a harvest must follow.
std::vector<std::string> expected_order(const MemoryRepository& repository) {
  std::vector<std::string> out;
  const Result<std::vector<Record>> records = repository.records({});
  for (const Record& record : *records) out.push_back(record.identifier);
  return out;
}

// What every reply must be: an OAI-PMH root in the protocol's namespace with its schemaLocation, the injected
// responseDate, then <request> with the base URL, then the verb's element or errors. Returns the parsed reply.
std::unique_ptr<Xml> checked_reply(const oai::Reply& reply) {
  EXPECT_EQ(reply.status, 200);
  auto xml = std::make_unique<Xml>(reply.body);
  EXPECT_TRUE(xml->ok()) << reply.body;
  if (!xml->ok()) return xml;
  const xmlNode* root = xml->root();
  EXPECT_STREQ(reinterpret_cast<const char*>(root->name), "OAI-PMH");
  EXPECT_TRUE(root->ns != nullptr && std::string(reinterpret_cast<const char*>(root->ns->href)) == kOai);
  EXPECT_EQ(xml->text("/oai:OAI-PMH/@xsi:schemaLocation"),
            std::string(kOai) + " http://www.openarchives.org/OAI/2.0/OAI-PMH.xsd");
  const std::string date = xml->text("/oai:OAI-PMH/oai:responseDate");
  EXPECT_TRUE(std::regex_match(date, std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)"))) << date;
  EXPECT_EQ(date, kNow);
  EXPECT_EQ(xml->text("/oai:OAI-PMH/oai:request"), kBaseUrl);
  const std::vector<std::string> children = xml->child_names("/oai:OAI-PMH");
  EXPECT_GE(children.size(), 3u);
  if (children.size() >= 3) {
    EXPECT_EQ(children[0], "responseDate");
    EXPECT_EQ(children[1], "request");
    const bool errors = std::all_of(children.begin() + 2, children.end(), [](auto& c) { return c == "error"; });
    EXPECT_TRUE(errors || children.size() == 3) << "one verb element or only errors after <request>";
  }
  return xml;
}

std::unique_ptr<Xml> ask(const oai::Repository& repository, const Arguments& arguments, oai::Options options = {}) {
  return checked_reply(oai::respond(repository, arguments, kNow, options));
}

// The codes of the reply's errors; none for an answered request.
std::vector<std::string> error_codes(const Xml& xml) { return xml.texts("/oai:OAI-PMH/oai:error/@code"); }

// A protocol error of the one `code`: the reply has errors only, and <request> has no attributes exactly when
// the code is badVerb or badArgument.
void expect_error(const Xml& xml, const std::string& code) {
  const std::vector<std::string> codes = error_codes(xml);
  ASSERT_FALSE(codes.empty()) << "no error, expected " << code;
  for (const std::string& c : codes) EXPECT_EQ(c, code);
  EXPECT_FALSE(xml.text("/oai:OAI-PMH/oai:error[1]").empty()) << "an error says why";
  const bool bare = code == "badVerb" || code == "badArgument";
  EXPECT_EQ(xml.attributes("/oai:OAI-PMH/oai:request").empty(), bare);
}

// A repository of 1,000 takes; the second of a take's seven equal datestamps ends page one (page_size 100).
class OaiHarvestTest : public ::testing::Test {
 protected:
  void SetUp() override { add_takes(repository_, 1, 1000, 0); }
  MemoryRepository repository_;
};

struct Harvest {
  std::vector<std::string> identifiers;
  std::vector<std::string> cursors, sizes;  // of each page's resumptionToken ("" when it has none)
  std::vector<std::string> tokens;          // each page's token text
  size_t pages = 0;
};

// Follows resumption tokens from the first request to the list's end, as a harvester does; `between(page)` runs
// after each page (1-based). Checks each page's shape on the way.
Harvest harvest(const oai::Repository& repository, const std::string& verb, const oai::Options& options,
                const std::function<void(size_t)>& between = {}) {
  Harvest out;
  Arguments arguments = {{"verb", verb}, {"metadataPrefix", "oai_dc"}};
  const std::string items = verb == "ListRecords" ? "/oai:OAI-PMH/oai:ListRecords/oai:record/oai:header"
                                                  : "/oai:OAI-PMH/oai:ListIdentifiers/oai:header";
  while (out.pages < 1000) {
    const std::unique_ptr<Xml> xml = ask(repository, arguments, options);
    EXPECT_TRUE(error_codes(*xml).empty()) << "page " << out.pages + 1;
    EXPECT_EQ(xml->attributes("/oai:OAI-PMH/oai:request"),
              (std::map<std::string, std::string>(arguments.begin(), arguments.end())));
    ++out.pages;
    for (const std::string& id : xml->texts(items + "/oai:identifier")) out.identifiers.push_back(id);
    // Headers alone, or whole records each with its Dublin Core.
    const size_t records = xml->count("//oai:record");
    EXPECT_EQ(records, verb == "ListRecords" ? xml->count(items) : 0u);
    EXPECT_EQ(xml->count("//oai:record/oai:metadata/oai_dc:dc/dc:title"), records);
    const std::string token_path = "/oai:OAI-PMH/oai:" + verb + "/oai:resumptionToken";
    if (xml->count(token_path) == 0) break;
    const std::map<std::string, std::string> attributes = xml->attributes(token_path);
    out.cursors.push_back(attributes.count("cursor") ? attributes.at("cursor") : "");
    out.sizes.push_back(attributes.count("completeListSize") ? attributes.at("completeListSize") : "");
    out.tokens.push_back(xml->text(token_path));
    if (between) between(out.pages);
    if (out.tokens.back().empty()) break;
    arguments = {{"verb", verb}, {"resumptionToken", out.tokens.back()}};
  }
  return out;
}

void expect_complete_harvest(const Harvest& got, const std::vector<std::string>& expected) {
  EXPECT_EQ(got.identifiers, expected);  // each record once, in (datestamp, identifier) order
  ASSERT_EQ(got.pages, 10u);
  ASSERT_EQ(got.tokens.size(), 10u) << "every page of a resumed list ends with a resumptionToken";
  for (size_t page = 0; page < got.pages; ++page) {
    EXPECT_EQ(got.cursors[page], std::to_string(100 * page)) << "page " << page + 1;
    EXPECT_EQ(got.sizes[page], "1000") << "page " << page + 1;
    EXPECT_EQ(got.tokens[page].empty(), page + 1 == got.pages) << "only the last page's token is empty";
  }
}

TEST_F(OaiHarvestTest, ListRecordsFollowsTokensOverAThousandRecords) {
  const Harvest got = harvest(repository_, "ListRecords", {100});
  expect_complete_harvest(got, expected_order(repository_));
  // Tokens go into a query string as they are.
  for (const std::string& token : got.tokens) EXPECT_TRUE(std::regex_match(token, std::regex("[A-Za-z0-9_-]*")));
}

TEST_F(OaiHarvestTest, ListIdentifiersFollowsTokensOverAThousandRecords) {
  expect_complete_harvest(harvest(repository_, "ListIdentifiers", {100}), expected_order(repository_));
}

TEST_F(OaiHarvestTest, AResentTokenGivesTheSamePageAgain) {
  const Harvest first = harvest(repository_, "ListRecords", {100});
  ASSERT_GE(first.tokens.size(), 4u);
  // The harvester lost page 4's reply and asks again with page 3's token, twice.
  const Arguments again = {{"verb", "ListRecords"}, {"resumptionToken", first.tokens[2]}};
  const std::unique_ptr<Xml> a = ask(repository_, again);
  const std::unique_ptr<Xml> b = ask(repository_, again);
  const std::string ids = "/oai:OAI-PMH/oai:ListRecords/oai:record/oai:header/oai:identifier";
  const std::vector<std::string> expected(first.identifiers.begin() + 300, first.identifiers.begin() + 400);
  EXPECT_EQ(a->texts(ids), expected);
  EXPECT_EQ(b->texts(ids), expected);
  const std::string token = "/oai:OAI-PMH/oai:ListRecords/oai:resumptionToken";
  EXPECT_EQ(a->text(token), first.tokens[3]);
  EXPECT_EQ(a->attributes(token).at("cursor"), "300");
}

TEST_F(OaiHarvestTest, RecordsAddedDuringAHarvestComeAtItsEndOnce) {
  const std::vector<std::string> old_order = expected_order(repository_);
  // After page 5, 50 takes are imported (later datestamps), and one more sharing the last old datestamp.
  const Harvest got = harvest(repository_, "ListRecords", {100}, [&](size_t page) {
    if (page != 5) return;
    add_takes(repository_, 2001, 50, 3600);
    repository_.record_list.push_back(take_record(3000, repository_.record_list[999].datestamp));
  });
  // Every old record once and in its order, and the new ones where the order puts them: take:3000 among the
  // last second's takes (its identifier sorts between theirs), the 50 after them.
  const std::vector<std::string> expected = expected_order(repository_);
  EXPECT_EQ(got.identifiers, expected);
  std::vector<std::string> old_ones;
  std::copy_if(
      got.identifiers.begin(), got.identifiers.end(), std::back_inserter(old_ones),
      [&](const std::string& id) { return std::find(old_order.begin(), old_order.end(), id) != old_order.end(); });
  EXPECT_EQ(old_ones, old_order);
  EXPECT_EQ(got.identifiers.size(), 1051u);
  ASSERT_EQ(got.pages, 11u);
  ASSERT_EQ(got.tokens.size(), 11u);
  EXPECT_EQ(got.sizes[4], "1000");
  EXPECT_EQ(got.sizes[5], "1051");  // counted once they are to be sent
  EXPECT_EQ(got.cursors[10], "1000");
  EXPECT_TRUE(got.tokens.back().empty());
}

TEST_F(OaiHarvestTest, ARecordChangedDuringAHarvestIsSentAtItsNewDatestamp) {
  // After page 2, a take already sent (take:1) and one not yet sent (take:500) are edited: each gets a new
  // datestamp and so a new place at the list's end, where the harvest meets it (again, for take:1).
  const Harvest got = harvest(repository_, "ListIdentifiers", {100}, [&](size_t page) {
    if (page != 2) return;
    repository_.record_list[0].datestamp = "2024-03-02T00:00:00Z";
    repository_.record_list[499].datestamp = "2024-03-02T00:00:01Z";
  });
  const auto sent = [&](const std::string& id) {
    return std::count(got.identifiers.begin(), got.identifiers.end(), id);
  };
  EXPECT_EQ(sent("oai:motionwave:take:1"), 2);
  EXPECT_EQ(sent("oai:motionwave:take:500"), 1);
  ASSERT_GE(got.identifiers.size(), 2u);
  EXPECT_EQ(got.identifiers[got.identifiers.size() - 2], "oai:motionwave:take:1");
  EXPECT_EQ(got.identifiers.back(), "oai:motionwave:take:500");
  EXPECT_EQ(got.identifiers.size(), 1001u);
  std::vector<std::string> unique = got.identifiers;
  std::sort(unique.begin(), unique.end());
  EXPECT_EQ(std::unique(unique.begin(), unique.end()) - unique.begin(), 1000) << "no record skipped";
}

TEST_F(OaiHarvestTest, APageSizeBelowOneIsOne) {
  const std::unique_ptr<Xml> xml = ask(repository_, {{"verb", "ListIdentifiers"}, {"metadataPrefix", "oai_dc"}}, {0});
  EXPECT_EQ(xml->count("//oai:header"), 1u);
  EXPECT_EQ(xml->attributes("//oai:resumptionToken").at("completeListSize"), "1000");
}

TEST_F(OaiHarvestTest, AListThatFitsOnePageHasNoToken) {
  const std::unique_ptr<Xml> xml =
      ask(repository_, {{"verb", "ListIdentifiers"}, {"metadataPrefix", "oai_dc"}}, {2000});
  EXPECT_EQ(xml->count("//oai:header"), 1000u);
  EXPECT_EQ(xml->count("//oai:resumptionToken"), 0u);
}

TEST_F(OaiHarvestTest, ATokenKeepsTheQueryItContinues) {
  // 300 takes from 2024-03-01T00:00:00Z, seven a second: from 00:00:10 to 00:00:30 inclusive is 21 seconds.
  const Arguments first = {{"verb", "ListIdentifiers"},
                           {"metadataPrefix", "oai_dc"},
                           {"from", "2024-03-01T00:00:10Z"},
                           {"until", "2024-03-01T00:00:30Z"}};
  const std::unique_ptr<Xml> page1 = ask(repository_, first, {100});
  const std::string token = "/oai:OAI-PMH/oai:ListIdentifiers/oai:resumptionToken";
  EXPECT_EQ(page1->attributes(token).at("completeListSize"), std::to_string(21 * 7));
  const std::unique_ptr<Xml> page2 =
      ask(repository_, {{"verb", "ListIdentifiers"}, {"resumptionToken", page1->text(token)}}, {100});
  const std::vector<std::string> dates = page2->texts("//oai:header/oai:datestamp");
  ASSERT_EQ(dates.size(), 47u);
  EXPECT_EQ(dates.back(), "2024-03-01T00:00:30Z");
  EXPECT_EQ(page2->text(token), "");
}

TEST_F(OaiHarvestTest, ATokenIsForItsOwnVerb) {
  const std::unique_ptr<Xml> page1 = ask(repository_, {{"verb", "ListIdentifiers"}, {"metadataPrefix", "oai_dc"}});
  const std::string token = page1->text("//oai:resumptionToken");
  expect_error(*ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", token}}), "badResumptionToken");
  expect_error(*ask(repository_, {{"verb", "ListSets"}, {"resumptionToken", token}}), "badResumptionToken");
}

TEST_F(OaiHarvestTest, GarbageAndTamperedTokensAreBadResumptionToken) {
  for (const std::string garbage : {"x", "abc!", "0", "AAAAAAAAAAAAAAAAAAAA", "not a token at all"}) {
    const std::unique_ptr<Xml> xml = ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", garbage}});
    expect_error(*xml, "badResumptionToken");
    // Not badArgument: <request> echoes the token.
    EXPECT_EQ(xml->text("/oai:OAI-PMH/oai:request/@resumptionToken"), garbage);
  }
  const std::unique_ptr<Xml> page1 = ask(repository_, {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}});
  const std::string token = page1->text("//oai:resumptionToken");
  ASSERT_FALSE(token.empty());
  // Every single-character edit, the token cut short, or with a character more.
  for (size_t at = 0; at < token.size(); ++at) {
    std::string tampered = token;
    tampered[at] = tampered[at] == 'A' ? 'B' : 'A';
    expect_error(*ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", tampered}}), "badResumptionToken");
  }
  expect_error(*ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", token.substr(0, token.size() - 1)}}),
               "badResumptionToken");
  expect_error(*ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", token + "A"}}), "badResumptionToken");
}

TEST_F(OaiHarvestTest, ATokenWithNothingLeftAfterItIsStale) {
  const std::unique_ptr<Xml> page1 = ask(repository_, {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}});
  const std::string token = page1->text("//oai:resumptionToken");
  repository_.record_list.resize(50);  // purged: nothing after the first page's last record
  expect_error(*ask(repository_, {{"verb", "ListRecords"}, {"resumptionToken", token}}), "badResumptionToken");
}

// A small repository: three takes a day apart, a set tree, a deleted take.
class OaiRepositoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    repository_.set_list = {{"dance", "Dances"}, {"dance:12", "Giselle, Act II"}, {"performer", "Performers"}};
    repository_.record_list = {
        take_record(1, "2024-03-01T00:00:00Z", {"dance:12"}),
        take_record(2, "2024-03-02T23:59:59Z", {"dance:12", "performer"}),
        take_record(3, "2024-03-03T00:00:00Z", {"performer"}),
    };
    Record& first = repository_.record_list[0];
    first.dc = {{"title", "Giselle, Act II, take 1"},
                {"creator", "Jean Coralli"},
                {"creator", "Jules Perrot"},
                {"date", "2024-02-28"},
                {"format", "text/x-bvh"},
                {"rights", "CC BY 4.0"}};
    Record deleted = take_record(4, "2024-03-02T12:00:00Z", {"dance:12"});
    deleted.deleted = true;
    deleted.dc.clear();
    repository_.record_list.push_back(deleted);
  }
  std::unique_ptr<Xml> list(const std::string& verb, Arguments more = {}) {
    Arguments arguments = {{"verb", verb}, {"metadataPrefix", "oai_dc"}};
    arguments.insert(arguments.end(), more.begin(), more.end());
    return ask(repository_, arguments);
  }
  std::vector<std::string> listed(Arguments more) {
    return list("ListIdentifiers", std::move(more))->texts("//oai:header/oai:identifier");
  }
  MemoryRepository repository_;
};

std::string take(int id) { return "oai:motionwave:take:" + std::to_string(id); }

TEST_F(OaiRepositoryTest, IdentifyDescribesTheRepository) {
  const std::unique_ptr<Xml> xml = ask(repository_, {{"verb", "Identify"}});
  EXPECT_TRUE(error_codes(*xml).empty());
  EXPECT_EQ(xml->attributes("/oai:OAI-PMH/oai:request"), (std::map<std::string, std::string>{{"verb", "Identify"}}));
  // The schema's order of Identify's children.
  EXPECT_EQ(xml->child_names("/oai:OAI-PMH/oai:Identify"),
            (std::vector<std::string>{"repositoryName", "baseURL", "protocolVersion", "adminEmail", "earliestDatestamp",
                                      "deletedRecord", "granularity"}));
  const std::string at = "/oai:OAI-PMH/oai:Identify/oai:";
  EXPECT_EQ(xml->text(at + "repositoryName"), "MotionWave test archive");
  EXPECT_EQ(xml->text(at + "baseURL"), kBaseUrl);
  EXPECT_EQ(xml->text(at + "protocolVersion"), "2.0");
  EXPECT_EQ(xml->text(at + "adminEmail"), "archivist@example.org");
  EXPECT_EQ(xml->text(at + "earliestDatestamp"), "2020-01-01T00:00:00Z");
  EXPECT_EQ(xml->text(at + "deletedRecord"), "persistent");
  EXPECT_EQ(xml->text(at + "granularity"), "YYYY-MM-DDThh:mm:ssZ");
}

TEST_F(OaiRepositoryTest, ListMetadataFormatsOffersOaiDc) {
  for (const Arguments& arguments :
       {Arguments{{"verb", "ListMetadataFormats"}}, Arguments{{"verb", "ListMetadataFormats"}, {"identifier", take(2)}},
        Arguments{{"verb", "ListMetadataFormats"}, {"identifier", take(4)}}}) {
    const std::unique_ptr<Xml> xml = ask(repository_, arguments);
    EXPECT_TRUE(error_codes(*xml).empty());
    const std::string format = "/oai:OAI-PMH/oai:ListMetadataFormats/oai:metadataFormat";
    ASSERT_EQ(xml->count(format), 1u);
    EXPECT_EQ(xml->child_names(format), (std::vector<std::string>{"metadataPrefix", "schema", "metadataNamespace"}));
    EXPECT_EQ(xml->text(format + "/oai:metadataPrefix"), "oai_dc");
    EXPECT_EQ(xml->text(format + "/oai:schema"), "http://www.openarchives.org/OAI/2.0/oai_dc.xsd");
    EXPECT_EQ(xml->text(format + "/oai:metadataNamespace"), kOaiDc);
  }
}

TEST_F(OaiRepositoryTest, ListMetadataFormatsOfAnUnknownIdentifierIsIdDoesNotExist) {
  const std::unique_ptr<Xml> xml = ask(repository_, {{"verb", "ListMetadataFormats"}, {"identifier", take(99)}});
  expect_error(*xml, "idDoesNotExist");
  EXPECT_EQ(xml->text("/oai:OAI-PMH/oai:request/@identifier"), take(99));
  EXPECT_EQ(xml->count("//oai:ListMetadataFormats"), 0u);
}

TEST_F(OaiRepositoryTest, ListSetsListsEverySet) {
  const std::unique_ptr<Xml> xml = ask(repository_, {{"verb", "ListSets"}});
  EXPECT_TRUE(error_codes(*xml).empty());
  const std::string sets = "/oai:OAI-PMH/oai:ListSets/oai:set";
  EXPECT_EQ(xml->child_names(sets),
            (std::vector<std::string>{"setSpec", "setName", "setSpec", "setName", "setSpec", "setName"}));
  EXPECT_EQ(xml->texts(sets + "/oai:setSpec"), (std::vector<std::string>{"dance", "dance:12", "performer"}));
  EXPECT_EQ(xml->texts(sets + "/oai:setName"), (std::vector<std::string>{"Dances", "Giselle, Act II", "Performers"}));
  EXPECT_EQ(xml->count("//oai:resumptionToken"), 0u);
}

TEST_F(OaiRepositoryTest, ListSetsPagesWithTokens) {
  for (int k = 0; k < 7; ++k)
    repository_.set_list.push_back({"genre:" + std::to_string(k), "Genre " + std::to_string(k)});
  std::vector<std::string> specs;
  Arguments arguments = {{"verb", "ListSets"}};
  for (int page = 0; page < 10; ++page) {
    const std::unique_ptr<Xml> xml = ask(repository_, arguments, {4});
    for (const std::string& spec : xml->texts("//oai:set/oai:setSpec")) specs.push_back(spec);
    const std::map<std::string, std::string> token = xml->attributes("//oai:ListSets/oai:resumptionToken");
    EXPECT_EQ(token.at("cursor"), std::to_string(4 * page));
    EXPECT_EQ(token.at("completeListSize"), "10");
    const std::string next = xml->text("//oai:ListSets/oai:resumptionToken");
    if (next.empty()) break;
    arguments = {{"verb", "ListSets"}, {"resumptionToken", next}};
  }
  std::vector<std::string> expected = {"dance", "dance:12"};
  for (int k = 0; k < 7; ++k) expected.push_back("genre:" + std::to_string(k));
  expected.push_back("performer");
  EXPECT_EQ(specs, expected);
}

TEST_F(OaiRepositoryTest, WithoutSetsListSetsIsNoSetHierarchy) {
  repository_.set_list.clear();
  expect_error(*ask(repository_, {{"verb", "ListSets"}}), "noSetHierarchy");
  expect_error(*list("ListRecords", {{"set", "dance"}}), "noSetHierarchy");
}

TEST_F(OaiRepositoryTest, SetSelectsItsRecordsAndSubsets) {
  EXPECT_EQ(listed({{"set", "performer"}}), (std::vector<std::string>{take(2), take(3)}));
  EXPECT_EQ(listed({{"set", "dance"}}), (std::vector<std::string>{take(1), take(4), take(2)}));
  const std::unique_ptr<Xml> xml = list("ListRecords", {{"set", "dance:12"}});
  EXPECT_EQ(xml->texts("//oai:record[oai:header/oai:identifier='" + take(2) + "']/oai:header/oai:setSpec"),
            (std::vector<std::string>{"dance:12", "performer"}));
  expect_error(*list("ListRecords", {{"set", "nosuchset"}}), "noRecordsMatch");
}

TEST_F(OaiRepositoryTest, DayGranularityUntilCoversTheWholeDay) {
  EXPECT_EQ(listed({{"until", "2024-03-02"}}), (std::vector<std::string>{take(1), take(4), take(2)}));
  EXPECT_EQ(listed({{"from", "2024-03-02"}}), (std::vector<std::string>{take(4), take(2), take(3)}));
  EXPECT_EQ(listed({{"from", "2024-03-02"}, {"until", "2024-03-02"}}), (std::vector<std::string>{take(4), take(2)}));
  EXPECT_EQ(listed({{"from", "2024-03-03"}, {"until", "2030-01-01"}}), (std::vector<std::string>{take(3)}));
  expect_error(*list("ListIdentifiers", {{"until", "2024-02-29"}}), "noRecordsMatch");
}

TEST_F(OaiRepositoryTest, SecondsGranularityBoundsAreInclusive) {
  EXPECT_EQ(listed({{"from", "2024-03-02T23:59:59Z"}}), (std::vector<std::string>{take(2), take(3)}));
  EXPECT_EQ(listed({{"until", "2024-03-02T23:59:58Z"}}), (std::vector<std::string>{take(1), take(4)}));
  EXPECT_EQ(listed({{"from", "2024-03-02T12:00:00Z"}, {"until", "2024-03-02T12:00:00Z"}}),
            (std::vector<std::string>{take(4)}));
  expect_error(*list("ListIdentifiers", {{"from", "2024-03-03T00:00:01Z"}}), "noRecordsMatch");
}

TEST_F(OaiRepositoryTest, ADeletedRecordHasAStatusAndNoMetadata) {
  const std::string record = "/oai:OAI-PMH/oai:GetRecord/oai:record";
  const std::unique_ptr<Xml> got =
      ask(repository_, {{"verb", "GetRecord"}, {"identifier", take(4)}, {"metadataPrefix", "oai_dc"}});
  EXPECT_TRUE(error_codes(*got).empty());
  EXPECT_EQ(got->text(record + "/oai:header/@status"), "deleted");
  EXPECT_EQ(got->child_names(record), (std::vector<std::string>{"header"}));
  const std::unique_ptr<Xml> all = list("ListRecords");
  EXPECT_EQ(all->texts("//oai:record[oai:header/@status='deleted']/oai:header/oai:identifier"),
            (std::vector<std::string>{take(4)}));
  EXPECT_EQ(all->count("//oai:record[oai:header/@status='deleted']/oai:metadata"), 0u);
  EXPECT_EQ(all->count("//oai:record[not(oai:header/@status)]/oai:metadata/oai_dc:dc"), 3u);
  EXPECT_EQ(list("ListIdentifiers")->texts("//oai:header[@status='deleted']/oai:identifier"),
            (std::vector<std::string>{take(4)}));
}

TEST_F(OaiRepositoryTest, GetRecordGivesHeaderAndDublinCore) {
  const std::unique_ptr<Xml> xml =
      ask(repository_, {{"verb", "GetRecord"}, {"identifier", take(1)}, {"metadataPrefix", "oai_dc"}});
  EXPECT_TRUE(error_codes(*xml).empty());
  EXPECT_EQ(xml->attributes("/oai:OAI-PMH/oai:request"),
            (std::map<std::string, std::string>{
                {"verb", "GetRecord"}, {"identifier", take(1)}, {"metadataPrefix", "oai_dc"}}));
  const std::string record = "/oai:OAI-PMH/oai:GetRecord/oai:record";
  EXPECT_EQ(xml->child_names(record), (std::vector<std::string>{"header", "metadata"}));
  EXPECT_EQ(xml->child_names(record + "/oai:header"), (std::vector<std::string>{"identifier", "datestamp", "setSpec"}));
  EXPECT_EQ(xml->text(record + "/oai:header/oai:identifier"), take(1));
  EXPECT_EQ(xml->text(record + "/oai:header/oai:datestamp"), "2024-03-01T00:00:00Z");
  EXPECT_EQ(xml->text(record + "/oai:header/oai:setSpec"), "dance:12");
  const std::string dc = record + "/oai:metadata/oai_dc:dc";
  EXPECT_EQ(xml->text(dc + "/@xsi:schemaLocation"),
            std::string(kOaiDc) + " http://www.openarchives.org/OAI/2.0/oai_dc.xsd");
  EXPECT_EQ(xml->child_names(dc),
            (std::vector<std::string>{"title", "creator", "creator", "date", "format", "rights"}));
  EXPECT_EQ(xml->count(dc + "/dc:*"), 6u);  // each in the dc namespace
  EXPECT_EQ(xml->texts(dc + "/dc:creator"), (std::vector<std::string>{"Jean Coralli", "Jules Perrot"}));
}

TEST_F(OaiRepositoryTest, GetRecordOfAnUnknownIdentifierIsIdDoesNotExist) {
  const std::unique_ptr<Xml> xml =
      ask(repository_, {{"verb", "GetRecord"}, {"identifier", take(99)}, {"metadataPrefix", "oai_dc"}});
  expect_error(*xml, "idDoesNotExist");
  EXPECT_EQ(xml->count("//oai:GetRecord"), 0u);
}

TEST_F(OaiRepositoryTest, AnotherMetadataPrefixIsCannotDisseminateFormat) {
  for (const Arguments& arguments :
       {Arguments{{"verb", "ListRecords"}, {"metadataPrefix", "marc21"}},
        Arguments{{"verb", "ListIdentifiers"}, {"metadataPrefix", "oai_datacite"}},
        Arguments{{"verb", "GetRecord"}, {"identifier", take(1)}, {"metadataPrefix", "mods"}}}) {
    const std::unique_ptr<Xml> xml = ask(repository_, arguments);
    expect_error(*xml, "cannotDisseminateFormat");
    EXPECT_EQ(xml->attributes("/oai:OAI-PMH/oai:request").size(), arguments.size());
  }
}

TEST_F(OaiRepositoryTest, MissingRepeatedOrUnknownVerbIsBadVerb) {
  for (const Arguments& arguments :
       {Arguments{}, Arguments{{"metadataPrefix", "oai_dc"}}, Arguments{{"verb", "ListAll"}}, Arguments{{"verb", ""}},
        Arguments{{"verb", "identify"}}, Arguments{{"verb", "Identify"}, {"verb", "Identify"}},
        Arguments{{"verb", "Identify"}, {"verb", "ListSets"}}}) {
    const std::unique_ptr<Xml> xml = ask(repository_, arguments);
    expect_error(*xml, "badVerb");
    EXPECT_EQ(xml->count("/oai:OAI-PMH/oai:request/@*"), 0u);
  }
}

TEST_F(OaiRepositoryTest, IllegalMissingOrRepeatedArgumentsAreBadArgument) {
  const std::vector<Arguments> cases = {
      {{"verb", "ListRecords"}},                              // no metadataPrefix
      {{"verb", "ListIdentifiers"}, {"set", "dance"}},        // no metadataPrefix
      {{"verb", "GetRecord"}, {"identifier", take(1)}},       // no metadataPrefix
      {{"verb", "GetRecord"}, {"metadataPrefix", "oai_dc"}},  // no identifier
      {{"verb", "Identify"}, {"metadataPrefix", "oai_dc"}},   // Identify takes none
      {{"verb", "ListSets"}, {"set", "dance"}},               // not an argument of ListSets
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}, {"identifier", take(1)}},
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}, {"foo", "bar"}},
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}, {"metadataPrefix", "oai_dc"}},
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}, {"set", "dance"}, {"set", "performer"}},
      {{"verb", "GetRecord"}, {"identifier", take(1)}, {"identifier", take(2)}, {"metadataPrefix", "oai_dc"}},
      {{"verb", "ListRecords"}, {"metadataPrefix", ""}},                              // empty value
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai dc"}},                        // not a metadataPrefix
      {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}, {"set", "dance::12"}},  // not a setSpec
  };
  for (const Arguments& arguments : cases) {
    const std::unique_ptr<Xml> xml = ask(repository_, arguments);
    expect_error(*xml, "badArgument");
    EXPECT_EQ(xml->count("//oai:ListRecords | //oai:GetRecord | //oai:Identify | //oai:ListSets"), 0u);
  }
}

TEST_F(OaiRepositoryTest, BadDatesAreBadArgument) {
  const std::vector<Arguments> dates = {
      {{"from", "yesterday"}},
      {{"from", "2024-13-01"}},
      {{"until", "2023-02-29"}},  // not a leap year
      {{"from", "2024-03-01T24:00:00Z"}},
      {{"from", "2024-03-01T12:00:00"}},        // no Z
      {{"from", "2024-03-01T12:00Z"}},          // minutes granularity is not offered
      {{"from", "2024-03-01T12:00:00+01:00"}},  // UTC only
      {{"until", "2024-3-1"}},
      {{"from", "2024-03-01"}, {"until", "2024-03-02T00:00:00Z"}},  // mixed granularities
      {{"from", "2024-03-02T00:00:00Z"}, {"until", "2024-03-03"}},  // mixed granularities
      {{"from", "2024-03-02"}, {"until", "2024-03-01"}},            // from after until
      {{"from", "2024-03-01T00:00:01Z"}, {"until", "2024-03-01T00:00:00Z"}},
  };
  for (const Arguments& more : dates) {
    expect_error(*list("ListRecords", more), "badArgument");
    expect_error(*list("ListIdentifiers", more), "badArgument");
  }
  // A real leap day is a date: the list is merely empty.
  expect_error(*list("ListIdentifiers", {{"from", "2024-02-29"}, {"until", "2024-02-29"}}), "noRecordsMatch");
}

TEST_F(OaiRepositoryTest, ATokenWithAnyOtherArgumentIsBadArgument) {
  MemoryRepository big;
  add_takes(big, 1, 30, 0);
  const std::unique_ptr<Xml> page1 = ask(big, {{"verb", "ListRecords"}, {"metadataPrefix", "oai_dc"}}, {10});
  const std::string token = page1->text("//oai:resumptionToken");
  ASSERT_FALSE(token.empty());
  for (const std::pair<std::string, std::string>& extra :
       {std::pair<std::string, std::string>{"metadataPrefix", "oai_dc"},
        {"from", "2024-03-01"},
        {"set", "dance"},
        {"until", "2030-01-01"}}) {
    expect_error(*ask(big, {{"verb", "ListRecords"}, {"resumptionToken", token}, extra}, {10}), "badArgument");
  }
  expect_error(*ask(big, {{"verb", "GetRecord"}, {"resumptionToken", token}}, {10}), "badArgument");
  EXPECT_TRUE(error_codes(*ask(big, {{"verb", "ListRecords"}, {"resumptionToken", token}}, {10})).empty());
}

TEST_F(OaiRepositoryTest, TextIsEscapedAndCleanedToWellFormedUtf8) {
  Record& record = repository_.record_list[0];
  record.identifier = "oai:motionwave:take:1&x=<\"2\">";
  record.dc = {{"title", "Pas de deux <duet> & \"solo\" 'trio'"},
               {"description", "line one\r\nline two\ttabbed"},
               {"creator", "Anna Pavlova \xe2\x80\x94 \xc3\xa9t\xc3\xa9 \xf0\x9f\xa9\xb0"},
               {"subject", std::string("bell\x07 nul") + '\0' + "end\xef\xbf\xbe"},
               {"source", "bad \xc3 byte \xed\xa0\x80 surrogate"},
               {"notes", "not a Dublin Core element"}};
  const std::unique_ptr<Xml> xml =
      ask(repository_, {{"verb", "GetRecord"}, {"identifier", record.identifier}, {"metadataPrefix", "oai_dc"}});
  EXPECT_TRUE(error_codes(*xml).empty());
  EXPECT_EQ(xml->text("/oai:OAI-PMH/oai:request/@identifier"), record.identifier);
  EXPECT_EQ(xml->text("//oai:header/oai:identifier"), record.identifier);
  const std::string dc = "//oai_dc:dc/dc:";
  EXPECT_EQ(xml->text(dc + "title"), "Pas de deux <duet> & \"solo\" 'trio'");
  EXPECT_EQ(xml->text(dc + "description"), "line one\r\nline two\ttabbed");
  EXPECT_EQ(xml->text(dc + "creator"), "Anna Pavlova \xe2\x80\x94 \xc3\xa9t\xc3\xa9 \xf0\x9f\xa9\xb0");
  EXPECT_EQ(xml->text(dc + "subject"), "bell nulend");  // BEL, NUL and U+FFFE dropped
  const std::string replacement = "\xef\xbf\xbd";
  EXPECT_EQ(xml->text(dc + "source"),
            "bad " + replacement + " byte " + replacement + replacement + replacement + " surrogate");
  EXPECT_EQ(xml->child_names("//oai_dc:dc"),
            (std::vector<std::string>{"title", "description", "creator", "subject", "source"}));
}

TEST_F(OaiRepositoryTest, AFailingRepositoryIsAServerErrorThatKeepsItsMessage) {
  repository_.fail = true;
  const oai::Reply reply = oai::respond(repository_, {{"verb", "Identify"}}, kNow);
  EXPECT_EQ(reply.status, 500);
  EXPECT_EQ(reply.failure, "cannot open /srv/secret/library.db");
  EXPECT_EQ(reply.body.find("/srv/secret"), std::string::npos);
  EXPECT_TRUE(Xml(reply.body).ok());
}

TEST(OaiDublinCore, HasTheFifteenElements) {
  const std::vector<std::string_view>& elements = oai::dublin_core_elements();
  EXPECT_EQ(elements.size(), 15u);
  for (std::string_view name :
       {"title", "creator", "subject", "description", "publisher", "contributor", "date", "type", "format",
        "identifier", "source", "language", "relation", "coverage", "rights"}) {
    EXPECT_NE(std::find(elements.begin(), elements.end(), name), elements.end()) << name;
  }
}

}  // namespace
}  // namespace mw::testing
