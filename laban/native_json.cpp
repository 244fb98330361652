#include "laban/native_json.h"

#include <optional>

#include "laban/impl/json_util.h"

namespace mw {
namespace {

using nlohmann::ordered_json;

// A content error: "file: field: what".
Error field_error(std::string_view file_name, const std::string& field, const std::string& what) {
  return parse_error(file_name, 0, 0, field + ": " + what);
}

// Reads a required number field of `object` into out; returns an error text or empty.
std::string get_number(const ordered_json& object, const char* key, double& out) {
  const auto it = object.find(key);
  if (it == object.end()) return std::string("missing '") + key + "'";
  if (!it->is_number()) return std::string("'") + key + "' must be a number";
  out = it->get<double>();
  return {};
}

std::string get_string(const ordered_json& object, const char* key, std::string& out) {
  const auto it = object.find(key);
  if (it == object.end()) return std::string("missing '") + key + "'";
  if (!it->is_string()) return std::string("'") + key + "' must be a string";
  out = it->get<std::string>();
  return {};
}

// The fields of one score document, read into `score`; each reader returns the first error, or nullopt.
class ScoreReader {
 public:
  ScoreReader(std::string_view file_name, Score& score) : file_name_(file_name), score_(score) {}

  std::optional<Error> header(const ordered_json& root) {
    std::string format;
    if (auto e = get_string(root, "format", format); !e.empty()) return error("(top)", e);
    if (format != kNativeScoreFormat) {
      return error("format", "expected '" + std::string(kNativeScoreFormat) + "', got '" + format + "'");
    }
    double version = 0;
    if (auto e = get_number(root, "version", version); !e.empty()) return error("(top)", e);
    if (version != kNativeScoreVersion) {
      return error("version", "unsupported version " + impl::describe_json(root["version"]) + " (this build reads " +
                                  std::to_string(kNativeScoreVersion) + ")");
    }
    if (auto it = root.find("title"); it != root.end() && it->is_string()) score_.title = it->get<std::string>();
    if (auto it = root.find("source"); it != root.end() && it->is_string()) score_.source = it->get<std::string>();
    if (auto it = root.find("credit"); it != root.end() && it->is_string()) score_.credit = it->get<std::string>();
    for (const char* key : {"take_id", "clip_id"}) {
      const auto it = root.find(key);
      if (it == root.end() || it->is_null()) continue;
      if (!it->is_number_integer()) return error(key, "must be an integer or null");
      (std::string_view(key) == "take_id" ? score_.take_id : score_.clip_id) = it->get<std::int64_t>();
    }
    if (auto e = get_number(root, "tempo_bpm", score_.tempo_bpm); !e.empty()) return error("(top)", e);
    const auto bar = root.find("beats_per_bar");
    if (bar == root.end() || !bar->is_number_integer()) return error("beats_per_bar", "missing or not an integer");
    score_.beats_per_bar = bar->get<int>();
    if (const auto dancers = root.find("dancers"); dancers != root.end()) {
      if (!dancers->is_array()) return error("dancers", "must be an array of names");
      for (const ordered_json& name : *dancers) {
        if (!name.is_string()) return error("dancers", "must be an array of names");
        score_.dancers.push_back(name.get<std::string>());
      }
    }
    return std::nullopt;
  }

  // Calls read(item, "key[i]") on every element of root[key], each of which must be an object. A missing array
  // is an error only when `required`.
  template <class Read>
  std::optional<Error> each(const ordered_json& root, const char* key, bool required, Read read) {
    const auto array = root.find(key);
    if (array == root.end() && !required) return std::nullopt;
    if (array == root.end() || !array->is_array()) {
      return error(key, required ? "missing or not an array" : "must be an array");
    }
    for (size_t i = 0; i < array->size(); ++i) {
      const ordered_json& item = (*array)[i];
      const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
      if (!item.is_object()) return error(field, "must be an object");
      if (auto e = (this->*read)(item, field)) return e;
    }
    return std::nullopt;
  }

  std::optional<Error> symbol(const ordered_json& item, const std::string& field) {
    Symbol symbol;
    std::string part, direction, level;
    for (auto [key, out] : {std::pair{"part", &part}, {"direction", &direction}, {"level", &level}}) {
      if (auto e = get_string(item, key, *out); !e.empty()) return error(field, e);
    }
    const auto p = parse_body_part(part);
    if (!p || body_part_name(*p) != part) return error(field + ".part", "unknown body part '" + part + "'");
    const auto d = parse_direction(direction);
    if (!d) return error(field + ".direction", "unknown direction '" + direction + "'");
    const auto l = parse_level(level);
    if (!l || level_name(*l) != level) return error(field + ".level", "unknown level '" + level + "'");
    symbol.part = *p;
    symbol.direction = *d;
    symbol.level = *l;
    if (auto e = timing(item, field, symbol.start_s, symbol.duration_s)) return e;
    if (auto e = dancer(item, field, symbol.dancer)) return e;
    score_.symbols.push_back(symbol);
    return std::nullopt;
  }

  std::optional<Error> turn(const ordered_json& item, const std::string& field) {
    Turn turn;
    std::string direction;
    if (auto e = get_string(item, "direction", direction); !e.empty()) return error(field, e);
    if (direction == "left") {
      turn.direction = TurnDirection::Left;
    } else if (direction == "right") {
      turn.direction = TurnDirection::Right;
    } else {
      return error(field + ".direction", "expected 'left' or 'right', got '" + direction + "'");
    }
    if (auto e = get_number(item, "angle_rad", turn.angle_rad); !e.empty()) return error(field, e);
    if (auto e = timing(item, field, turn.start_s, turn.duration_s)) return e;
    if (const auto support = item.find("support"); support != item.end()) {
      const Result<TurnSupport> parsed =
          support->is_string() ? parse_turn_support(support->get<std::string>()) : Result<TurnSupport>(Error{});
      if (!parsed) return error(field + ".support", "expected 'both', 'left', 'right' or 'air'");
      turn.support = *parsed;
    }
    if (auto e = dancer(item, field, turn.dancer)) return e;
    score_.turns.push_back(turn);
    return std::nullopt;
  }

  std::optional<Error> hold(const ordered_json& item, const std::string& field) {
    Hold hold;
    std::string part;
    if (auto e = get_string(item, "part", part); !e.empty()) return error(field, e);
    const auto p = parse_body_part(part);
    if (!p || !is_support(*p) || body_part_name(*p) != part) {
      return error(field + ".part", "expected support.left or support.right, got '" + part + "'");
    }
    hold.part = *p;
    if (auto e = timing(item, field, hold.start_s, hold.duration_s)) return e;
    if (auto e = dancer(item, field, hold.dancer)) return e;
    score_.holds.push_back(hold);
    return std::nullopt;
  }

  std::optional<Error> mark(const ordered_json& item, const std::string& field) {
    Mark mark;
    if (auto e = get_string(item, "kind", mark.kind); !e.empty()) return error(field, e);
    double code = 0;
    if (auto e = get_number(item, "code", code); !e.empty()) return error(field, e);
    mark.code = static_cast<int>(code);
    if (const auto part = item.find("part"); part != item.end() && !part->is_null()) {
      const Result<BodyPart> p =
          part->is_string() ? parse_body_part(part->get<std::string>()) : Result<BodyPart>(Error{});
      if (!p || body_part_name(*p) != part->get<std::string>()) {
        return error(field + ".part", "unknown body part " + impl::describe_json(*part));
      }
      mark.part = *p;
    }
    if (auto e = timing(item, field, mark.start_s, mark.duration_s)) return e;
    if (auto e = get_string(item, "text", mark.text); !e.empty()) return error(field, e);
    if (auto e = dancer(item, field, mark.dancer)) return e;
    score_.marks.push_back(mark);
    return std::nullopt;
  }

  std::optional<Error> unsupported(const ordered_json& item, const std::string& field) {
    UnsupportedSymbol u;
    for (auto [key, out] : {std::pair{"kind", &u.kind}, {"source", &u.source}, {"text", &u.text}}) {
      if (auto e = get_string(item, key, *out); !e.empty()) return error(field, e);
    }
    if (auto e = timing(item, field, u.start_s, u.duration_s)) return e;
    score_.unsupported.push_back(u);
    return std::nullopt;
  }

 private:
  Error error(const std::string& field, const std::string& what) const { return field_error(file_name_, field, what); }

  std::optional<Error> timing(const ordered_json& item, const std::string& field, double& start_s,
                              double& duration_s) const {
    if (auto e = get_number(item, "start_s", start_s); !e.empty()) return error(field, e);
    if (auto e = get_number(item, "duration_s", duration_s); !e.empty()) return error(field, e);
    return std::nullopt;
  }

  // "dancer": an index into "dancers", 0 when absent.
  std::optional<Error> dancer(const ordered_json& item, const std::string& field, int& out) const {
    const auto it = item.find("dancer");
    if (it == item.end()) return std::nullopt;
    if (!it->is_number_integer() || it->get<int>() < 0 || it->get<int>() >= score_.dancer_count()) {
      return error(field + ".dancer",
                   "must be an index into dancers (0 to " + std::to_string(score_.dancer_count() - 1) + ")");
    }
    out = it->get<int>();
    return std::nullopt;
  }

  std::string_view file_name_;
  Score& score_;
};

Result<Score> score_from_json(const ordered_json& root, std::string_view file_name) {
  if (!root.is_object()) return field_error(file_name, "(top)", "a score is a JSON object");
  Score score;
  ScoreReader reader(file_name, score);
  if (auto e = reader.header(root)) return *e;
  if (auto e = reader.each(root, "symbols", true, &ScoreReader::symbol)) return *e;
  if (auto e = reader.each(root, "turns", false, &ScoreReader::turn)) return *e;
  if (auto e = reader.each(root, "holds", false, &ScoreReader::hold)) return *e;
  if (auto e = reader.each(root, "marks", false, &ScoreReader::mark)) return *e;
  if (auto e = reader.each(root, "unsupported", false, &ScoreReader::unsupported)) return *e;
  score.normalize();
  if (Status valid = validate_score(score); !valid) return parse_error(file_name, 0, 0, valid.error().message);
  return score;
}

}  // namespace

std::string write_native_json(const Score& score) {
  ordered_json root;
  root["format"] = kNativeScoreFormat;
  root["version"] = kNativeScoreVersion;
  root["title"] = score.title;
  root["take_id"] = score.take_id ? ordered_json(*score.take_id) : ordered_json(nullptr);
  root["clip_id"] = score.clip_id ? ordered_json(*score.clip_id) : ordered_json(nullptr);
  root["source"] = score.source;
  if (!score.credit.empty()) root["credit"] = score.credit;
  root["tempo_bpm"] = score.tempo_bpm;
  root["beats_per_bar"] = score.beats_per_bar;
  if (!score.dancers.empty()) root["dancers"] = score.dancers;
  ordered_json symbols = ordered_json::array();
  for (const Symbol& symbol : score.symbols) {
    ordered_json item;
    item["part"] = body_part_name(symbol.part);
    item["direction"] = direction_name(symbol.direction);
    item["level"] = level_name(symbol.level);
    item["start_s"] = symbol.start_s;
    item["duration_s"] = symbol.duration_s;
    if (symbol.dancer != 0) item["dancer"] = symbol.dancer;
    symbols.push_back(std::move(item));
  }
  root["symbols"] = std::move(symbols);
  ordered_json turns = ordered_json::array();
  for (const Turn& turn : score.turns) {
    ordered_json item;
    item["direction"] = turn.direction == TurnDirection::Left ? "left" : "right";
    item["angle_rad"] = turn.angle_rad;
    item["start_s"] = turn.start_s;
    item["duration_s"] = turn.duration_s;
    if (turn.support != TurnSupport::Both) item["support"] = turn_support_name(turn.support);
    if (turn.dancer != 0) item["dancer"] = turn.dancer;
    turns.push_back(std::move(item));
  }
  root["turns"] = std::move(turns);
  if (!score.holds.empty()) {
    ordered_json holds = ordered_json::array();
    for (const Hold& hold : score.holds) {
      ordered_json item;
      item["part"] = body_part_name(hold.part);
      item["start_s"] = hold.start_s;
      item["duration_s"] = hold.duration_s;
      if (hold.dancer != 0) item["dancer"] = hold.dancer;
      holds.push_back(std::move(item));
    }
    root["holds"] = std::move(holds);
  }
  if (!score.marks.empty()) {
    ordered_json marks = ordered_json::array();
    for (const Mark& mark : score.marks) {
      ordered_json item;
      item["kind"] = mark.kind;
      item["code"] = mark.code;
      item["part"] = mark.part ? ordered_json(body_part_name(*mark.part)) : ordered_json(nullptr);
      item["start_s"] = mark.start_s;
      item["duration_s"] = mark.duration_s;
      item["text"] = mark.text;
      if (mark.dancer != 0) item["dancer"] = mark.dancer;
      marks.push_back(std::move(item));
    }
    root["marks"] = std::move(marks);
  }
  ordered_json unsupported = ordered_json::array();
  for (const UnsupportedSymbol& u : score.unsupported) {
    ordered_json item;
    item["kind"] = u.kind;
    item["source"] = u.source;
    item["start_s"] = u.start_s;
    item["duration_s"] = u.duration_s;
    item["text"] = u.text;
    unsupported.push_back(std::move(item));
  }
  root["unsupported"] = std::move(unsupported);
  return root.dump(2) + "\n";
}

Result<Score> read_native_json(std::string_view text, std::string_view file_name) {
  Result<ordered_json> root = impl::parse_json(text, file_name);
  if (!root) return root.error();
  try {
    return score_from_json(*root, file_name);
  } catch (const nlohmann::json::exception& e) {
    // Out-of-range numbers and the like: still an input error, not a crash.
    return parse_error(file_name, 0, 0, e.what());
  }
}

}  // namespace mw
