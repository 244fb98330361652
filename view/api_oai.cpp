// The catalogue to harvesters: GET /oai answers OAI-PMH 2.0 (view/oai.h; docs/oai-pmh.md) with a Dublin Core
// record per take and per dance (workflow/dublin_core.h), datestamped by when each last changed, deleted ones
// included (the library's record stamps), in sets per dance ("dance:ID") and per genre ("genre:NAME").
#include <map>

#include "motion/utc_time.h"
#include "view/api.h"
#include "view/impl/route.h"
#include "view/oai.h"
#include "workflow/dublin_core.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

constexpr std::string_view kIdentifierPrefix = "oai:motionwave:";

// A genre as a setSpec level: letters, digits and - _ . ! ~ * ' ( ) kept, anything else as '_'.
std::string set_level(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string_view("-_.!~*'()").find(c) != std::string_view::npos;
    out += keep ? c : '_';
  }
  return out;
}

// The library as an OAI-PMH repository, read in one transaction per request.
class LibraryRepository final : public oai::Repository {
 public:
  LibraryRepository(const Library& library, std::string base_url) : library_(library), base_url_(std::move(base_url)) {}

  Result<oai::RepositoryInfo> info() const override {
    MW_ASSIGN_OR_RETURN(const std::vector<RecordStamp> stamps, library_.record_stamps());
    std::string earliest = "2000-01-01T00:00:00Z";
    if (!stamps.empty()) earliest = stamps.front().changed_at;
    return oai::RepositoryInfo{"MotionWave archive " + library_.path().filename().string(), base_url_,
                               "archive@localhost", earliest};
  }

  Result<std::vector<oai::Set>> sets() const override {
    MW_ASSIGN_OR_RETURN(const std::vector<DanceRecord> dances, library_.list_dances());
    std::vector<oai::Set> sets;
    std::map<std::string, std::string> genres;
    for (const DanceRecord& dance : dances) {
      sets.push_back({"dance:" + std::to_string(dance.id), dance.info.title});
      if (!dance.info.genre.empty()) genres["genre:" + set_level(dance.info.genre)] = dance.info.genre;
    }
    for (const auto& [spec, name] : genres) sets.push_back({spec, "Genre: " + name});
    return sets;
  }

  Result<std::vector<oai::Record>> records(const oai::ListQuery& query) const override {
    std::vector<oai::Record> out;
    const auto read = [&]() -> Status {
      MW_ASSIGN_OR_RETURN(const std::vector<RecordStamp> stamps, library_.record_stamps());
      MW_ASSIGN_OR_RETURN(const std::vector<workflow::DcRecord> catalogue,
                          workflow::dublin_core_catalogue(library_, {}));
      MW_ASSIGN_OR_RETURN(const auto sets_of, record_sets());
      std::map<std::string, const workflow::DcRecord*> by_identifier;
      for (const workflow::DcRecord& record : catalogue) by_identifier[record.identifier] = &record;
      for (const RecordStamp& stamp : stamps) {
        if (query.from && stamp.changed_at < *query.from) continue;
        if (query.until && stamp.changed_at > *query.until) continue;
        oai::Record record = record_of(stamp, by_identifier, sets_of);
        if (query.set && !in_set(record, *query.set)) continue;
        out.push_back(std::move(record));
      }
      return {};
    };
    MW_TRY(library_.read_transaction(read));
    std::sort(out.begin(), out.end(), [](const oai::Record& a, const oai::Record& b) {
      return std::tie(a.datestamp, a.identifier) < std::tie(b.datestamp, b.identifier);
    });
    return out;
  }

  Result<std::optional<oai::Record>> record(std::string_view identifier) const override {
    if (!identifier.starts_with(kIdentifierPrefix)) return std::optional<oai::Record>();
    MW_ASSIGN_OR_RETURN(std::vector<oai::Record> all, records({}));
    for (oai::Record& record : all) {
      if (record.identifier == identifier) return std::optional(std::move(record));
    }
    return std::optional<oai::Record>();
  }

 private:
  static std::string local_identifier(const RecordStamp& stamp) {
    return std::string(stamp.kind == RecordStamp::Kind::Dance ? "dance:" : "take:") + std::to_string(stamp.id);
  }

  static bool in_set(const oai::Record& record, const std::string& set) {
    for (const std::string& spec : record.sets) {
      if (spec == set || spec.starts_with(set + ":")) return true;
    }
    return false;
  }

  // Each existing record's sets: its dance's and its dance's genre's (a dance is in its own set).
  Result<std::map<std::string, std::vector<std::string>>> record_sets() const {
    std::map<std::string, std::vector<std::string>> sets;
    MW_ASSIGN_OR_RETURN(const std::vector<DanceRecord> dances, library_.list_dances());
    std::map<int64_t, std::vector<std::string>> of_dance;
    for (const DanceRecord& dance : dances) {
      std::vector<std::string>& specs = of_dance[dance.id];
      specs.push_back("dance:" + std::to_string(dance.id));
      if (!dance.info.genre.empty()) specs.push_back("genre:" + set_level(dance.info.genre));
      sets["dance:" + std::to_string(dance.id)] = specs;
    }
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library_.list_takes());
    for (const TakeRecord& take : takes) {
      if (take.dance_id) sets["take:" + std::to_string(take.id)] = of_dance[*take.dance_id];
    }
    return sets;
  }

  oai::Record record_of(const RecordStamp& stamp, const std::map<std::string, const workflow::DcRecord*>& catalogue,
                        const std::map<std::string, std::vector<std::string>>& sets_of) const {
    const std::string local = local_identifier(stamp);
    oai::Record record;
    record.identifier = std::string(kIdentifierPrefix) + local;
    record.datestamp = stamp.changed_at;
    const auto found = catalogue.find(local);
    record.deleted = stamp.deleted || found == catalogue.end();
    if (record.deleted) return record;
    record.dc = workflow::dc_elements(*found->second);
    if (const auto sets = sets_of.find(local); sets != sets_of.end()) record.sets = sets->second;
    return record;
  }

  const Library& library_;
  std::string base_url_;
};

Reply oai_reply(LibraryApi& api, const httplib::Request& request) {
  std::vector<std::pair<std::string, std::string>> arguments(request.params.begin(), request.params.end());
  // The Host header was checked against the names the server answers to before any route.
  const std::string base_url = "http://" + request.get_header_value("Host") + "/oai";
  return api.with_library([&](Library& library) {
    const LibraryRepository repository(library, base_url);
    const oai::Reply reply = oai::respond(repository, arguments, utc_now());
    if (reply.status != 200) return error_reply(reply.status, "the catalogue could not be read");
    return Reply(200, "text/xml; charset=utf-8", reply.body);
  });
}

}  // namespace

// GET /oai and POST /oai (the arguments as an application/x-www-form-urlencoded body): the OAI-PMH 2.0 endpoint.
// Both only read; api_routes.cpp checks a POST /oai's Host as a GET's, without the page's token.
std::vector<Route> oai_routes() {
  return {{"GET", "/oai", "/oai?verb=Identify",
           [](const RouteContext& c, const httplib::Request& req) { return oai_reply(c.api, req); }},
          {"POST", "/oai", "/oai",
           [](const RouteContext& c, const httplib::Request& req) { return oai_reply(c.api, req); }}};
}

}  // namespace mw::view
