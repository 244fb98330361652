#include "laban/labanotationsuite_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>

#include "laban/impl/json_util.h"

namespace mw {
namespace {

using nlohmann::ordered_json;
using P = BodyPart;

struct NamedColumn {
  std::string_view name;
  BodyPart part;
};

constexpr std::array<NamedColumn, 11> kColumns = {{{"head", P::Head},
                                                   {"right elbow", P::ArmUpperRight},
                                                   {"right wrist", P::ArmLowerRight},
                                                   {"left elbow", P::ArmUpperLeft},
                                                   {"left wrist", P::ArmLowerLeft},
                                                   {"left knee", P::LegUpperLeft},
                                                   {"right knee", P::LegUpperRight},
                                                   {"left ankle", P::LegLowerLeft},
                                                   {"right ankle", P::LegLowerRight},
                                                   {"left body", P::BodyLeft},
                                                   {"right body", P::BodyRight}}};

// The columns LabanotationSuite itself writes, in its key order.
constexpr std::array<NamedColumn, 5> kExportColumns = {{{"head", P::Head},
                                                        {"right elbow", P::ArmUpperRight},
                                                        {"right wrist", P::ArmLowerRight},
                                                        {"left elbow", P::ArmUpperLeft},
                                                        {"left wrist", P::ArmLowerLeft}}};

constexpr std::array<std::pair<std::string_view, Direction>, 9> kDirections = {
    {{"Place", Direction::Place},
     {"Forward", Direction::Forward},
     {"Backward", Direction::Backward},
     {"Left", Direction::Left},
     {"Right", Direction::Right},
     {"Left Forward", Direction::LeftForward},
     {"Right Forward", Direction::RightForward},
     {"Left Backward", Direction::LeftBackward},
     {"Right Backward", Direction::RightBackward}}};

std::optional<Direction> direction_from(std::string_view text) {
  for (auto [name, direction] : kDirections) {
    if (name == text) return direction;
  }
  return std::nullopt;
}

std::string_view direction_text(Direction direction) {
  for (auto [name, d] : kDirections) {
    if (d == direction) return name;
  }
  return "Place";
}

// "High", "Normal", "Low"; MoRTE also writes "High o" (a variant mark the model does not hold: the first word counts).
std::optional<Level> level_from(std::string_view text, bool& had_suffix) {
  const auto space = text.find(' ');
  had_suffix = space != std::string_view::npos;
  const std::string_view word = text.substr(0, space);
  if (word == "High") return Level::High;
  if (word == "Normal" || word == "Middle") return Level::Middle;
  if (word == "Low") return Level::Low;
  return std::nullopt;
}

std::string_view level_text(Level level) {
  switch (level) {
    case Level::High:
      return "High";
    case Level::Middle:
      return "Normal";
    case Level::Low:
      return "Low";
  }
  return "Normal";
}

// A number that may be written as a JSON number or a string ("66", "34.0", "-30").
std::optional<double> number_from(const ordered_json& value) {
  if (value.is_number()) return value.get<double>();
  if (!value.is_string()) return std::nullopt;
  const std::string text = value.get<std::string>();
  double out = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return out;
}

// The first element of a one-element array, as LabanotationSuite wraps every value.
const ordered_json* first_of(const ordered_json& keyframe, const char* key) {
  const auto it = keyframe.find(key);
  if (it == keyframe.end()) return nullptr;
  if (it->is_array()) return it->empty() ? nullptr : &(*it)[0];
  return &*it;
}

struct Sign {
  Direction direction;
  Level level;
  bool operator==(const Sign&) const = default;
};

// What a support entry says for one foot: a support symbol, no support (in the air), or something unknown.
struct SupportValue {
  enum Kind { None, Air, Sign_, Unknown } kind = None;
  Sign sign{Direction::Place, Level::Middle};
  std::string text;
  bool operator==(const SupportValue&) const = default;
};

struct Keyframe {
  std::string name;
  std::optional<double> time_ms;
  std::map<BodyPart, Sign> signs;
  std::map<std::string, std::string> unsupported;  // column -> its text
  SupportValue support_left, support_right;
  bool has_support = false;
  double facing_right_deg = 0.0;  // absolute facing, clockwise positive
};

// The text of a value kept as data (an unsupported column, a support's words): parse_json has refused anything
// nested deeper than kMaxJsonDepth, so dumping it is bounded.
std::string join_strings(const ordered_json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (!value.is_array()) return value.dump();
  std::string out;
  for (const ordered_json& item : value) {
    if (!out.empty()) out += ' ';
    out += item.is_string() ? item.get<std::string>() : item.dump();
  }
  return out;
}

Result<Keyframe> read_keyframe(const std::string& name, const ordered_json& item, std::string_view file_name,
                               std::vector<std::string>* warnings) {
  const std::string where = std::string(file_name) + ": " + name;
  if (!item.is_object()) return Error{where + ": a keyframe must be an object"};
  Keyframe keyframe;
  keyframe.name = name;
  if (const ordered_json* time = first_of(item, "start time")) keyframe.time_ms = number_from(*time);

  for (auto it = item.begin(); it != item.end(); ++it) {
    const std::string& key = it.key();
    if (key == "start time" || key == "duration") continue;
    if (key == "rotation") {
      if (!it->is_array() || it->size() < 2 || !(*it)[0].is_string()) {
        return Error{where + ": rotation: expected [\"ToLeft\"|\"ToRight\", angle]"};
      }
      const std::string side = (*it)[0].get<std::string>();
      const std::optional<double> angle = number_from((*it)[1]);
      if (!angle || (side != "ToLeft" && side != "ToRight")) {
        return Error{where + ": rotation: expected [\"ToLeft\"|\"ToRight\", angle], got " + impl::describe_json(*it)};
      }
      keyframe.facing_right_deg = side == "ToRight" ? *angle : -*angle;
      continue;
    }
    if (key == "support") {
      keyframe.has_support = true;
      if (!it->is_array()) return Error{where + ": support: expected a list of [direction, kind, side]"};
      for (const ordered_json& entry : *it) {
        if (!entry.is_array() || entry.size() < 3 || !entry[0].is_string() || !entry[1].is_string() ||
            !entry[2].is_string()) {
          return Error{where + ": support: expected [direction, kind, side], got " + impl::describe_json(entry)};
        }
        const std::string kind = entry[1].get<std::string>(), side = entry[2].get<std::string>();
        SupportValue value;
        value.text = join_strings(entry);
        const std::optional<Direction> direction = direction_from(entry[0].get<std::string>());
        if (kind == "Jump") {
          value.kind = SupportValue::Air;
        } else if ((kind == "Stand" || kind == "Squat Down") && direction) {
          value.kind = SupportValue::Sign_;
          value.sign = {*direction, kind == "Stand" ? Level::Middle : Level::Low};
        } else {
          value.kind = SupportValue::Unknown;
        }
        if (side != "Both" && side != "Left" && side != "Right") {
          return Error{where + ": support: side must be Both, Left or Right, got '" + side + "'"};
        }
        // A jump from one foot still leaves both feet in the air.
        const bool both = side == "Both" || value.kind == SupportValue::Air;
        if (both || side == "Left") keyframe.support_left = value;
        if (both || side == "Right") keyframe.support_right = value;
      }
      continue;
    }
    const auto column =
        std::find_if(kColumns.begin(), kColumns.end(), [&](const NamedColumn& c) { return c.name == key; });
    if (column == kColumns.end()) {
      keyframe.unsupported[key] = join_strings(*it);
      continue;
    }
    if (!it->is_array() || it->size() < 2 || !(*it)[0].is_string() || !(*it)[1].is_string()) {
      return Error{where + ": " + key + ": expected [direction, level], got " + impl::describe_json(*it)};
    }
    const std::string direction_string = (*it)[0].get<std::string>(), level_string = (*it)[1].get<std::string>();
    const std::optional<Direction> direction = direction_from(direction_string);
    bool suffix = false;
    const std::optional<Level> level = level_from(level_string, suffix);
    if (!direction) return Error{where + ": " + key + ": unknown direction '" + direction_string + "'"};
    if (!level) return Error{where + ": " + key + ": unknown level '" + level_string + "'"};
    if (suffix && warnings != nullptr) {
      // Once per file, column and spelling: a MoRTE file writes it in every keyframe.
      const std::string warning = std::string(file_name) + ": " + key + ": level '" + level_string + "' read as '" +
                                  std::string(level_text(*level)) + "'";
      if (std::find(warnings->begin(), warnings->end(), warning) == warnings->end()) warnings->push_back(warning);
    }
    keyframe.signs[column->part] = {*direction, *level};
  }
  return keyframe;
}

// Missing or non-increasing times are spaced evenly between the nearest good neighbours (after the last good time,
// by the median step of the good ones).
void repair_times(std::vector<Keyframe>& keyframes, std::string_view file_name, std::vector<std::string>* warnings) {
  std::vector<bool> good(keyframes.size(), false);
  double last = -1e300;
  for (size_t i = 0; i < keyframes.size(); ++i) {
    const auto& t = keyframes[i].time_ms;
    if (t && std::isfinite(*t) && *t >= 0 && *t > last) {
      good[i] = true;
      last = *t;
    }
  }
  std::vector<double> steps;
  for (size_t i = 1; i < keyframes.size(); ++i) {
    if (good[i] && good[i - 1]) steps.push_back(*keyframes[i].time_ms - *keyframes[i - 1].time_ms);
  }
  double step = 500.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    step = steps[steps.size() / 2];
  }
  for (size_t i = 0; i < keyframes.size(); ++i) {
    if (good[i]) continue;
    size_t end = i;
    while (end < keyframes.size() && !good[end]) ++end;
    const double before = i > 0 ? *keyframes[i - 1].time_ms : 0.0;
    const size_t count = end - i;
    for (size_t k = 0; k < count; ++k) {
      double repaired;
      if (end < keyframes.size()) {
        repaired =
            before + (*keyframes[end].time_ms - before) * static_cast<double>(k + 1) / static_cast<double>(count + 1);
      } else {
        repaired = (i == 0 && k == 0) ? 0.0 : before + step * static_cast<double>(k + 1);
      }
      Keyframe& keyframe = keyframes[i + k];
      if (warnings != nullptr) {
        const std::string was = keyframe.time_ms ? std::to_string(*keyframe.time_ms) : std::string("missing");
        char text[64];
        std::snprintf(text, sizeof text, "%.1f", repaired);
        warnings->push_back(std::string(file_name) + ": " + keyframe.name + ": start time " + was +
                            " does not follow the previous keyframe; using " + text + " ms");
      }
      keyframe.time_ms = repaired;
    }
    i = end - 1;
  }
}

std::string format_ms(double t_s) {
  const double ms = std::round(t_s * 1000.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", ms == 0.0 ? 0.0 : ms);  // no "-0"
  return text;
}

}  // namespace

bool looks_like_labanotationsuite_json(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string_view::npos || text[first] != '{') return false;
  return text.find("\"Position") != std::string_view::npos && text.find("\"start time\"") != std::string_view::npos;
}

namespace {

// The score is the first object-valued member, its key the title; MoRTE adds arrays beside it ("energy_hands").
const ordered_json* find_score_object(const ordered_json& root, std::string& title) {
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (it->is_object()) {
      title = it.key();
      return &*it;
    }
  }
  return nullptr;
}

// The keyframes in file order.
Result<std::vector<Keyframe>> read_keyframes(const ordered_json& keyframes_json, std::string_view file_name,
                                             std::vector<std::string>* warnings) {
  std::vector<Keyframe> keyframes;
  try {
    for (auto it = keyframes_json.begin(); it != keyframes_json.end(); ++it) {
      Result<Keyframe> keyframe = read_keyframe(it.key(), *it, file_name, warnings);
      if (!keyframe) return keyframe.error();
      keyframes.push_back(std::move(*keyframe));
    }
  } catch (const nlohmann::json::exception& e) {
    return parse_error(file_name, 0, 0, e.what());
  }
  return keyframes;
}

// Keyframe k lasts until keyframe k + 1 starts; the last one kLabanotationSuiteLastKeyframe_s.
struct KeyframeTimes {
  const std::vector<Keyframe>& keyframes;

  double start_s(size_t k) const { return *keyframes[k].time_ms / 1000.0; }
  double end_s(size_t k) const {
    return k + 1 < keyframes.size() ? start_s(k + 1) : start_s(k) + kLabanotationSuiteLastKeyframe_s;
  }
};

// Direction columns: runs of equal signs merge into one symbol; a keyframe without the column ends the run.
void add_direction_columns(const std::vector<Keyframe>& keyframes, Score& score) {
  const KeyframeTimes times{keyframes};
  for (const NamedColumn& column : kColumns) {
    std::optional<Symbol> open;
    for (size_t k = 0; k < keyframes.size(); ++k) {
      const auto found = keyframes[k].signs.find(column.part);
      if (found == keyframes[k].signs.end()) {
        if (open) score.symbols.push_back(*open);
        open.reset();
        continue;
      }
      const Sign sign = found->second;
      if (open && open->direction == sign.direction && open->level == sign.level) {
        open->duration_s = times.end_s(k) - open->start_s;
        continue;
      }
      if (open) score.symbols.push_back(*open);
      open = Symbol{column.part, sign.direction, sign.level, times.start_s(k), times.end_s(k) - times.start_s(k)};
    }
    if (open) score.symbols.push_back(*open);
  }
}

// A support column (MoRTE): the same runs; "in the air" leaves the column empty, unknown supports are kept as
// unsupported runs.
void add_support_column(const std::vector<Keyframe>& keyframes, bool left, std::string_view file_name, Score& score) {
  const KeyframeTimes times{keyframes};
  const BodyPart part = left ? P::SupportLeft : P::SupportRight;
  std::optional<Symbol> open;
  std::optional<UnsupportedSymbol> open_unknown;
  auto close = [&]() {
    if (open) score.symbols.push_back(*open);
    if (open_unknown) score.unsupported.push_back(*open_unknown);
    open.reset();
    open_unknown.reset();
  };
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const SupportValue& value = left ? keyframes[k].support_left : keyframes[k].support_right;
    if (value.kind == SupportValue::Sign_) {
      if (open_unknown) close();
      if (open && open->direction == value.sign.direction && open->level == value.sign.level) {
        open->duration_s = times.end_s(k) - open->start_s;
        continue;
      }
      close();
      open = Symbol{part, value.sign.direction, value.sign.level, times.start_s(k), times.end_s(k) - times.start_s(k)};
    } else if (value.kind == SupportValue::Unknown) {
      if (open) close();
      if (open_unknown && open_unknown->text == value.text) {
        open_unknown->duration_s = times.end_s(k) - open_unknown->start_s;
        continue;
      }
      close();
      open_unknown = UnsupportedSymbol{std::string("support ") + (left ? "left" : "right"),
                                       std::string(file_name) + ": " + keyframes[k].name, times.start_s(k),
                                       times.end_s(k) - times.start_s(k), value.text};
    } else {
      close();
    }
  }
  close();
}

// Columns the model lacks ("left foot"): kept as unsupported runs.
void add_unsupported_columns(const std::vector<Keyframe>& keyframes, std::string_view file_name, Score& score) {
  const KeyframeTimes times{keyframes};
  std::map<std::string, UnsupportedSymbol> open_unsupported;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    for (auto it = open_unsupported.begin(); it != open_unsupported.end();) {
      const auto now = keyframes[k].unsupported.find(it->first);
      if (now == keyframes[k].unsupported.end() || now->second != it->second.text) {
        score.unsupported.push_back(it->second);
        it = open_unsupported.erase(it);
      } else {
        it->second.duration_s = times.end_s(k) - it->second.start_s;
        ++it;
      }
    }
    for (const auto& [key, value] : keyframes[k].unsupported) {
      if (open_unsupported.count(key) == 0) {
        open_unsupported[key] = UnsupportedSymbol{key, std::string(file_name) + ": " + keyframes[k].name,
                                                  times.start_s(k), times.end_s(k) - times.start_s(k), value};
      }
    }
  }
  for (auto& [key, value] : open_unsupported) score.unsupported.push_back(value);
}

// Facing: each change between two keyframes is a turn over the time between them.
void add_facing_turns(const std::vector<Keyframe>& keyframes, Score& score) {
  const KeyframeTimes times{keyframes};
  for (size_t k = 1; k < keyframes.size(); ++k) {
    const double change_deg = keyframes[k].facing_right_deg - keyframes[k - 1].facing_right_deg;
    if (change_deg == 0.0) continue;
    Turn turn;
    turn.direction = change_deg > 0 ? TurnDirection::Right : TurnDirection::Left;
    turn.angle_rad = std::abs(change_deg) * std::numbers::pi / 180.0;
    turn.start_s = times.start_s(k - 1);
    turn.duration_s = times.start_s(k) - times.start_s(k - 1);
    score.turns.push_back(turn);
  }
}

// A facing other than zero in the first keyframe is where the score starts, not a turn: reported only.
void report_starting_facing(const Keyframe& first, std::string_view file_name, std::vector<std::string>* warnings) {
  if (first.facing_right_deg != 0.0 && warnings != nullptr) {
    warnings->push_back(std::string(file_name) + ": " + first.name + ": starting facing of " +
                        std::to_string(first.facing_right_deg) + " degrees is not a turn and is not kept");
  }
}

}  // namespace

Result<Score> read_labanotationsuite_json(std::string_view text, std::string_view file_name,
                                          std::vector<std::string>* warnings) {
  Result<ordered_json> parsed = impl::parse_json(text, file_name);
  if (!parsed) return parsed.error();
  const ordered_json& root = *parsed;
  if (!root.is_object()) return parse_error(file_name, 0, 0, "expected an object {\"<title>\": {keyframes}}");

  Score score;
  const ordered_json* keyframes_json = find_score_object(root, score.title);
  if (keyframes_json == nullptr) return parse_error(file_name, 0, 0, "no score object found");
  score.source = "imported from " + std::string(file_name);
  Result<std::vector<Keyframe>> read = read_keyframes(*keyframes_json, file_name, warnings);
  if (!read) return read.error();
  std::vector<Keyframe>& keyframes = *read;
  if (keyframes.empty()) return score;
  repair_times(keyframes, file_name, warnings);

  add_direction_columns(keyframes, score);
  for (const bool left : {true, false}) add_support_column(keyframes, left, file_name, score);
  add_unsupported_columns(keyframes, file_name, score);
  add_facing_turns(keyframes, score);
  report_starting_facing(keyframes[0], file_name, warnings);

  score.normalize();
  if (Status valid = validate_score(score); !valid) return parse_error(file_name, 0, 0, valid.error().message);
  return score;
}

std::string write_labanotationsuite_json(const Score& score) {
  // Keyframe times: every start in the exported columns and every turn boundary.
  std::vector<double> times;
  double end = 0.0;
  bool any = false;
  for (const Symbol& symbol : score.symbols) {
    const bool exported = std::any_of(kExportColumns.begin(), kExportColumns.end(),
                                      [&](const NamedColumn& c) { return c.part == symbol.part; });
    if (!exported) continue;
    times.push_back(symbol.start_s);
    end = std::max(end, symbol.end_s());
    any = true;
  }
  for (const Turn& turn : score.turns) {
    times.push_back(turn.start_s);
    times.push_back(turn.end_s());
    end = std::max(end, turn.end_s());
    any = true;
  }
  std::sort(times.begin(), times.end());
  // Times are written in whole milliseconds: two within half a millisecond are one keyframe.
  std::vector<double> keys;
  for (double t : times) {
    if (keys.empty() || t - keys.back() >= 0.0005) keys.push_back(t);
  }
  // The last keyframe marks the end: the importer gives it kLabanotationSuiteLastKeyframe_s.
  if (any) {
    const double last = end - kLabanotationSuiteLastKeyframe_s;
    while (!keys.empty() && keys.back() > last + 0.0005) keys.pop_back();
    if (keys.empty() || last - keys.back() >= 0.0005) keys.push_back(std::max(last, 0.0));
  }

  auto sign_at = [&](BodyPart part, double t) -> std::pair<Direction, Level> {
    const Symbol* symbol = score.last_symbol_starting_by(part, t + 0.0005);
    if (symbol == nullptr) {
      const std::vector<Symbol> column = score.symbols_of(part);
      if (!column.empty()) return {column.front().direction, column.front().level};
      // LabanotationSuite's neutral values: head forward, arms hanging.
      return part == P::Head ? std::pair{Direction::Forward, Level::Middle} : std::pair{Direction::Place, Level::Low};
    }
    return {symbol->direction, symbol->level};
  };
  auto facing_at = [&](double t) {
    double facing = 0.0;
    for (const Turn& turn : score.turns) {
      if (turn.end_s() <= t + 0.0005) {
        facing += (turn.direction == TurnDirection::Right ? 1.0 : -1.0) * turn.angle_rad * 180.0 / std::numbers::pi;
      }
    }
    return facing;
  };

  ordered_json keyframes = ordered_json::object();
  for (size_t k = 0; k < keys.size(); ++k) {
    const double t = keys[k];
    ordered_json item;
    item["start time"] = ordered_json::array({format_ms(t)});
    item["duration"] = ordered_json::array({k + 1 == keys.size() ? "-1" : "1"});
    for (const NamedColumn& column : kExportColumns) {
      const auto [direction, level] = sign_at(column.part, t);
      item[std::string(column.name)] = ordered_json::array({direction_text(direction), level_text(level)});
    }
    const double facing = facing_at(t);
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.10g", std::abs(facing));
    item["rotation"] = ordered_json::array({facing > 0 ? "ToRight" : "ToLeft", facing == 0.0 ? "0" : angle});
    keyframes["Position" + std::to_string(k)] = std::move(item);
  }
  ordered_json root;
  root[score.title.empty() ? std::string("score") : score.title] = std::move(keyframes);
  return root.dump(4) + "\n";
}

}  // namespace mw
