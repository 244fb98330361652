#include "laban/score.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "motion/text_scan.h"

namespace mw {
namespace {

using P = BodyPart;

constexpr std::array<BodyPart, kBodyPartCount> kAllParts = {
    P::SupportLeft,   P::SupportRight,  P::LegUpperLeft, P::LegUpperRight, P::LegLowerLeft,
    P::LegLowerRight, P::BodyLeft,      P::BodyRight,    P::ArmUpperLeft,  P::ArmUpperRight,
    P::ArmLowerLeft,  P::ArmLowerRight, P::Head};

// Left half mirrors the right half about the centre line; the head column sits right of the right arm.
constexpr std::array<BodyPart, kBodyPartCount> kStaffOrder = {
    P::ArmLowerLeft,  P::ArmUpperLeft,  P::BodyLeft,      P::LegLowerLeft,  P::LegUpperLeft,
    P::SupportLeft,   P::SupportRight,  P::LegUpperRight, P::LegLowerRight, P::BodyRight,
    P::ArmUpperRight, P::ArmLowerRight, P::Head};

constexpr std::array<std::string_view, kBodyPartCount> kPartNames = {
    "support.left", "support.right", "leg.upper.left", "leg.upper.right", "leg.lower.left", "leg.lower.right",
    "body.left",    "body.right",    "arm.upper.left", "arm.upper.right", "arm.lower.left", "arm.lower.right",
    "head"};

constexpr std::array<std::string_view, kDirectionCount> kDirectionNames = {
    "place",        "forward",       "backward",      "left",          "right",
    "left-forward", "right-forward", "left-backward", "right-backward"};

constexpr std::array<std::string_view, 3> kLevelNames = {"high", "middle", "low"};

constexpr std::array<std::string_view, 4> kTurnSupportNames = {"both", "left", "right", "air"};

template <class E, size_t N>
Result<E> find_name(const std::array<std::string_view, N>& names, std::string_view what, std::string_view name) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  return unknown_name_error(what, name, names);
}

std::string seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", t);
  return buffer;
}

}  // namespace

std::span<const BodyPart> all_body_parts() { return kAllParts; }
std::span<const BodyPart> staff_order() { return kStaffOrder; }

std::string_view body_part_name(BodyPart part) { return kPartNames[static_cast<int>(part)]; }
std::string_view direction_name(Direction direction) { return kDirectionNames[static_cast<int>(direction)]; }
std::string_view level_name(Level level) { return kLevelNames[static_cast<int>(level)]; }

Result<BodyPart> parse_body_part(std::string_view name) {
  // Shorthands: "arm.left" is the upper arm (the arm's main direction), "leg.left" the thigh.
  if (name == "arm.left") return P::ArmUpperLeft;
  if (name == "arm.right") return P::ArmUpperRight;
  if (name == "leg.left") return P::LegUpperLeft;
  if (name == "leg.right") return P::LegUpperRight;
  return find_name<BodyPart>(kPartNames, "body part", name);
}

Result<Direction> parse_direction(std::string_view name) {
  return find_name<Direction>(kDirectionNames, "direction", name);
}

Result<Level> parse_level(std::string_view name) {
  if (name == "mid" || name == "normal") return Level::Middle;
  return find_name<Level>(kLevelNames, "level", name);
}

bool is_left(BodyPart part) {
  switch (part) {
    case P::SupportLeft:
    case P::LegUpperLeft:
    case P::LegLowerLeft:
    case P::BodyLeft:
    case P::ArmUpperLeft:
    case P::ArmLowerLeft:
      return true;
    default:
      return false;
  }
}

bool is_support(BodyPart part) { return part == P::SupportLeft || part == P::SupportRight; }

bool is_arm(BodyPart part) {
  return part == P::ArmUpperLeft || part == P::ArmUpperRight || part == P::ArmLowerLeft || part == P::ArmLowerRight;
}

bool is_leg_gesture(BodyPart part) {
  return part == P::LegUpperLeft || part == P::LegUpperRight || part == P::LegLowerLeft || part == P::LegLowerRight;
}

BodyPart mirrored(BodyPart part) {
  if (part == P::Head) return part;
  // Left and right parts alternate in the enum.
  const int index = static_cast<int>(part);
  return static_cast<BodyPart>(index % 2 == 0 ? index + 1 : index - 1);
}

double Score::duration_s() const {
  double end = 0.0;
  for (const Symbol& symbol : symbols) end = std::max(end, symbol.end_s());
  for (const Turn& turn : turns) end = std::max(end, turn.end_s());
  for (const Hold& hold : holds) end = std::max(end, hold.end_s());
  for (const Mark& mark : marks) end = std::max(end, mark.start_s + mark.duration_s);
  return end;
}

std::string_view turn_support_name(TurnSupport support) { return kTurnSupportNames[static_cast<int>(support)]; }

Result<TurnSupport> parse_turn_support(std::string_view name) {
  return find_name<TurnSupport>(kTurnSupportNames, "turn support", name);
}

void Score::normalize() {
  std::stable_sort(symbols.begin(), symbols.end(), [](const Symbol& a, const Symbol& b) {
    if (a.dancer != b.dancer) return a.dancer < b.dancer;
    if (a.part != b.part) return a.part < b.part;
    return a.start_s < b.start_s;
  });
  std::stable_sort(holds.begin(), holds.end(), [](const Hold& a, const Hold& b) {
    if (a.dancer != b.dancer) return a.dancer < b.dancer;
    if (a.part != b.part) return a.part < b.part;
    return a.start_s < b.start_s;
  });
  std::stable_sort(marks.begin(), marks.end(), [](const Mark& a, const Mark& b) {
    if (a.dancer != b.dancer) return a.dancer < b.dancer;
    return a.start_s < b.start_s;
  });
  std::stable_sort(turns.begin(), turns.end(), [](const Turn& a, const Turn& b) {
    if (a.dancer != b.dancer) return a.dancer < b.dancer;
    return a.start_s < b.start_s;
  });
}

const Symbol* Score::symbol_at(BodyPart part, double t_s) const {
  const Symbol* found = last_symbol_starting_by(part, t_s);
  return found != nullptr && t_s < found->end_s() ? found : nullptr;
}

const Symbol* Score::last_symbol_starting_by(BodyPart part, double t_s) const {
  const Symbol* found = nullptr;
  for (const Symbol& symbol : symbols) {
    if (symbol.part == part && symbol.start_s <= t_s && (found == nullptr || symbol.start_s >= found->start_s)) {
      found = &symbol;
    }
  }
  return found;
}

std::vector<Symbol> Score::symbols_of(BodyPart part, int dancer) const {
  std::vector<Symbol> out;
  for (const Symbol& symbol : symbols) {
    if (symbol.part == part && (dancer < 0 || symbol.dancer == dancer)) out.push_back(symbol);
  }
  std::stable_sort(out.begin(), out.end(), [](const Symbol& a, const Symbol& b) { return a.start_s < b.start_s; });
  return out;
}

std::string describe(const Symbol& symbol) {
  return std::string(body_part_name(symbol.part)) + " " + std::string(direction_name(symbol.direction)) + " " +
         std::string(level_name(symbol.level)) + " at " + seconds(symbol.start_s) + " lasting " +
         seconds(symbol.duration_s);
}

Status validate_score(const Score& score) {
  if (!(score.tempo_bpm > 0) || !std::isfinite(score.tempo_bpm)) {
    return Error{"score tempo_bpm must be > 0, got " + std::to_string(score.tempo_bpm)};
  }
  if (score.beats_per_bar < 1) {
    return Error{"score beats_per_bar must be >= 1, got " + std::to_string(score.beats_per_bar)};
  }
  if (Status bounded = validate_score_bounds(score); !bounded) return bounded;
  for (const Symbol& symbol : score.symbols) {
    if (!std::isfinite(symbol.start_s) || symbol.start_s < 0) {
      return Error{"symbol " + describe(symbol) + ": start must be finite and >= 0"};
    }
    if (!std::isfinite(symbol.duration_s) || !(symbol.duration_s > 0)) {
      return Error{"symbol " + describe(symbol) + ": duration must be > 0"};
    }
  }
  for (int dancer = 0; dancer < score.dancer_count(); ++dancer) {
    for (BodyPart part : all_body_parts()) {
      const std::vector<Symbol> column = score.symbols_of(part, dancer);
      for (size_t i = 1; i < column.size(); ++i) {
        // A microsecond of slack: times that went through milliseconds in a file may touch with rounding.
        if (column[i].start_s < column[i - 1].end_s() - 1e-6) {
          return Error{"symbol " + describe(column[i]) + " overlaps " + describe(column[i - 1])};
        }
      }
    }
  }
  for (const Symbol& symbol : score.symbols) {
    if (symbol.dancer < 0 || symbol.dancer >= score.dancer_count()) {
      return Error{"symbol " + describe(symbol) + ": dancer " + std::to_string(symbol.dancer) + " of " +
                   std::to_string(score.dancer_count())};
    }
  }
  for (const Hold& hold : score.holds) {
    const std::string name = "hold in " + std::string(body_part_name(hold.part)) + " at " + seconds(hold.start_s);
    if (!is_support(hold.part)) return Error{name + ": a hold belongs in a support column"};
    if (!std::isfinite(hold.start_s) || hold.start_s < 0) return Error{name + ": start must be finite and >= 0"};
    if (!std::isfinite(hold.duration_s) || !(hold.duration_s > 0)) return Error{name + ": duration must be > 0"};
    if (hold.dancer < 0 || hold.dancer >= score.dancer_count()) return Error{name + ": no such dancer"};
  }
  for (const Mark& mark : score.marks) {
    const std::string name = mark.kind + " mark at " + seconds(mark.start_s);
    if (!std::isfinite(mark.start_s) || mark.start_s < 0) return Error{name + ": start must be finite and >= 0"};
    if (!std::isfinite(mark.duration_s) || mark.duration_s < 0) return Error{name + ": duration must be >= 0"};
    if (mark.dancer < 0 || mark.dancer >= score.dancer_count()) return Error{name + ": no such dancer"};
  }
  for (const Turn& turn : score.turns) {
    const std::string name = "turn at " + seconds(turn.start_s);
    if (!std::isfinite(turn.start_s) || turn.start_s < 0) return Error{name + ": start must be finite and >= 0"};
    if (!std::isfinite(turn.duration_s) || !(turn.duration_s > 0)) return Error{name + ": duration must be > 0"};
    if (!std::isfinite(turn.angle_rad) || !(turn.angle_rad > 0)) return Error{name + ": angle must be > 0"};
    if (turn.dancer < 0 || turn.dancer >= score.dancer_count()) return Error{name + ": no such dancer"};
  }
  return {};
}

// ---- bounds (issue 16) -----------------------------------------------------------------------------------------
// One function, apart from the checks of the notation above: a span, a tempo or a bar count out of these bounds
// is not a dance but a file crafted to make render or storage run for minutes.
Status validate_score_bounds(const Score& score) {
  char text[160];
  if (!(score.tempo_bpm >= kMinTempoBpm && score.tempo_bpm <= kMaxTempoBpm)) {
    std::snprintf(text, sizeof text, "score tempo_bpm %.6g is outside %g-%g", score.tempo_bpm, kMinTempoBpm,
                  kMaxTempoBpm);
    return Error{text};
  }
  if (score.beats_per_bar > kMaxBeatsPerBar) {
    return Error{"score beats_per_bar " + std::to_string(score.beats_per_bar) + " is over " +
                 std::to_string(kMaxBeatsPerBar)};
  }
  auto past_span = [&](double start_s, double duration_s) { return !(start_s + duration_s <= kMaxScoreSpanS); };
  for (const Symbol& symbol : score.symbols) {
    if (past_span(symbol.start_s, symbol.duration_s)) {
      return Error{"symbol " + describe(symbol) + ": ends after 24 hours, the longest score this build keeps"};
    }
  }
  for (const Turn& turn : score.turns) {
    if (past_span(turn.start_s, turn.duration_s)) {
      return Error{"turn at " + seconds(turn.start_s) + ": ends after 24 hours, the longest score this build keeps"};
    }
  }
  for (const UnsupportedSymbol& symbol : score.unsupported) {
    if (past_span(symbol.start_s, symbol.duration_s)) {
      return Error{symbol.kind + " at " + seconds(symbol.start_s) + " (" + symbol.source +
                   "): ends after 24 hours, the longest score this build keeps"};
    }
  }
  const double bars = score.duration_s() / score.bar_duration_s();
  if (bars > kMaxBarCount) {
    std::snprintf(text, sizeof text, "score spans %.0f bars at %g bpm, %d beats a bar; at most %.0f", bars,
                  score.tempo_bpm, score.beats_per_bar, kMaxBarCount);
    return Error{text};
  }
  return {};
}

}  // namespace mw
