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

Result<Score> score_from_json(const ordered_json& root, std::string_view file_name) {
  if (!root.is_object()) return field_error(file_name, "(top)", "a score is a JSON object");
  std::string format;
  if (auto e = get_string(root, "format", format); !e.empty()) return field_error(file_name, "(top)", e);
  if (format != kNativeScoreFormat) {
    return field_error(file_name, "format", "expected '" + std::string(kNativeScoreFormat) + "', got '" + format + "'");
  }
  double version = 0;
  if (auto e = get_number(root, "version", version); !e.empty()) return field_error(file_name, "(top)", e);
  if (version != kNativeScoreVersion) {
    return field_error(file_name, "version",
                       "unsupported version " + root["version"].dump() + " (this build reads " +
                           std::to_string(kNativeScoreVersion) + ")");
  }

  Score score;
  if (auto it = root.find("title"); it != root.end() && it->is_string()) score.title = it->get<std::string>();
  if (auto it = root.find("source"); it != root.end() && it->is_string()) score.source = it->get<std::string>();
  for (const char* key : {"take_id", "clip_id"}) {
    const auto it = root.find(key);
    if (it == root.end() || it->is_null()) continue;
    if (!it->is_number_integer()) return field_error(file_name, key, "must be an integer or null");
    (std::string_view(key) == "take_id" ? score.take_id : score.clip_id) = it->get<std::int64_t>();
  }
  if (auto e = get_number(root, "tempo_bpm", score.tempo_bpm); !e.empty()) return field_error(file_name, "(top)", e);
  if (auto it = root.find("beats_per_bar"); it == root.end() || !it->is_number_integer()) {
    return field_error(file_name, "beats_per_bar", "missing or not an integer");
  } else {
    score.beats_per_bar = it->get<int>();
  }

  if (const auto dancers = root.find("dancers"); dancers != root.end()) {
    if (!dancers->is_array()) return field_error(file_name, "dancers", "must be an array of names");
    for (const ordered_json& name : *dancers) {
      if (!name.is_string()) return field_error(file_name, "dancers", "must be an array of names");
      score.dancers.push_back(name.get<std::string>());
    }
  }
  // "dancer": an index into "dancers", 0 when absent.
  auto get_dancer = [&](const ordered_json& item, const std::string& field, int& out) -> std::optional<Error> {
    const auto it = item.find("dancer");
    if (it == item.end()) return std::nullopt;
    if (!it->is_number_integer() || it->get<int>() < 0 || it->get<int>() >= score.dancer_count()) {
      return field_error(file_name, field + ".dancer",
                         "must be an index into dancers (0 to " + std::to_string(score.dancer_count() - 1) + ")");
    }
    out = it->get<int>();
    return std::nullopt;
  };

  const auto symbols = root.find("symbols");
  if (symbols == root.end() || !symbols->is_array())
    return field_error(file_name, "symbols", "missing or not an array");
  for (size_t i = 0; i < symbols->size(); ++i) {
    const ordered_json& item = (*symbols)[i];
    const std::string field = "symbols[" + std::to_string(i) + "]";
    if (!item.is_object()) return field_error(file_name, field, "must be an object");
    Symbol symbol;
    std::string part, direction, level;
    for (auto [key, out] : {std::pair{"part", &part}, {"direction", &direction}, {"level", &level}}) {
      if (auto e = get_string(item, key, *out); !e.empty()) return field_error(file_name, field, e);
    }
    const auto p = parse_body_part(part);
    if (!p || body_part_name(*p) != part)
      return field_error(file_name, field + ".part", "unknown body part '" + part + "'");
    const auto d = parse_direction(direction);
    if (!d) return field_error(file_name, field + ".direction", "unknown direction '" + direction + "'");
    const auto l = parse_level(level);
    if (!l || level_name(*l) != level) return field_error(file_name, field + ".level", "unknown level '" + level + "'");
    symbol.part = *p;
    symbol.direction = *d;
    symbol.level = *l;
    if (auto e = get_number(item, "start_s", symbol.start_s); !e.empty()) return field_error(file_name, field, e);
    if (auto e = get_number(item, "duration_s", symbol.duration_s); !e.empty()) return field_error(file_name, field, e);
    if (auto e = get_dancer(item, field, symbol.dancer)) return *e;
    score.symbols.push_back(symbol);
  }

  if (const auto turns = root.find("turns"); turns != root.end()) {
    if (!turns->is_array()) return field_error(file_name, "turns", "must be an array");
    for (size_t i = 0; i < turns->size(); ++i) {
      const ordered_json& item = (*turns)[i];
      const std::string field = "turns[" + std::to_string(i) + "]";
      if (!item.is_object()) return field_error(file_name, field, "must be an object");
      Turn turn;
      std::string direction;
      if (auto e = get_string(item, "direction", direction); !e.empty()) return field_error(file_name, field, e);
      if (direction == "left") {
        turn.direction = TurnDirection::Left;
      } else if (direction == "right") {
        turn.direction = TurnDirection::Right;
      } else {
        return field_error(file_name, field + ".direction", "expected 'left' or 'right', got '" + direction + "'");
      }
      if (auto e = get_number(item, "angle_rad", turn.angle_rad); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "start_s", turn.start_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "duration_s", turn.duration_s); !e.empty()) return field_error(file_name, field, e);
      if (const auto support = item.find("support"); support != item.end()) {
        const Result<TurnSupport> parsed =
            support->is_string() ? parse_turn_support(support->get<std::string>()) : Result<TurnSupport>(Error{});
        if (!parsed) return field_error(file_name, field + ".support", "expected 'both', 'left', 'right' or 'air'");
        turn.support = *parsed;
      }
      if (auto e = get_dancer(item, field, turn.dancer)) return *e;
      score.turns.push_back(turn);
    }
  }

  if (const auto holds = root.find("holds"); holds != root.end()) {
    if (!holds->is_array()) return field_error(file_name, "holds", "must be an array");
    for (size_t i = 0; i < holds->size(); ++i) {
      const ordered_json& item = (*holds)[i];
      const std::string field = "holds[" + std::to_string(i) + "]";
      if (!item.is_object()) return field_error(file_name, field, "must be an object");
      Hold hold;
      std::string part;
      if (auto e = get_string(item, "part", part); !e.empty()) return field_error(file_name, field, e);
      const auto p = parse_body_part(part);
      if (!p || !is_support(*p) || body_part_name(*p) != part) {
        return field_error(file_name, field + ".part", "expected support.left or support.right, got '" + part + "'");
      }
      hold.part = *p;
      if (auto e = get_number(item, "start_s", hold.start_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "duration_s", hold.duration_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_dancer(item, field, hold.dancer)) return *e;
      score.holds.push_back(hold);
    }
  }
  if (const auto marks = root.find("marks"); marks != root.end()) {
    if (!marks->is_array()) return field_error(file_name, "marks", "must be an array");
    for (size_t i = 0; i < marks->size(); ++i) {
      const ordered_json& item = (*marks)[i];
      const std::string field = "marks[" + std::to_string(i) + "]";
      if (!item.is_object()) return field_error(file_name, field, "must be an object");
      Mark mark;
      if (auto e = get_string(item, "kind", mark.kind); !e.empty()) return field_error(file_name, field, e);
      double code = 0;
      if (auto e = get_number(item, "code", code); !e.empty()) return field_error(file_name, field, e);
      mark.code = static_cast<int>(code);
      if (const auto part = item.find("part"); part != item.end() && !part->is_null()) {
        const Result<BodyPart> p =
            part->is_string() ? parse_body_part(part->get<std::string>()) : Result<BodyPart>(Error{});
        if (!p || body_part_name(*p) != part->get<std::string>()) {
          return field_error(file_name, field + ".part", "unknown body part " + part->dump());
        }
        mark.part = *p;
      }
      if (auto e = get_number(item, "start_s", mark.start_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "duration_s", mark.duration_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_string(item, "text", mark.text); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_dancer(item, field, mark.dancer)) return *e;
      score.marks.push_back(mark);
    }
  }
  if (const auto unsupported = root.find("unsupported"); unsupported != root.end()) {
    if (!unsupported->is_array()) return field_error(file_name, "unsupported", "must be an array");
    for (size_t i = 0; i < unsupported->size(); ++i) {
      const ordered_json& item = (*unsupported)[i];
      const std::string field = "unsupported[" + std::to_string(i) + "]";
      if (!item.is_object()) return field_error(file_name, field, "must be an object");
      UnsupportedSymbol u;
      if (auto e = get_string(item, "kind", u.kind); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_string(item, "source", u.source); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_string(item, "text", u.text); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "start_s", u.start_s); !e.empty()) return field_error(file_name, field, e);
      if (auto e = get_number(item, "duration_s", u.duration_s); !e.empty()) return field_error(file_name, field, e);
      score.unsupported.push_back(u);
    }
  }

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
