// The OAI-PMH 2.0 protocol engine: one harvester request in, one XML reply out (docs/oai-pmh.md). It knows the
// protocol and nothing of HTTP or of the library file: what it serves comes through `Repository`, which an
// adapter implements over the catalogue, so that every protocol rule is tested against an in-memory repository.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motion/result.h"

namespace mw::view::oai {

struct Record {
  std::string identifier;         // "oai:motionwave:take:12"
  std::string datestamp;          // UTC "YYYY-MM-DDThh:mm:ssZ": the record's last change (or deletion)
  std::vector<std::string> sets;  // setSpecs it belongs to
  bool deleted = false;           // reported with <header status="deleted"> and no metadata
  // Dublin Core: (element, value), element one of the 15 DC element names ("title", "creator", ...), repeated
  // allowed, in order. A pair naming another element is left out of the reply (the oai_dc schema has no room
  // for it).
  std::vector<std::pair<std::string, std::string>> dc;
};

struct Set {
  std::string spec;  // "dance:12": colon-separated levels, each of A-Z a-z 0-9 - _ . ! ~ * ' ( )
  std::string name;
};

struct RepositoryInfo {
  std::string repository_name, base_url, admin_email;
  std::string earliest_datestamp;  // UTC seconds granularity
};

// A selection of records: from/until already normalised to seconds ("YYYY-MM-DDThh:mm:ssZ"), both inclusive; a
// set includes its descendants ("dance" selects a record of "dance:12").
struct ListQuery {
  std::optional<std::string> from, until, set;
};

// What the engine reads; the adapter implements it over the library.
class Repository {
 public:
  virtual ~Repository() = default;
  virtual Result<RepositoryInfo> info() const = 0;
  virtual Result<std::vector<Set>> sets() const = 0;
  // Every record matching the query (deleted ones included), sorted by (datestamp, identifier).
  virtual Result<std::vector<Record>> records(const ListQuery& query) const = 0;
  virtual Result<std::optional<Record>> record(std::string_view identifier) const = 0;
};

struct Options {
  int page_size = 100;  // records, headers or sets per reply of a list verb; below 1 counts as 1
};

struct Reply {
  int status = 200;  // 200 for every protocol answer, errors included; 500 when the repository failed
  std::string body;  // text/xml; charset=utf-8
  // With status 500, the repository's own message, for the server's log: the harvester is told only that the
  // repository could not be read (the message may name files of the machine).
  std::string failure;
};

// Answers one request; `arguments` are the decoded query (GET) or form (POST) parameters, repeated keys kept (a
// repeated argument is badArgument). `response_date` is the UTC time to print (injected for tests).
Reply respond(const Repository& repository, const std::vector<std::pair<std::string, std::string>>& arguments,
              std::string_view response_date, const Options& options = {});

// The 15 elements of the Dublin Core Metadata Element Set 1.1, in the oai_dc schema's order.
const std::vector<std::string_view>& dublin_core_elements();

}  // namespace mw::view::oai
