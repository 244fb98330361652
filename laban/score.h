// The Labanotation score model: columns (body parts), direction symbols, turn signs, tempo and meter.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

// Columns of the staff. Arms and legs are split into their two segments, as LabanotationSuite's "elbow" (upper
// arm: shoulder to elbow) and "wrist" (forearm: elbow to wrist) columns and MoRTE-Laban's "knee" (thigh) and
// "ankle" (lower leg) columns are.
enum class BodyPart : unsigned char {
  SupportLeft,
  SupportRight,
  LegUpperLeft,
  LegUpperRight,
  LegLowerLeft,
  LegLowerRight,
  BodyLeft,
  BodyRight,
  ArmUpperLeft,
  ArmUpperRight,
  ArmLowerLeft,
  ArmLowerRight,
  Head,
};
inline constexpr int kBodyPartCount = 13;

enum class Direction : unsigned char {
  Place,
  Forward,
  Backward,
  Left,
  Right,
  LeftForward,
  RightForward,
  LeftBackward,
  RightBackward,
};
inline constexpr int kDirectionCount = 9;

enum class Level : unsigned char { High, Middle, Low };

std::span<const BodyPart> all_body_parts();
// Staff order from left to right, as a notator draws the columns (head at the far right).
std::span<const BodyPart> staff_order();

// Names used by the native JSON, the query language and the symbol table: "arm.upper.left", "support.right",
// "head"; "forward", "left-forward"; "high", "middle", "low".
std::string_view body_part_name(BodyPart part);
std::string_view direction_name(Direction direction);
std::string_view level_name(Level level);
// The parsers also take the shorthands "arm.left" (the upper arm), "leg.left" (the thigh) and "mid" or "normal"
// (middle); their errors list the names.
Result<BodyPart> parse_body_part(std::string_view name);
Result<Direction> parse_direction(std::string_view name);
Result<Level> parse_level(std::string_view name);

bool is_left(BodyPart part);
bool is_support(BodyPart part);
bool is_arm(BodyPart part);
bool is_leg_gesture(BodyPart part);
// The same part on the other side (Head stays Head).
BodyPart mirrored(BodyPart part);

// A direction symbol: where the body part points (or, in a support column, where the weight goes) and how high.
struct Symbol {
  BodyPart part = BodyPart::Head;
  Direction direction = Direction::Place;
  Level level = Level::Middle;
  double start_s = 0.0;
  double duration_s = 0.0;
  int dancer = 0;  // index into Score::dancers (0 when the score has one dancer)

  double end_s() const { return start_s + duration_s; }
  bool same_sign(const Symbol& other) const {
    return part == other.part && direction == other.direction && level == other.level && dancer == other.dancer;
  }
  bool operator==(const Symbol&) const = default;
};

enum class TurnDirection : unsigned char { Left, Right };  // counter-clockwise, clockwise seen from above

// What the body turns on: a pivot on one foot is written in that foot's support column, a turn on both feet across
// both, a turn in the air (during a jump) between them.
enum class TurnSupport : unsigned char { Both, Left, Right, Air };
std::string_view turn_support_name(TurnSupport support);  // "both", "left", "right", "air"
Result<TurnSupport> parse_turn_support(std::string_view name);

// A turn sign in the support columns: the whole body turns by angle_rad (> 0) in the given direction.
struct Turn {
  TurnDirection direction = TurnDirection::Left;
  double angle_rad = 0.0;
  double start_s = 0.0;
  double duration_s = 0.0;
  TurnSupport support = TurnSupport::Both;
  int dancer = 0;  // index into Score::dancers (0 when the score has one dancer)

  double end_s() const { return start_s + duration_s; }
  bool operator==(const Turn&) const = default;
};

// A hold sign (the retention circle) in a support column: the weight stays on that foot, where the last step put
// it, while nothing else happens. An empty support column is a jump; a hold is how a notator writes standing.
struct Hold {
  BodyPart part = BodyPart::SupportLeft;
  double start_s = 0.0;
  double duration_s = 0.0;
  int dancer = 0;

  double end_s() const { return start_s + duration_s; }
  bool operator==(const Hold&) const = default;
};

// A sign held by its place on the staff (a column, a time) for drawing and for converting, without a meaning the
// model acts on: a pin, a body-part (limb) sign, a space-measurement (volume) sign, a path sign, a key or text.
struct Mark {
  std::string kind;              // "pin", "limb", "volume", "misc", "path", "key", "text"
  int code = 0;                  // the source's item number within its kind
  std::optional<BodyPart> part;  // the column it stands in; none beside the staff
  double start_s = 0.0;
  double duration_s = 0.0;  // may be 0
  int dancer = 0;
  std::string text;  // a text's words; else the source's shading letter
  bool operator==(const Mark&) const = default;
};

// A symbol an importer read but the model cannot hold (a path sign, a pin, a key signature...): kept, with where
// it came from, so nothing is dropped silently.
struct UnsupportedSymbol {
  std::string kind;    // the source's name for it ("Pins", "Volm")
  std::string source;  // "turn1.lbn:11"
  double start_s = 0.0;
  double duration_s = 0.0;
  std::string text;  // the source's own text for it
  bool operator==(const UnsupportedSymbol&) const = default;
};

struct Score {
  std::string title;
  std::optional<std::int64_t> take_id;  // what the score notates, when it is in a library
  std::optional<std::int64_t> clip_id;
  std::string source;  // where it came from: "generated from walk.bvh", "imported from x.json"
  // Whose motion it notates, under what licence (workflow/motion_credit.h): set by `laban export` so that the
  // licence travels with the file; written in native JSON only when set.
  std::string credit;
  double tempo_bpm = 120.0;     // beats per minute, for bar lines
  int beats_per_bar = 4;        // meter
  std::vector<Symbol> symbols;  // kept sorted by (part, start_s) by normalize()
  std::vector<Turn> turns;      // sorted by start_s
  std::vector<Hold> holds;      // sorted by (part, start_s)
  std::vector<Mark> marks;      // sorted by (dancer, start_s)
  // The dancers' names when the score notates several (one staff each, drawn side by side); empty for one dancer.
  // Symbols, turns and holds name their dancer by index.
  std::vector<std::string> dancers;
  std::vector<UnsupportedSymbol> unsupported;

  int dancer_count() const { return dancers.empty() ? 1 : static_cast<int>(dancers.size()); }
  // The latest end over symbols, turns, holds and marks (0 for an empty score).
  double duration_s() const;
  double bar_duration_s() const { return beats_per_bar * 60.0 / tempo_bpm; }
  // Sorts symbols and holds by (dancer, part, start) and turns by (dancer, start).
  void normalize();
  // The symbol of `part` that holds at time t (start <= t < end), if any.
  const Symbol* symbol_at(BodyPart part, double t_s) const;
  // The last symbol of `part` starting at or before t, whether or not it still holds.
  const Symbol* last_symbol_starting_by(BodyPart part, double t_s) const;
  // The symbols of one column, by start; of every dancer unless one is given.
  std::vector<Symbol> symbols_of(BodyPart part, int dancer = -1) const;
  bool operator==(const Score&) const = default;
};

// Checks durations (> 0), start times (finite, >= 0), no two symbols of one column overlapping, turn angles,
// tempo and meter, and the bounds below (validate_score_bounds). The message names the offending symbol
// ("arm.upper.left symbol at 1.250 s overlaps ...").
Status validate_score(const Score& score);

// The bounds of a score (docs/formats.md, "Limits"), so that what one reader accepts every command can render and
// store: nothing ends after kMaxScoreSpanS, tempo and meter are in range, and the span has at most kMaxBarCount bars.
inline constexpr double kMaxScoreSpanS = 24 * 3600.0;  // 24 hours
inline constexpr double kMinTempoBpm = 1.0;
inline constexpr double kMaxTempoBpm = 1000.0;
inline constexpr int kMaxBeatsPerBar = 64;
inline constexpr double kMaxBarCount = 100000;
Status validate_score_bounds(const Score& score);

// "arm.upper.left forward high 1.250 s + 0.500 s": how errors and reports name a symbol.
std::string describe(const Symbol& symbol);

}  // namespace mw
