#include "workflow/dublin_core.h"

#include <algorithm>
#include <charconv>
#include <map>
#include <optional>

#include "motion/text_scan.h"
#include "motion/xml_text.h"
#include "workflow/manifest.h"

namespace mw::workflow {
namespace {

constexpr const char* kElements[] = {"title",       "creator",  "subject",  "description", "publisher",
                                     "contributor", "date",     "type",     "format",      "identifier",
                                     "source",      "language", "relation", "coverage",    "rights"};

// Statements gathered under their terms, then written out in the standard's order.
class Statements {
 public:
  void add(const std::string& term, const std::string& value) {
    const std::string text = trim(value);
    if (text.empty()) return;
    std::vector<std::string>& values = by_term_[term];
    for (const std::string& kept : values) {
      if (kept == text) return;
    }
    values.push_back(text);
  }
  std::vector<DcStatement> ordered() const {
    std::vector<DcStatement> out;
    for (const char* element : kElements) append(out, std::string("dc:") + element);
    for (const auto& [term, values] : by_term_) {
      if (term.starts_with("dcterms:")) append(out, term);
    }
    return out;
  }

 private:
  void append(std::vector<DcStatement>& out, const std::string& term) const {
    const auto found = by_term_.find(term);
    if (found == by_term_.end()) return;
    for (const std::string& value : found->second) out.push_back({term, value});
  }
  std::map<std::string, std::vector<std::string>> by_term_;
};

std::vector<std::string> values_of(const std::vector<RecordField>& fields, std::string_view name) {
  std::vector<std::string> values;
  for (const RecordField& field : fields) {
    if (field.name == name) values.push_back(field.value);
  }
  return values;
}

std::string first_of(const std::vector<RecordField>& fields, std::string_view name) {
  const std::vector<std::string> values = values_of(fields, name);
  return values.empty() ? std::string() : values.front();
}

// The dance's own statements that its takes share: the choreographer and composer as contributors of a take (the
// performers are its creators), the subjects, the music, the production.
void add_dance_context(Statements& dc, const DanceRecord& dance, bool for_take) {
  for (const std::string& name : split_list(dance.info.choreographer)) {
    dc.add(for_take ? "dc:contributor" : "dc:creator", for_take ? name + " (choreographer)" : name);
  }
  const std::vector<RecordField>& fields = dance.info.fields;
  for (const std::string& name : split_list(first_of(fields, "music_composer"))) {
    dc.add("dc:contributor", name + " (composer)");
  }
  dc.add("dc:subject", dance.info.genre);
  dc.add("dc:subject", dance.info.tradition);
  for (const std::string& tag : dance.info.tags) dc.add("dc:subject", tag);
  const std::string music = first_of(fields, "music_title");
  if (!music.empty()) {
    const std::string composer = first_of(fields, "music_composer");
    const std::string recording = first_of(fields, "music_recording");
    dc.add("dc:description", "Music: " + music + (composer.empty() ? "" : " by " + composer) +
                                 (recording.empty() ? "" : " (recording: " + recording + ")"));
  }
  dc.add("dc:coverage", first_of(fields, "production"));
}

// What every record has from its archive and local fields: rights holder, accession, provenance, relations and
// the archive's own fields (as descriptions "name: value").
void add_fields(Statements& dc, const std::vector<RecordField>& fields, bool of_dance) {
  for (const RecordField& field : fields) {
    if (field.name == "rights_holder") {
      dc.add("dcterms:rightsHolder", field.value);
      dc.add("dc:rights", "Rights holder: " + field.value);
    } else if (field.name == "accession") {
      dc.add("dc:identifier", field.value);
    } else if (field.name == "provenance") {
      dc.add("dcterms:provenance", field.value);
    } else if (field.name == "relation") {
      dc.add("dc:relation", field.value);
    } else if (!is_archive_field(of_dance, field.name)) {
      dc.add("dc:description", field.name + ": " + field.value);
    }
  }
}

std::string format_of(const TakeRecord& take) {
  if (take.source_format == "asf" || take.source_format == "amc") return "ASF/AMC (Acclaim) motion capture";
  if (take.source_format == "bvh") return "BVH (Biovision hierarchy) motion capture";
  return take.source_format;
}

}  // namespace

DcRecord dublin_core_of_take(const TakeRecord& take, const DanceRecord* dance, const std::vector<int64_t>& siblings,
                             const DcOptions& options) {
  Statements dc;
  const std::string label = "take " + std::to_string(take.id) + " (" + take.source_name + ")";
  dc.add("dc:title", dance ? dance->info.title + ": " + label : label);
  const std::vector<std::string> roles = split_list(first_of(take.fields, "roles"));
  for (size_t i = 0; i < take.performers.size(); ++i) {
    dc.add("dc:creator", take.performers[i] + (i < roles.size() ? " (" + roles[i] + ")" : ""));
  }
  if (dance) add_dance_context(dc, *dance, true);
  for (const std::string& tag : take.tags) dc.add("dc:subject", tag);
  dc.add("dc:description", take.notes);
  if (dance) dc.add("dc:description", dance->info.notes);
  dc.add("dc:description", "Motion capture: " + std::to_string(take.frame_count) + " frames at " +
                               format_fixed(take.frame_rate, 2) + " frames/s (" + format_fixed(take.duration_s(), 2) +
                               " s), " + std::to_string(take.joint_count) + " joints" +
                               (take.capture_system.empty() ? "" : ", captured with " + take.capture_system));
  dc.add("dc:publisher", options.publisher);
  dc.add("dc:date", take.date);
  dc.add("dcterms:created", take.date);
  dc.add("dc:type", "Dataset");
  dc.add("dc:type", "motion capture");
  dc.add("dc:format", format_of(take));
  dc.add("dcterms:extent", std::to_string(take.original_size) + " bytes");
  dc.add("dc:identifier", "take:" + std::to_string(take.id));
  dc.add("dc:identifier", "urn:sha256:" + take.sha256);
  dc.add("dc:source", take.source_path.empty() ? take.source_name : take.source_path);
  dc.add("dc:language", "zxx");  // ISO 639-2: no linguistic content
  if (take.dance_id) {
    dc.add("dc:relation", "dance:" + std::to_string(*take.dance_id));
    dc.add("dcterms:isPartOf", "dance:" + std::to_string(*take.dance_id));
  }
  // The same choreography danced again: the other takes of the dance.
  for (const int64_t sibling : siblings) {
    if (sibling != take.id) dc.add("dc:relation", "take:" + std::to_string(sibling));
  }
  dc.add("dc:coverage", take.place);
  dc.add("dcterms:spatial", take.place);
  dc.add("dc:coverage", first_of(take.fields, "event"));
  dc.add("dc:rights", take.licence);
  dc.add("dcterms:license", take.licence);
  add_fields(dc, take.fields, false);
  return DcRecord{RecordStamp::Kind::Take, take.id, "take:" + std::to_string(take.id), dc.ordered()};
}

DcRecord dublin_core_of_dance(const DanceRecord& dance, const std::vector<int64_t>& take_ids,
                              const DcOptions& options) {
  Statements dc;
  dc.add("dc:title", dance.info.title);
  add_dance_context(dc, dance, false);
  dc.add("dc:description", dance.info.notes);
  dc.add("dc:publisher", options.publisher);
  dc.add("dc:date", first_of(dance.info.fields, "date"));
  dc.add("dcterms:created", first_of(dance.info.fields, "date"));
  dc.add("dc:type", "Collection");
  dc.add("dc:identifier", "dance:" + std::to_string(dance.id));
  dc.add("dc:language", "zxx");
  for (const int64_t take : take_ids) {
    dc.add("dc:relation", "take:" + std::to_string(take));
    dc.add("dcterms:hasPart", "take:" + std::to_string(take));
  }
  add_fields(dc, dance.info.fields, true);
  return DcRecord{RecordStamp::Kind::Dance, dance.id, "dance:" + std::to_string(dance.id), dc.ordered()};
}

Result<std::vector<DcRecord>> dublin_core_catalogue(const Library& library, const DcOptions& options) {
  std::vector<DcRecord> records;
  const auto read = [&]() -> Status {
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
    MW_ASSIGN_OR_RETURN(std::vector<DanceRecord> dances, library.list_dances());
    std::sort(dances.begin(), dances.end(), [](const DanceRecord& a, const DanceRecord& b) { return a.id < b.id; });
    std::map<int64_t, std::vector<int64_t>> takes_of;
    for (const TakeRecord& take : takes) {
      if (take.dance_id) takes_of[*take.dance_id].push_back(take.id);
    }
    std::map<int64_t, const DanceRecord*> dance_by_id;
    for (const DanceRecord& dance : dances) dance_by_id[dance.id] = &dance;
    for (const TakeRecord& take : takes) {
      const DanceRecord* dance = take.dance_id ? dance_by_id[*take.dance_id] : nullptr;
      records.push_back(
          dublin_core_of_take(take, dance, take.dance_id ? takes_of[*take.dance_id] : std::vector<int64_t>{}, options));
    }
    for (const DanceRecord& dance : dances) records.push_back(dublin_core_of_dance(dance, takes_of[dance.id], options));
    return {};
  };
  MW_TRY(library.read_transaction(read));
  return records;
}

Result<DcRecord> dublin_core_record(const Library& library, std::string_view identifier, const DcOptions& options) {
  const bool take = identifier.starts_with("take:"), dance = identifier.starts_with("dance:");
  const std::string_view digits = identifier.substr(identifier.find(':') + 1);
  int64_t value = 0;
  const auto parsed = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const std::optional<int64_t> id = parsed.ec == std::errc() && parsed.ptr == digits.data() + digits.size() && value > 0
                                        ? std::optional(value)
                                        : std::nullopt;
  if (!(take || dance) || !id) {
    return Error{"no record " + std::string(identifier) + " (take:ID or dance:ID)", ErrorKind::NotFound};
  }
  std::optional<DcRecord> record;
  const auto read = [&]() -> Status {
    if (take) {
      MW_ASSIGN_OR_RETURN(const TakeRecord found, library.get_take(*id));
      std::optional<DanceRecord> of;
      std::vector<int64_t> siblings;
      if (found.dance_id) {
        MW_ASSIGN_OR_RETURN(of, library.get_dance(*found.dance_id));
        MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> others,
                            library.list_takes(TakeFilter{{}, {}, of->info.title}));
        for (const TakeRecord& other : others) siblings.push_back(other.id);
      }
      record = dublin_core_of_take(found, of ? &*of : nullptr, siblings, options);
    } else {
      MW_ASSIGN_OR_RETURN(const DanceRecord found, library.get_dance(*id));
      MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes,
                          library.list_takes(TakeFilter{{}, {}, found.info.title}));
      std::vector<int64_t> ids;
      for (const TakeRecord& one : takes) ids.push_back(one.id);
      record = dublin_core_of_dance(found, ids, options);
    }
    return {};
  };
  MW_TRY(library.read_transaction(read));
  return std::move(*record);
}

std::vector<std::pair<std::string, std::string>> dc_elements(const DcRecord& record) {
  std::vector<std::pair<std::string, std::string>> elements;
  for (const DcStatement& statement : record.statements) {
    if (statement.term.starts_with("dc:")) elements.emplace_back(statement.term.substr(3), statement.value);
  }
  return elements;
}

std::string dc_xml(const std::vector<DcRecord>& records) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<catalogue xmlns:dc=\"http://purl.org/dc/elements/1.1/\" xmlns:dcterms=\"http://purl.org/dc/terms/\">\n";
  for (const DcRecord& record : records) {
    xml += "  <record identifier=\"" + xml_text(record.identifier, true) + "\">\n";
    for (const DcStatement& statement : record.statements) {
      xml += "    <" + statement.term + ">" + xml_text(statement.value) + "</" + statement.term + ">\n";
    }
    xml += "  </record>\n";
  }
  return xml + "</catalogue>\n";
}

}  // namespace mw::workflow
