#include "laban/lbn.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <queue>

#include "motion/text_scan.h"
#include "motion/utf8.h"

namespace mw {
namespace {

using P = BodyPart;

struct Item {
  std::string menu;
  int item = 0, x = 0, y = 0, step = 0, width = 0, height = 0;
  char shading = 'B';
  int line = 0;
  std::string words;  // what follows the shading letter (a text item's words)
  std::string text;   // the line without its comment

  double centre_x() const { return x + width / 2.0; }
  bool contains(const Item& other) const {
    return other.centre_x() >= x && other.centre_x() <= x + width && other.y + other.height / 2.0 >= y &&
           other.y + other.height / 2.0 <= y + height;
  }
};

std::optional<Direction> lbn_direction(int item) {
  switch (item) {
    case 1:
    case 10:
      return Direction::Forward;
    case 2:
      return Direction::RightForward;
    case 3:
      return Direction::Right;
    case 4:
      return Direction::RightBackward;
    case 5:
    case 6:
      return Direction::Backward;
    case 7:
      return Direction::LeftBackward;
    case 8:
      return Direction::Left;
    case 9:
      return Direction::LeftForward;
    case 11:
      return Direction::Place;
    default:
      return std::nullopt;
  }
}

std::optional<Level> lbn_level(char shading) {
  switch (shading) {
    case 'H':
      return Level::High;
    case 'M':
      return Level::Middle;
    case 'L':
      return Level::Low;
    default:
      return std::nullopt;
  }
}

// Splits on blanks; returns the column (1-based) of each field.
std::vector<std::pair<std::string_view, int>> fields_of(std::string_view line) {
  std::vector<std::pair<std::string_view, int>> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    size_t end = i;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r') ++end;
    out.push_back({line.substr(i, end - i), static_cast<int>(i) + 1});
    i = end;
  }
  return out;
}

struct Staff {
  double left = 0, centre = 0, right = 0;
};

// Staves from the `Stav` lines: each centre line (shading L, shorter) with the nearest outer lines either side;
// files without a marked centre line are read in threes by x (left, centre, right). Sorted left to right.
std::vector<Staff> find_staves(const std::vector<Item>& items) {
  std::vector<double> centres, outer, all;
  for (const Item& item : items) {
    if (item.menu != "Stav") continue;
    (item.shading == 'L' ? centres : outer).push_back(item.x);
    all.push_back(item.x);
  }
  std::sort(all.begin(), all.end());
  std::sort(centres.begin(), centres.end());
  std::vector<Staff> staves;
  if (centres.empty() || outer.size() < 2 * centres.size()) {
    for (size_t i = 0; i + 2 < all.size(); i += 3) staves.push_back({all[i], all[i + 1], all[i + 2]});
    return staves;
  }
  // The nearest outer line either side of each centre, by binary search (a file of 100,000 staff lines is read
  // in n log n, not n²).
  std::sort(outer.begin(), outer.end());
  for (double centre : centres) {
    const auto below = std::lower_bound(outer.begin(), outer.end(), centre);
    const auto above = std::upper_bound(outer.begin(), outer.end(), centre);
    if (below != outer.begin() && above != outer.end()) staves.push_back({*(below - 1), centre, *above});
  }
  return staves;
}

// Columns from the distance to the centre line, in units of the staff's half width: support, leg gesture inside
// the staff; body, arm and head outside it. An arm symbol sets both segments of the arm.
std::vector<BodyPart> columns_at(const Staff& staff, double centre_x) {
  const double half = (staff.right - staff.left) / 2;
  const double d = centre_x - staff.centre;
  const double u = std::abs(d) / half;
  const bool left = d < 0;
  if (u < 1.0 / 3.0) return {left ? P::SupportLeft : P::SupportRight};
  if (u < 1.0) return {left ? P::LegUpperLeft : P::LegUpperRight};
  if (u < 1.0 + 9.0 / half) return {left ? P::BodyLeft : P::BodyRight};
  if (u < 1.0 + 48.0 / half) {
    return left ? std::vector<BodyPart>{P::ArmUpperLeft, P::ArmLowerLeft}
                : std::vector<BodyPart>{P::ArmUpperRight, P::ArmLowerRight};
  }
  if (!left) return {P::Head};
  return {};
}

// The amount of a turn in eighths from the pin inside its sign: the pin points where the front of the body ends
// up (a pin numbered as the direction items: 1 forward, 3 right, 5 backward, 8 left...), so a pin to the right in a
// right turn is a quarter, backward a half, forward a whole turn.
std::optional<int> pin_eighths(int pin_item, TurnDirection turn) {
  int clockwise = 0;  // eighths clockwise from forward
  switch (pin_item) {
    case 1:
    case 10:
      clockwise = 0;
      break;
    case 2:
      clockwise = 1;
      break;
    case 3:
      clockwise = 2;
      break;
    case 4:
      clockwise = 3;
      break;
    case 5:
    case 6:
      clockwise = 4;
      break;
    case 7:
      clockwise = 5;
      break;
    case 8:
      clockwise = 6;
      break;
    case 9:
      clockwise = 7;
      break;
    default:
      return std::nullopt;
  }
  const int eighths = turn == TurnDirection::Right ? clockwise : (8 - clockwise) % 8;
  return eighths == 0 ? 8 : eighths;
}

// LED menus held as marks, by the model's name for them.
std::optional<std::string_view> mark_kind(std::string_view menu) {
  if (menu == "Pins") return "pin";
  if (menu == "Limb") return "limb";
  if (menu == "Volm") return "volume";
  if (menu == "Misc") return "misc";
  if (menu == "Ways") return "path";
  return std::nullopt;
}

// Symbols of one column that overlap (hand-placed symbols drift; two starting together are a starting pose and
// the movement from it): of two starting together the shorter comes first and the longer follows it; a symbol
// starting inside another cuts it short. Returns how many were moved or cut.
//
// One sweep per column over the symbols in (start, duration) order, the symbol placed last against the earliest
// not yet placed (a min-heap, since a moved symbol starts again later): the same pairs, in the same order, with the
// same arithmetic as fixing the first overlapping pair of the sorted list and sorting again until none is left, in
// n log n rather than the n² sorts that took minutes for 10,000 coinciding symbols. Ties keep the file's order.
int resolve_overlaps(std::vector<Symbol>& symbols) {
  struct Pending {
    Symbol symbol;
    size_t sequence = 0;  // position in the file's order, for ties
  };
  auto order = [](const Pending& a, const Pending& b) {
    const Symbol &x = a.symbol, &y = b.symbol;
    if (x.dancer != y.dancer) return x.dancer < y.dancer;
    if (x.part != y.part) return x.part < y.part;
    if (x.start_s != y.start_s) return x.start_s < y.start_s;
    if (x.duration_s != y.duration_s) return x.duration_s < y.duration_s;
    return a.sequence < b.sequence;
  };
  std::vector<Pending> sorted;
  sorted.reserve(symbols.size());
  for (size_t i = 0; i < symbols.size(); ++i) sorted.push_back({symbols[i], i});
  std::sort(sorted.begin(), sorted.end(), order);
  auto later = [&](const Pending& a, const Pending& b) { return order(b, a); };
  int changed = 0;
  std::vector<Symbol> resolved;
  resolved.reserve(symbols.size());
  for (size_t begin = 0; begin < sorted.size();) {
    size_t end = begin + 1;
    while (end < sorted.size() && sorted[end].symbol.dancer == sorted[begin].symbol.dancer &&
           sorted[end].symbol.part == sorted[begin].symbol.part) {
      ++end;
    }
    // The column's symbols after the first, earliest on top.
    std::priority_queue<Pending, std::vector<Pending>, decltype(later)> pending(
        later,
        std::vector<Pending>(sorted.begin() + static_cast<long>(begin) + 1, sorted.begin() + static_cast<long>(end)));
    Pending before = sorted[begin];
    while (!pending.empty()) {
      Pending after = pending.top();
      pending.pop();
      if (after.symbol.start_s >= before.symbol.end_s() - 1e-9) {
        resolved.push_back(before.symbol);
        before = std::move(after);
        continue;
      }
      ++changed;
      if (std::abs(after.symbol.start_s - before.symbol.start_s) < 1e-9) {
        // Starting together: the longer follows the shorter, ending where it did (gone if nothing is left).
        const double end_s = after.symbol.end_s();
        after.symbol.start_s = before.symbol.end_s();
        after.symbol.duration_s = end_s - after.symbol.start_s;
        if (after.symbol.duration_s > 1e-9) pending.push(std::move(after));
      } else {
        before.symbol.duration_s = after.symbol.start_s - before.symbol.start_s;
        resolved.push_back(before.symbol);
        before = std::move(after);
      }
    }
    resolved.push_back(before.symbol);
    begin = end;
  }
  symbols = std::move(resolved);
  return changed;
}

}  // namespace

bool looks_like_lbn(std::string_view text) {
  // The first line that is not blank or a comment.
  std::string_view line;
  for (LineCursor cursor(text); cursor.next(line);) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) break;
    line = {};
  }
  const auto fields = fields_of(line);
  if (fields.size() < 8) return false;
  const std::string_view menu = fields[0].first;
  return menu.size() == 4 && std::isupper(static_cast<unsigned char>(menu[0])) &&
         std::all_of(menu.begin() + 1, menu.end(), [](char c) { return std::islower(static_cast<unsigned char>(c)); });
}

// One item a line; `#` starts a comment. Syntax errors name the line and column.
static Result<std::vector<Item>> parse_items(std::string_view text, std::string_view file_name) {
  std::vector<Item> items;
  LineCursor cursor(text);
  std::string_view line;
  while (cursor.next(line)) {
    const int line_number = cursor.line_number();
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto fields = fields_of(line);
    if (fields.empty()) continue;
    if (fields.size() < 8) {
      return parse_error(
          file_name, line_number, fields.back().second,
          "expected 8 fields (menu item x y step width height shading), got " + std::to_string(fields.size()));
    }
    Item item;
    item.menu = std::string(fields[0].first);
    item.line = line_number;
    item.text = std::string(line.substr(0, line.find_last_not_of(" \t\r") + 1));
    int* numbers[] = {&item.item, &item.x, &item.y, &item.step, &item.width, &item.height};
    for (int k = 0; k < 6; ++k) {
      const auto [field, column] = fields[1 + k];
      const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), *numbers[k]);
      if (ec != std::errc() || ptr != field.data() + field.size()) {
        return parse_error(file_name, line_number, column, "expected an integer, got '" + std::string(field) + "'");
      }
    }
    if (fields[7].first.size() != 1) {
      return parse_error(file_name, line_number, fields[7].second,
                         "expected a shading letter, got '" + std::string(fields[7].first) + "'");
    }
    item.shading = fields[7].first[0];
    if (fields.size() > 8) item.words = std::string(line.substr(fields[8].second - 1));
    item.words.erase(item.words.find_last_not_of(" \t\r") + 1);
    items.push_back(std::move(item));
  }

  return items;
}

namespace {

// LED wrote its texts in the machine's 8-bit code page: a file that is not UTF-8 is read as Latin-1 (and said so),
// so that its texts are valid wherever they go (JSON refuses anything else). Returns the text to read: `text`
// itself, or its conversion kept in `converted`.
std::string_view as_utf8(std::string_view text, std::string_view file_name, std::vector<std::string>* warnings,
                         std::string& converted) {
  const auto bad = first_invalid_utf8(text);
  if (!bad) return text;
  const TextPosition at = text_position(text, *bad);
  if (warnings) {
    warnings->push_back(std::string(file_name) + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                        ": not UTF-8; the file is read as Latin-1");
  }
  converted = latin1_to_utf8(text);
  return converted;
}

// The staff whose centre is nearest x (the first of equals); staves are sorted by centre, so a binary search.
int nearest_staff(const std::vector<Staff>& staves, double x) {
  auto first_at_or_after = [&](double centre) {
    return static_cast<size_t>(std::lower_bound(staves.begin(), staves.end(), centre,
                                                [](const Staff& staff, double value) { return staff.centre < value; }) -
                               staves.begin());
  };
  const size_t above = first_at_or_after(x);
  if (above == 0) return 0;
  const size_t below = first_at_or_after(staves[above - 1].centre);  // the first of its equals
  if (above == staves.size()) return static_cast<int>(below);
  return static_cast<int>(std::abs(x - staves[above].centre) < std::abs(x - staves[below].centre) ? above : below);
}

// The heights of the bar lines, lowest first.
std::vector<int> bar_lines(const std::vector<Item>& items) {
  std::vector<int> bars;
  for (const Item& item : items) {
    if (item.menu == "Bars") bars.push_back(item.y);
  }
  std::sort(bars.begin(), bars.end());
  return bars;
}

// Time: y runs up the page from the lowest bar line; a count is four steps, measured from the symbols.
struct TimeScale {
  double origin = 0, px_per_count = 0, seconds_per_count = 0;

  double time_of(int y) const { return std::max(0.0, (y - origin) / px_per_count * seconds_per_count); }
  // A symbol lasts one step at least.
  double duration_of(const Item& item) const { return std::max(1, item.step) / 4.0 * seconds_per_count; }
  // A mark or an unsupported symbol may last no time.
  double span_of(const Item& item) const { return std::max(0, item.step) / 4.0 * seconds_per_count; }
};

TimeScale time_scale(const std::vector<Item>& items, const std::vector<int>& bars, const LbnOptions& options) {
  std::vector<double> per_step;
  for (const Item& item : items) {
    if (item.menu == "Dirn" && item.step > 0) per_step.push_back((item.height + 1.0) / item.step);
  }
  double px_per_step = 6.0;
  if (!per_step.empty()) {
    std::nth_element(per_step.begin(), per_step.begin() + per_step.size() / 2, per_step.end());
    px_per_step = per_step[per_step.size() / 2];
  }
  TimeScale scale;
  scale.px_per_count = 4 * px_per_step;
  scale.origin = bars.empty() ? 0.0 : bars.front();
  scale.seconds_per_count = 60.0 / options.tempo_bpm;
  return scale;
}

// The meter from the median spacing of the bar lines (two at least).
int beats_per_bar(const std::vector<int>& bars, double px_per_count) {
  std::vector<int> spacing;
  for (size_t i = 1; i < bars.size(); ++i) spacing.push_back(bars[i] - bars[i - 1]);
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  return std::max(1, static_cast<int>(std::lround(spacing[spacing.size() / 2] / px_per_count)));
}

// Pins inside a turn sign give its amount: the first pin of the file inside it. Pins are looked up by the height
// of their centre, and a turn sign drawn again at the same place finds the same pin without a search.
class AmountPins {
 public:
  explicit AmountPins(const std::vector<Item>& items) : items_(items) {
    for (size_t j = 0; j < items.size(); ++j) {
      if (items[j].menu == "Pins" && pin_eighths(items[j].item, TurnDirection::Right)) pins_.push_back(j);
    }
    std::stable_sort(pins_.begin(), pins_.end(), [this](size_t a, size_t b) { return height(a) < height(b); });
  }

  // The index of the first amount pin of the file inside the sign.
  std::optional<size_t> first_inside(const Item& sign) {
    const auto [found, inserted] = in_sign_.try_emplace({sign.x, sign.y, sign.width, sign.height});
    if (!inserted) return found->second;
    const auto from = std::lower_bound(pins_.begin(), pins_.end(), double(sign.y),
                                       [this](size_t j, double value) { return height(j) < value; });
    for (auto it = from; it != pins_.end() && height(*it) <= sign.y + sign.height; ++it) {
      if (sign.contains(items_[*it]) && (!found->second || *it < *found->second)) found->second = *it;
    }
    return found->second;
  }

 private:
  double height(size_t j) const { return items_[j].y + items_[j].height / 2.0; }

  const std::vector<Item>& items_;
  std::vector<size_t> pins_;  // items that are amount pins, by the height of their centre
  std::map<std::array<int, 4>, std::optional<size_t>> in_sign_;
};

// One read of an LED score: its items, staves and time scale, and the score they fill.
class LbnReader {
 public:
  LbnReader(const std::vector<Item>& items, const std::vector<Staff>& staves, std::string_view file_name,
            const LbnOptions& options, std::vector<std::string>* warnings)
      : items_(items),
        staves_(staves),
        file_name_(file_name),
        warnings_(warnings),
        pins_(items),
        consumed_(items.size(), false) {
    const std::vector<int> bars = bar_lines(items);
    time_ = time_scale(items, bars, options);
    score_.tempo_bpm = options.tempo_bpm;
    score_.source = "imported from " + std::string(file_name);
    if (staves.size() > 1) {
      for (size_t i = 0; i < staves.size(); ++i) score_.dancers.push_back("dancer " + std::to_string(i + 1));
    }
    if (bars.size() >= 2) score_.beats_per_bar = beats_per_bar(bars, time_.px_per_count);
  }

  // The first pass: turn signs, with the pins inside them that give their amount, and direction symbols.
  void read_turns_and_directions() {
    for (const Item& item : items_) {
      if (item.menu == "Rotn") {
        read_turn(item);
      } else if (item.menu == "Dirn") {
        read_direction(item);
      }
    }
  }

  // The second pass: keys and texts, and the items held as marks (pins no turn sign took among them).
  void read_marks() {
    for (size_t i = 0; i < items_.size(); ++i) {
      const Item& item = items_[i];
      if (consumed_[i] || item.menu == "Stav" || item.menu == "Bars" || item.menu == "Rotn" || item.menu == "Dirn") {
        continue;
      }
      if (item.menu == "Keys") {
        read_key(item);
        continue;
      }
      const std::optional<std::string_view> kind = mark_kind(item.menu);
      if (!kind) {
        keep_unsupported(item, "unknown item kind");
        continue;
      }
      add_mark(item, std::string(*kind), std::string(1, item.shading));
    }
  }

  void report_unsupported() {
    if (warnings_ == nullptr) return;
    for (const auto& [kind, count] : unsupported_counts_) {
      warnings_->push_back(std::string(file_name_) + ": unsupported " + kind + " kept, not notated");
    }
  }

  void resolve_overlapping_symbols() {
    const int resolved = resolve_overlaps(score_.symbols);
    if (resolved > 0 && warnings_ != nullptr) {
      warnings_->push_back(std::string(file_name_) + ": " + std::to_string(resolved) +
                           " direction symbol(s) overlapped another in their column: the later one starts where the "
                           "earlier ends, or cuts it short");
    }
  }

  Result<Score> checked_score() {
    score_.normalize();
    if (Status valid = validate_score(score_); !valid) return parse_error(file_name_, 0, 0, valid.error().message);
    return std::move(score_);
  }

 private:
  int staff_of(const Item& item) const { return nearest_staff(staves_, item.centre_x()); }

  void read_turn(const Item& item) {
    if (item.item != 1 && item.item != 2) {
      keep_unsupported(item, "unknown turn item " + std::to_string(item.item));
      return;
    }
    const int dancer = staff_of(item);
    const Staff& staff = staves_[dancer];
    Turn turn;
    turn.direction = item.item == 1 ? TurnDirection::Left : TurnDirection::Right;
    turn.angle_rad = std::numbers::pi / 2;
    turn.start_s = time_.time_of(item.y);
    turn.duration_s = time_.duration_of(item);
    turn.dancer = dancer;
    turn.support = item.x < staff.centre && item.x + item.width > staff.centre ? TurnSupport::Both
                   : item.centre_x() < staff.centre                            ? TurnSupport::Left
                                                                               : TurnSupport::Right;
    bool amount = false;
    if (const std::optional<size_t> pin = pins_.first_inside(item)) {
      turn.angle_rad = *pin_eighths(items_[*pin].item, turn.direction) * std::numbers::pi / 4;
      consumed_[*pin] = amount = true;
    }
    if (!amount && warnings_ != nullptr) {
      warnings_->push_back(std::string(file_name_) + ":" + std::to_string(item.line) +
                           ": turn sign with no amount pin inside it, read as a quarter turn");
    }
    score_.turns.push_back(turn);
  }

  void read_direction(const Item& item) {
    const std::optional<Direction> direction = lbn_direction(item.item);
    const std::optional<Level> level = lbn_level(item.shading);
    if (!direction || !level) {
      keep_unsupported(item, !direction ? "unknown direction item " + std::to_string(item.item)
                                        : std::string("unknown shading ") + item.shading);
      return;
    }
    const int dancer = staff_of(item);
    const std::vector<BodyPart> parts = columns_at(staves_[dancer], item.centre_x());
    if (parts.empty()) {
      keep_unsupported(item, "no column at this x");
      return;
    }
    for (BodyPart part : parts) {
      score_.symbols.push_back(
          Symbol{part, *direction, *level, time_.time_of(item.y), time_.duration_of(item), dancer});
    }
  }

  void read_key(const Item& item) {
    const bool number = !item.words.empty() && std::all_of(item.words.begin(), item.words.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c));
    });
    // Bar numbers beside the staff are drawn from the bars; other words are the title (the first), or texts.
    if (item.item == 1 && number && item.x < staves_.front().left) return;
    if (item.item == 1 && !item.words.empty() && !number && score_.title.empty()) {
      score_.title = item.words;
      return;
    }
    add_mark(item, item.item == 1 ? "text" : "key", item.words.empty() ? std::string(1, item.shading) : item.words);
  }

  void keep_unsupported(const Item& item, const std::string& why) {
    UnsupportedSymbol u;
    u.kind = item.menu;
    u.source = std::string(file_name_) + ":" + std::to_string(item.line);
    u.start_s = time_.time_of(item.y);
    u.duration_s = time_.span_of(item);
    u.text = item.text + (why.empty() ? "" : " (" + why + ")");
    score_.unsupported.push_back(u);
    ++unsupported_counts_[item.menu + (why.empty() ? "" : " (" + why + ")") + " at line " + std::to_string(item.line)];
  }

  void add_mark(const Item& item, const std::string& kind, std::string words) {
    const int dancer = staff_of(item);
    const std::vector<BodyPart> parts = columns_at(staves_[dancer], item.centre_x());
    score_.marks.push_back(Mark{kind, item.item, parts.empty() ? std::nullopt : std::optional<BodyPart>(parts.front()),
                                time_.time_of(item.y), time_.span_of(item), dancer, std::move(words)});
  }

  const std::vector<Item>& items_;
  const std::vector<Staff>& staves_;
  std::string_view file_name_;
  std::vector<std::string>* warnings_;
  AmountPins pins_;
  std::vector<bool> consumed_;  // pins taken by a turn sign
  TimeScale time_;
  Score score_;
  std::map<std::string, int> unsupported_counts_;
};

}  // namespace

Result<Score> read_lbn(std::string_view text, std::string_view file_name, const LbnOptions& options,
                       std::vector<std::string>* warnings) {
  std::string converted;
  text = as_utf8(text, file_name, warnings, converted);
  auto parsed = parse_items(text, file_name);
  if (!parsed) return parsed.error();
  const std::vector<Staff> staves = find_staves(*parsed);
  if (staves.empty()) return parse_error(file_name, 0, 0, "no staff: expected three Stav lines");
  LbnReader reader(*parsed, staves, file_name, options, warnings);
  reader.read_turns_and_directions();
  reader.read_marks();
  reader.report_unsupported();
  reader.resolve_overlapping_symbols();
  return reader.checked_score();
}

}  // namespace mw
