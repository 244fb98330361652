// The catalogue in Dublin Core (docs/archival.md has the mapping): one record per take and per dance, with the
// fifteen elements of the Dublin Core Metadata Element Set and, where they say more, DCMI terms
// (dcterms:created, dcterms:spatial, dcterms:license, dcterms:rightsHolder, dcterms:isPartOf, ...). The OAI-PMH
// endpoint, the catalogue export and the bags' records all come from here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "db/library.h"
#include "motion/result.h"

namespace mw::workflow {

struct DcStatement {
  std::string term;  // "dc:title", "dcterms:spatial"
  std::string value;
  bool operator==(const DcStatement&) const = default;
};

struct DcRecord {
  RecordStamp::Kind kind = RecordStamp::Kind::Take;
  int64_t id = 0;
  std::string identifier;               // "take:12", "dance:3"
  std::vector<DcStatement> statements;  // the dc: elements in the standard's order, then the dcterms: ones
};

struct DcOptions {
  std::string publisher{};  // dc:publisher: the archive; left out when empty
};

// The record of a take, given its dance (when it has one) and the other takes of that dance.
DcRecord dublin_core_of_take(const TakeRecord& take, const DanceRecord* dance, const std::vector<int64_t>& siblings,
                             const DcOptions& options);
// The record of a dance, given its takes' ids.
DcRecord dublin_core_of_dance(const DanceRecord& dance, const std::vector<int64_t>& take_ids, const DcOptions& options);

// Every take's and dance's record, takes first, each by id.
Result<std::vector<DcRecord>> dublin_core_catalogue(const Library& library, const DcOptions& options);
// One record by its identifier ("take:12", "dance:3"); NotFound when there is none.
Result<DcRecord> dublin_core_record(const Library& library, std::string_view identifier, const DcOptions& options);

// The fifteen elements of a record only (dcterms: statements left out), as (element, value): what oai_dc carries.
std::vector<std::pair<std::string, std::string>> dc_elements(const DcRecord& record);

// The records as one XML document: <catalogue> holding a <record identifier="..."> per record, with the dc: and
// dcterms: namespaces.
std::string dc_xml(const std::vector<DcRecord>& records);

}  // namespace mw::workflow
