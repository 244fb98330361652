#include "view/oai.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <map>
#include <variant>

#include "motion/xml_text.h"

namespace mw::view::oai {
namespace {

constexpr std::string_view kOaiNamespace = "http://www.openarchives.org/OAI/2.0/";
constexpr std::string_view kOaiSchema = "http://www.openarchives.org/OAI/2.0/OAI-PMH.xsd";
constexpr std::string_view kXsiNamespace = "http://www.w3.org/2001/XMLSchema-instance";
constexpr std::string_view kDcPrefix = "oai_dc";
constexpr std::string_view kOaiDcNamespace = "http://www.openarchives.org/OAI/2.0/oai_dc/";
constexpr std::string_view kOaiDcSchema = "http://www.openarchives.org/OAI/2.0/oai_dc.xsd";
constexpr std::string_view kDcNamespace = "http://purl.org/dc/elements/1.1/";
constexpr std::string_view kGranularity = "YYYY-MM-DDThh:mm:ssZ";

using Arguments = std::vector<std::pair<std::string, std::string>>;
using Attributes = std::vector<std::pair<std::string, std::string>>;

// ---------------------------------------------------------------------------------------------------------------
// XML text

// Writes indented XML, closing elements in order; every text and attribute value goes through xml_text().
class XmlWriter {
 public:
  explicit XmlWriter(int depth = 0) : base_depth_(depth) {}
  void open(std::string_view name, const Attributes& attributes = {}) {
    start_tag(name, attributes);
    out_ += ">\n";
    open_.emplace_back(name);
  }
  void close() {
    const std::string name = std::move(open_.back());
    open_.pop_back();
    indent();
    out_ += "</" + name + ">\n";
  }
  void leaf(std::string_view name, std::string_view text, const Attributes& attributes = {}) {
    start_tag(name, attributes);
    out_ += ">" + xml_text(text) + "</" + std::string(name) + ">\n";
  }
  void empty(std::string_view name, const Attributes& attributes = {}) {
    start_tag(name, attributes);
    out_ += "/>\n";
  }
  void raw(std::string_view text) { out_ += text; }
  std::string take() { return std::move(out_); }

 private:
  void indent() { out_.append(2 * (base_depth_ + open_.size()), ' '); }
  void start_tag(std::string_view name, const Attributes& attributes) {
    indent();
    out_ += "<" + std::string(name);
    for (const auto& [key, value] : attributes) out_ += " " + key + "=\"" + xml_text(value, true) + "\"";
  }
  int base_depth_;
  std::string out_;
  std::vector<std::string> open_;
};

// ---------------------------------------------------------------------------------------------------------------
// Dates

enum class Granularity { Day, Seconds };

bool read_number(std::string_view text, size_t at, size_t count, int& value) {
  value = 0;
  for (size_t k = at; k < at + count; ++k) {
    if (text[k] < '0' || text[k] > '9') return false;
    value = value * 10 + (text[k] - '0');
  }
  return true;
}

int days_in_month(int year, int month) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month == 2 && leap ? 29 : kDays[month - 1];
}

// The granularity of a UTC datestamp, "YYYY-MM-DD" or "YYYY-MM-DDThh:mm:ssZ", naming a real day and time; nothing
// for any other text.
std::optional<Granularity> datestamp_granularity(std::string_view text) {
  if (text.size() != 10 && text.size() != 20) return std::nullopt;
  int year = 0, month = 0, day = 0;
  if (!read_number(text, 0, 4, year) || text[4] != '-' || !read_number(text, 5, 2, month) || text[7] != '-' ||
      !read_number(text, 8, 2, day)) {
    return std::nullopt;
  }
  if (month < 1 || month > 12 || day < 1 || day > days_in_month(year, month)) return std::nullopt;
  if (text.size() == 10) return Granularity::Day;
  int hour = 0, minute = 0, second = 0;
  if (text[10] != 'T' || !read_number(text, 11, 2, hour) || text[13] != ':' || !read_number(text, 14, 2, minute) ||
      text[16] != ':' || !read_number(text, 17, 2, second) || text[19] != 'Z') {
    return std::nullopt;
  }
  if (hour > 23 || minute > 59 || second > 59) return std::nullopt;
  return Granularity::Seconds;
}

// A valid datestamp at seconds granularity: a day stands for its first second (`from`) or its last (`until`).
std::string to_seconds(std::string_view datestamp, bool end_of_day) {
  if (datestamp.size() == 20) return std::string(datestamp);
  return std::string(datestamp) + (end_of_day ? "T23:59:59Z" : "T00:00:00Z");
}

// ---------------------------------------------------------------------------------------------------------------
// Argument syntax (the OAI-PMH schema's patterns)

bool is_spec_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
         std::string_view("-_.!~*'()").find(c) != std::string_view::npos;
}

// metadataPrefixType: [A-Za-z0-9\-_\.!~\*'\(\)]+
bool valid_metadata_prefix(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), is_spec_char);
}

// setSpecType: levels of the same characters, separated by single colons.
bool valid_set_spec(std::string_view text) {
  size_t begin = 0;
  while (true) {
    const size_t colon = std::min(text.find(':', begin), text.size());
    if (!valid_metadata_prefix(text.substr(begin, colon - begin))) return false;
    if (colon == text.size()) return true;
    begin = colon + 1;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Resumption tokens

// An item's place in a list, which is ordered by (datestamp, identifier); a set has only its spec, as identifier.
struct Position {
  std::string datestamp, identifier;
  auto operator<=>(const Position&) const = default;
};

// A list request, first or resumed: everything a token must carry for the engine to keep no state.
struct ListState {
  std::string verb;
  std::string prefix;             // empty for ListSets
  ListQuery query;                // normalised to seconds
  std::optional<Position> after;  // the last item sent; nothing on a list's first page
  size_t cursor = 0;              // how many items the harvest has been sent before this page
};

constexpr std::string_view kTokenVersion = "oai-pmh-1";
constexpr size_t kMaxTokenLength = 4096;
constexpr std::string_view kBase64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

// Base64 with the URL-safe alphabet and no padding: a token goes into a query string as it is.
std::string base64url(std::string_view bytes) {
  std::string out;
  for (size_t at = 0; at < bytes.size(); at += 3) {
    const size_t count = std::min<size_t>(3, bytes.size() - at);
    uint32_t chunk = 0;
    for (size_t k = 0; k < 3; ++k) chunk = (chunk << 8) | (k < count ? static_cast<unsigned char>(bytes[at + k]) : 0);
    for (size_t k = 0; k <= count; ++k) out += kBase64[(chunk >> (18 - 6 * k)) & 63];
  }
  return out;
}

// The bytes of a base64url text, refusing any text base64url() could not have written (a stray length, unused
// bits set), so that each token has one spelling.
std::optional<std::string> from_base64url(std::string_view text) {
  std::string out;
  uint32_t buffer = 0;
  int bits = 0;
  for (char c : text) {
    const size_t value = kBase64.find(c);
    if (value == std::string_view::npos) return std::nullopt;
    buffer = (buffer << 6) | static_cast<uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
    buffer &= (1u << bits) - 1;
  }
  if (bits >= 6 || buffer != 0) return std::nullopt;
  return out;
}

// FNV-1a, 64 bits. It tells a token that was cut, mistyped or edited from one the engine wrote; it is no
// signature, and need not be: a forged token can only ask for what the harvester may ask for in plain arguments.
uint64_t checksum(std::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 0x100000001b3ull;
  return hash;
}

// Fields as "length:bytes", so that any byte may appear in an identifier.
void append_field(std::string& out, std::string_view field) {
  out += std::to_string(field.size()) + ":";
  out += field;
}

std::optional<std::vector<std::string>> read_fields(std::string_view bytes) {
  std::vector<std::string> fields;
  size_t at = 0;
  while (at < bytes.size()) {
    const size_t colon = bytes.find(':', at);
    size_t length = 0;
    if (colon == std::string_view::npos || colon == at || colon - at > 6) return std::nullopt;
    const auto [end, error] = std::from_chars(bytes.data() + at, bytes.data() + colon, length);
    if (error != std::errc() || end != bytes.data() + colon || length > bytes.size() - colon - 1) return std::nullopt;
    fields.emplace_back(bytes.substr(colon + 1, length));
    at = colon + 1 + length;
  }
  return fields;
}

// The fields in decode_token()'s order; an absent from, until or set is empty (none of them may be given empty).
std::string encode_token(const ListState& state) {
  const std::vector<std::string> fields = {std::string(kTokenVersion),
                                           state.verb,
                                           state.prefix,
                                           state.query.from.value_or(""),
                                           state.query.until.value_or(""),
                                           state.query.set.value_or(""),
                                           state.after->datestamp,
                                           state.after->identifier,
                                           std::to_string(state.cursor)};
  std::string payload;
  for (const std::string& field : fields) append_field(payload, field);
  const uint64_t sum = checksum(payload);
  for (int shift = 56; shift >= 0; shift -= 8) payload += static_cast<char>((sum >> shift) & 0xff);
  return base64url(payload);
}

// The fields of a token this engine wrote, its checksum verified; nothing for any other text.
std::optional<std::vector<std::string>> token_fields(std::string_view token) {
  if (token.size() > kMaxTokenLength) return std::nullopt;
  const std::optional<std::string> bytes = from_base64url(token);
  if (!bytes || bytes->size() < 8) return std::nullopt;
  const std::string_view payload = std::string_view(*bytes).substr(0, bytes->size() - 8);
  uint64_t sum = 0;
  for (size_t k = payload.size(); k < bytes->size(); ++k) sum = (sum << 8) | static_cast<unsigned char>((*bytes)[k]);
  if (sum != checksum(payload)) return std::nullopt;
  std::optional<std::vector<std::string>> fields = read_fields(payload);
  if (!fields || fields->size() != 9 || (*fields)[0] != kTokenVersion) return std::nullopt;
  return fields;
}

std::optional<std::string> optional_field(const std::string& field) {
  return field.empty() ? std::nullopt : std::optional<std::string>(field);
}

bool valid_seconds(const std::optional<std::string>& datestamp) {
  return !datestamp || datestamp_granularity(*datestamp) == Granularity::Seconds;
}

// The list request a token continues, when it is one this engine wrote for `verb`; nothing otherwise.
std::optional<ListState> decode_token(std::string_view token, std::string_view verb) {
  const std::optional<std::vector<std::string>> fields = token_fields(token);
  if (!fields) return std::nullopt;
  const std::vector<std::string>& f = *fields;
  ListState state{f[1], f[2], {optional_field(f[3]), optional_field(f[4]), optional_field(f[5])}, Position{f[6], f[7]}};
  const bool sets = verb == "ListSets";
  if (state.verb != verb || state.prefix != (sets ? "" : kDcPrefix) || state.after->identifier.empty()) {
    return std::nullopt;
  }
  if (!valid_seconds(state.query.from) || !valid_seconds(state.query.until) ||
      (state.query.set && !valid_set_spec(*state.query.set))) {
    return std::nullopt;
  }
  if (!sets && datestamp_granularity(state.after->datestamp) != Granularity::Seconds) return std::nullopt;
  const auto [end, error] = std::from_chars(f[8].data(), f[8].data() + f[8].size(), state.cursor);
  if (error != std::errc() || end != f[8].data() + f[8].size() || state.cursor == 0) return std::nullopt;
  return state;
}

// ---------------------------------------------------------------------------------------------------------------
// Requests

struct ProtocolError {
  std::string code, message;
};

// What a verb answers: the element it adds after <request>, or the protocol errors that replace it.
struct Outcome {
  std::string content;
  std::vector<ProtocolError> errors;
};

Outcome errors(std::string code, std::string message) { return Outcome{"", {{std::move(code), std::move(message)}}}; }

struct Context {
  const Repository& repository;
  const RepositoryInfo& info;
  const std::map<std::string, std::string>& arguments;  // unique and legal for the verb
  const Options& options;
  std::string_view verb;

  const std::string* argument(const std::string& key) const {
    const auto found = arguments.find(key);
    return found == arguments.end() ? nullptr : &found->second;
  }
};

Result<Outcome> answer_identify(const Context& context);
Result<Outcome> answer_list_metadata_formats(const Context& context);
Result<Outcome> answer_list_sets(const Context& context);
Result<Outcome> answer_list_records(const Context& context);
Result<Outcome> answer_get_record(const Context& context);

struct VerbRule {
  std::string_view verb;
  std::vector<std::string_view> required, optional;
  bool resumable;  // a resumptionToken may stand in for every other argument
  Result<Outcome> (*answer)(const Context&);
};

const std::vector<VerbRule>& verb_rules() {
  static const std::vector<VerbRule> rules = {
      {"Identify", {}, {}, false, answer_identify},
      {"ListMetadataFormats", {}, {"identifier"}, false, answer_list_metadata_formats},
      {"ListSets", {}, {}, true, answer_list_sets},
      {"ListIdentifiers", {"metadataPrefix"}, {"from", "until", "set"}, true, answer_list_records},
      {"ListRecords", {"metadataPrefix"}, {"from", "until", "set"}, true, answer_list_records},
      {"GetRecord", {"identifier", "metadataPrefix"}, {}, false, answer_get_record},
  };
  return rules;
}

bool contains(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The rule of the request's verb, or the badVerb error: no verb, a repeated one, or one OAI-PMH does not define.
std::variant<const VerbRule*, ProtocolError> find_verb(const Arguments& arguments) {
  std::vector<std::string_view> verbs;
  for (const auto& [key, value] : arguments) {
    if (key == "verb") verbs.push_back(value);
  }
  if (verbs.empty()) return ProtocolError{"badVerb", "the request has no verb"};
  if (verbs.size() > 1) return ProtocolError{"badVerb", "the verb argument is repeated"};
  for (const VerbRule& rule : verb_rules()) {
    if (rule.verb == verbs.front()) return &rule;
  }
  return ProtocolError{"badVerb", "'" + std::string(verbs.front()) + "' is not an OAI-PMH verb"};
}

// Arguments repeated, unknown to the verb or given empty.
void check_names(const VerbRule& rule, const Arguments& arguments, std::vector<ProtocolError>& out) {
  std::map<std::string, int> seen;
  for (const auto& [key, value] : arguments) {
    if (key == "verb" || ++seen[key] > 1) continue;
    const bool known =
        contains(rule.required, key) || contains(rule.optional, key) || (rule.resumable && key == "resumptionToken");
    if (!known) {
      out.push_back({"badArgument", "'" + key + "' is not an argument of " + std::string(rule.verb)});
    } else if (value.empty()) {
      out.push_back({"badArgument", "the argument '" + key + "' has no value"});
    }
  }
  for (const auto& [key, count] : seen) {
    if (count > 1) out.push_back({"badArgument", "the argument '" + key + "' is repeated"});
  }
}

// A resumptionToken given with other arguments, or a required argument missing.
void check_presence(const VerbRule& rule, const std::map<std::string, std::string>& values,
                    std::vector<ProtocolError>& out) {
  if (values.count("resumptionToken") != 0) {
    for (const auto& [key, value] : values) {
      if (key != "resumptionToken") {
        out.push_back({"badArgument", "resumptionToken is exclusive: '" + key + "' may not be given with it"});
      }
    }
    return;
  }
  for (std::string_view key : rule.required) {
    if (values.count(std::string(key)) == 0) {
      out.push_back({"badArgument", std::string(rule.verb) + " needs the argument '" + std::string(key) + "'"});
    }
  }
}

// from and until: each a UTC date or time, of one granularity, from not after until.
void check_dates(const std::map<std::string, std::string>& values, std::vector<ProtocolError>& out) {
  std::map<std::string, Granularity> granularity;
  for (const char* key : {"from", "until"}) {
    const auto found = values.find(key);
    if (found == values.end() || found->second.empty()) continue;
    if (const std::optional<Granularity> g = datestamp_granularity(found->second)) {
      granularity[key] = *g;
    } else {
      out.push_back({"badArgument", "'" + std::string(key) + "' must be a UTC date YYYY-MM-DD or time " +
                                        std::string(kGranularity) + ", not '" + found->second + "'"});
    }
  }
  if (granularity.size() < 2) return;
  if (granularity["from"] != granularity["until"]) {
    out.push_back({"badArgument", "'from' and 'until' must have the same granularity"});
  } else if (values.at("from") > values.at("until")) {
    out.push_back({"badArgument", "'from' is later than 'until'"});
  }
}

// metadataPrefix and set as the schema spells them (an unknown but well-formed prefix is cannotDisseminateFormat).
void check_syntax(const std::map<std::string, std::string>& values, std::vector<ProtocolError>& out) {
  const auto prefix = values.find("metadataPrefix");
  if (prefix != values.end() && !prefix->second.empty() && !valid_metadata_prefix(prefix->second)) {
    out.push_back({"badArgument", "'" + prefix->second + "' is not a metadataPrefix"});
  }
  const auto set = values.find("set");
  if (set != values.end() && !set->second.empty() && !valid_set_spec(set->second)) {
    out.push_back({"badArgument", "'" + set->second + "' is not a setSpec"});
  }
}

struct CheckedRequest {
  const VerbRule* rule = nullptr;
  std::map<std::string, std::string> values;  // each argument but verb, its first value
  std::vector<ProtocolError> errors;          // badVerb or badArgument: the request is not answered
};

CheckedRequest check_request(const Arguments& arguments) {
  CheckedRequest checked;
  std::variant<const VerbRule*, ProtocolError> verb = find_verb(arguments);
  if (std::holds_alternative<ProtocolError>(verb)) {
    checked.errors.push_back(std::get<ProtocolError>(std::move(verb)));
    return checked;
  }
  checked.rule = std::get<const VerbRule*>(verb);
  for (const auto& [key, value] : arguments) {
    if (key != "verb") checked.values.emplace(key, value);
  }
  check_names(*checked.rule, arguments, checked.errors);
  check_presence(*checked.rule, checked.values, checked.errors);
  check_dates(checked.values, checked.errors);
  check_syntax(checked.values, checked.errors);
  return checked;
}

// ---------------------------------------------------------------------------------------------------------------
// Verbs

Result<Outcome> answer_identify(const Context& context) {
  XmlWriter xml(1);
  xml.open("Identify");
  xml.leaf("repositoryName", context.info.repository_name);
  xml.leaf("baseURL", context.info.base_url);
  xml.leaf("protocolVersion", "2.0");
  xml.leaf("adminEmail", context.info.admin_email);
  xml.leaf("earliestDatestamp", context.info.earliest_datestamp);
  // A deletion is an event of the library's history: a deleted record stays reported as deleted, for good.
  xml.leaf("deletedRecord", "persistent");
  xml.leaf("granularity", kGranularity);
  xml.close();
  return Outcome{xml.take(), {}};
}

Result<Outcome> answer_list_metadata_formats(const Context& context) {
  if (const std::string* identifier = context.argument("identifier")) {
    MW_ASSIGN_OR_RETURN(const std::optional<Record> record, context.repository.record(*identifier));
    if (!record) return errors("idDoesNotExist", "no record has the identifier '" + *identifier + "'");
  }
  XmlWriter xml(1);
  xml.open("ListMetadataFormats");
  xml.open("metadataFormat");
  xml.leaf("metadataPrefix", kDcPrefix);
  xml.leaf("schema", kOaiDcSchema);
  xml.leaf("metadataNamespace", kOaiDcNamespace);
  xml.close();
  xml.close();
  return Outcome{xml.take(), {}};
}

void write_header(XmlWriter& xml, const Record& record) {
  xml.open("header", record.deleted ? Attributes{{"status", "deleted"}} : Attributes{});
  xml.leaf("identifier", record.identifier);
  xml.leaf("datestamp", record.datestamp);
  for (const std::string& spec : record.sets) xml.leaf("setSpec", spec);
  xml.close();
}

bool is_dc_element(std::string_view name) { return contains(dublin_core_elements(), name); }

void write_record(XmlWriter& xml, const Record& record) {
  xml.open("record");
  write_header(xml, record);
  if (!record.deleted) {
    xml.open("metadata");
    xml.open("oai_dc:dc", {{"xmlns:oai_dc", std::string(kOaiDcNamespace)},
                           {"xmlns:dc", std::string(kDcNamespace)},
                           {"xmlns:xsi", std::string(kXsiNamespace)},
                           {"xsi:schemaLocation", std::string(kOaiDcNamespace) + " " + std::string(kOaiDcSchema)}});
    for (const auto& [element, value] : record.dc) {
      if (is_dc_element(element)) xml.leaf("dc:" + element, value);
    }
    xml.close();
    xml.close();
  }
  xml.close();
}

Outcome cannot_disseminate(const std::string& prefix) {
  return errors("cannotDisseminateFormat", "the only metadata format is oai_dc, not '" + prefix + "'");
}

Result<Outcome> answer_get_record(const Context& context) {
  const std::string& identifier = *context.argument("identifier");
  const std::string& prefix = *context.argument("metadataPrefix");
  if (prefix != kDcPrefix) return cannot_disseminate(prefix);
  MW_ASSIGN_OR_RETURN(const std::optional<Record> record, context.repository.record(identifier));
  if (!record) return errors("idDoesNotExist", "no record has the identifier '" + identifier + "'");
  XmlWriter xml(1);
  xml.open("GetRecord");
  write_record(xml, *record);
  xml.close();
  return Outcome{xml.take(), {}};
}

Outcome bad_token() {
  return errors("badResumptionToken", "the resumptionToken is not one this repository issued for this verb");
}

// The resumptionToken closing a page of `page_items` items out of the `remaining` ones from the page's start on:
// none when a list fits its first page; an empty one on the last page of a resumed list; else a token that asks
// for the items after `last`. The size counts what was sent before and what is left, so that records added
// during a harvest are counted once they are to be sent.
void write_resumption(XmlWriter& xml, const ListState& state, size_t page_items, size_t remaining, Position last) {
  const bool more = remaining > page_items;
  if (!state.after && !more) return;
  const Attributes attributes = {{"completeListSize", std::to_string(state.cursor + remaining)},
                                 {"cursor", std::to_string(state.cursor)}};
  if (!more) {
    xml.empty("resumptionToken", attributes);
    return;
  }
  ListState next = state;
  next.after = std::move(last);
  next.cursor += page_items;
  xml.leaf("resumptionToken", encode_token(next), attributes);
}

size_t page_size(const Options& options) { return static_cast<size_t>(std::max(1, options.page_size)); }

// The list request of a list verb: resumed from its token, or new from the arguments (dates at seconds).
std::optional<ListState> list_state(const Context& context) {
  if (const std::string* token = context.argument("resumptionToken")) return decode_token(*token, context.verb);
  ListState state{std::string(context.verb), "", {}, std::nullopt, 0};
  if (const std::string* prefix = context.argument("metadataPrefix")) state.prefix = *prefix;
  if (const std::string* from = context.argument("from")) state.query.from = to_seconds(*from, false);
  if (const std::string* until = context.argument("until")) state.query.until = to_seconds(*until, true);
  if (const std::string* set = context.argument("set")) state.query.set = *set;
  return state;
}

Result<Outcome> answer_list_sets(const Context& context) {
  const std::optional<ListState> state = list_state(context);
  if (!state) return bad_token();
  MW_ASSIGN_OR_RETURN(std::vector<Set> sets, context.repository.sets());
  if (sets.empty()) return errors("noSetHierarchy", "this repository has no sets");
  std::sort(sets.begin(), sets.end(), [](const Set& a, const Set& b) { return a.spec < b.spec; });
  auto begin = sets.begin();
  if (state->after) {
    begin = std::upper_bound(sets.begin(), sets.end(), state->after->identifier,
                             [](const std::string& spec, const Set& set) { return spec < set.spec; });
  }
  const size_t remaining = static_cast<size_t>(sets.end() - begin);
  if (remaining == 0) return bad_token();
  const size_t count = std::min(remaining, page_size(context.options));
  XmlWriter xml(1);
  xml.open("ListSets");
  for (auto set = begin; set != begin + static_cast<std::ptrdiff_t>(count); ++set) {
    xml.open("set");
    xml.leaf("setSpec", set->spec);
    xml.leaf("setName", set->name);
    xml.close();
  }
  write_resumption(xml, *state, count, remaining, Position{"", (begin + static_cast<std::ptrdiff_t>(count - 1))->spec});
  xml.close();
  return Outcome{xml.take(), {}};
}

Position position_of(const Record& record) { return Position{record.datestamp, record.identifier}; }

// The records from the page's start on: those after the token's position, in (datestamp, identifier) order. The
// repository is asked from the position's datestamp only, so that a page reads the rest of the list, not all of
// it; and the order is made sure of here, as a page boundary depends on it.
Result<std::vector<Record>> records_to_send(const Context& context, const ListState& state) {
  ListQuery query = state.query;
  if (state.after && (!query.from || *query.from < state.after->datestamp)) query.from = state.after->datestamp;
  MW_ASSIGN_OR_RETURN(std::vector<Record> records, context.repository.records(query));
  const auto before = [](const Record& a, const Record& b) { return position_of(a) < position_of(b); };
  if (!std::is_sorted(records.begin(), records.end(), before)) std::sort(records.begin(), records.end(), before);
  if (state.after) {
    const auto first = std::upper_bound(records.begin(), records.end(), *state.after,
                                        [](const Position& p, const Record& r) { return p < position_of(r); });
    records.erase(records.begin(), first);
  }
  return records;
}

// ListIdentifiers and ListRecords: one page of headers or records.
Result<Outcome> answer_list_records(const Context& context) {
  const std::optional<ListState> state = list_state(context);
  if (!state) return bad_token();
  if (state->prefix != kDcPrefix) return cannot_disseminate(state->prefix);
  if (state->query.set && !state->after) {
    MW_ASSIGN_OR_RETURN(const std::vector<Set> sets, context.repository.sets());
    if (sets.empty()) return errors("noSetHierarchy", "this repository has no sets");
  }
  MW_ASSIGN_OR_RETURN(const std::vector<Record> records, records_to_send(context, *state));
  if (records.empty() && state->after) return bad_token();
  if (records.empty()) return errors("noRecordsMatch", "no record matches the request's from, until and set");
  const size_t count = std::min(records.size(), page_size(context.options));
  const bool headers_only = context.verb == "ListIdentifiers";
  XmlWriter xml(1);
  xml.open(context.verb);
  for (size_t k = 0; k < count; ++k) {
    if (headers_only) {
      write_header(xml, records[k]);
    } else {
      write_record(xml, records[k]);
    }
  }
  write_resumption(xml, *state, count, records.size(), position_of(records[count - 1]));
  xml.close();
  return Outcome{xml.take(), {}};
}

// ---------------------------------------------------------------------------------------------------------------
// Replies

// The whole reply. `echo` holds the request's arguments for <request>; nothing when the request is not answered
// (badVerb, badArgument), as the protocol then wants the base URL alone.
std::string envelope(std::string_view response_date, std::string_view base_url, const Arguments* echo,
                     const Outcome& outcome) {
  XmlWriter xml;
  xml.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  xml.open("OAI-PMH", {{"xmlns", std::string(kOaiNamespace)},
                       {"xmlns:xsi", std::string(kXsiNamespace)},
                       {"xsi:schemaLocation", std::string(kOaiNamespace) + " " + std::string(kOaiSchema)}});
  xml.leaf("responseDate", response_date);
  xml.leaf("request", base_url, echo != nullptr ? *echo : Attributes{});
  xml.raw(outcome.content);
  for (const ProtocolError& error : outcome.errors) xml.leaf("error", error.message, {{"code", error.code}});
  xml.close();
  return xml.take();
}

Reply failure(const Error& error) {
  return Reply{500, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<failure>the repository could not be read</failure>\n",
               error.message};
}

}  // namespace

const std::vector<std::string_view>& dublin_core_elements() {
  static const std::vector<std::string_view> elements = {
      "title",  "creator",    "subject", "description", "publisher", "contributor", "date",  "type",
      "format", "identifier", "source",  "language",    "relation",  "coverage",    "rights"};
  return elements;
}

Reply respond(const Repository& repository, const std::vector<std::pair<std::string, std::string>>& arguments,
              std::string_view response_date, const Options& options) {
  const Result<RepositoryInfo> info = repository.info();
  if (!info) return failure(info.error());
  const CheckedRequest checked = check_request(arguments);
  if (!checked.errors.empty()) {
    return Reply{200, envelope(response_date, info->base_url, nullptr, Outcome{"", checked.errors}), ""};
  }
  const Context context{repository, *info, checked.values, options, checked.rule->verb};
  const Result<Outcome> outcome = checked.rule->answer(context);
  if (!outcome) return failure(outcome.error());
  return Reply{200, envelope(response_date, info->base_url, &arguments, *outcome), ""};
}

}  // namespace mw::view::oai
