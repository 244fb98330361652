#include "laban/svg_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <vector>

namespace mw {
namespace {

using P = BodyPart;

std::string fmt(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Column labels under the staff, written out (drawn turned upright so they fit the column).
const char* column_label(BodyPart part) {
  switch (part) {
    case P::SupportLeft:
    case P::SupportRight:
      return "support";
    case P::LegUpperLeft:
    case P::LegUpperRight:
      return "thigh";
    case P::LegLowerLeft:
    case P::LegLowerRight:
      return "lower leg";
    case P::BodyLeft:
    case P::BodyRight:
      return "body";
    case P::ArmUpperLeft:
    case P::ArmUpperRight:
      return "upper arm";
    case P::ArmLowerLeft:
    case P::ArmLowerRight:
      return "forearm";
    case P::Head:
      return "head";
  }
  return "";
}

struct Box {
  double x, y, w, h;  // y is the top (later time), y + h the bottom (earlier time)
};

// The outline of a direction symbol as a polygon in the box. The notch of forward/backward and the cut corner of
// the diagonals follow the standard shapes; for left-side parts the forward/backward notch is mirrored.
std::string outline(Direction direction, const Box& b, bool left_side) {
  const double x0 = b.x, x1 = b.x + b.w, y0 = b.y, y1 = b.y + b.h;
  const double xm = b.x + b.w / 2;
  const double notch = std::min(b.h / 2, b.w * 0.5);
  const double cut = std::min(b.h * 0.6, b.w);
  std::vector<std::pair<double, double>> points;
  switch (direction) {
    case Direction::Place:
      points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      break;
    case Direction::Left:  // a triangle pointing left
      points = {{x1, y0}, {x1, y1}, {x0, (y0 + y1) / 2}};
      break;
    case Direction::Right:
      points = {{x0, y0}, {x0, y1}, {x1, (y0 + y1) / 2}};
      break;
    case Direction::Forward:  // a rectangle with a step cut from the top: the tab stands on the part's side
      if (left_side) {
        points = {{x0, y0}, {xm, y0}, {xm, y0 + notch}, {x1, y0 + notch}, {x1, y1}, {x0, y1}};
      } else {
        points = {{x0, y0 + notch}, {xm, y0 + notch}, {xm, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      }
      break;
    case Direction::Backward:  // the same step at the bottom
      if (left_side) {
        points = {{x0, y0}, {x1, y0}, {x1, y1 - notch}, {xm, y1 - notch}, {xm, y1}, {x0, y1}};
      } else {
        points = {{x0, y0}, {x1, y0}, {x1, y1}, {xm, y1}, {xm, y1 - notch}, {x0, y1 - notch}};
      }
      break;
    case Direction::RightForward:  // the corner away from the direction cut off: points up and right
      points = {{x0, y0 + cut}, {x1, y0}, {x1, y1}, {x0, y1}};
      break;
    case Direction::LeftForward:
      points = {{x0, y0}, {x1, y0 + cut}, {x1, y1}, {x0, y1}};
      break;
    case Direction::RightBackward:
      points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1 - cut}};
      break;
    case Direction::LeftBackward:
      points = {{x0, y0}, {x1, y0}, {x1, y1 - cut}, {x0, y1}};
      break;
  }
  std::string out;
  for (const auto& [x, y] : points) out += fmt(x) + "," + fmt(y) + " ";
  if (!out.empty()) out.pop_back();
  return out;
}

// A point inside the shape for the middle-level dot (the triangles' centroid lies off the box centre).
std::pair<double, double> dot_position(Direction direction, const Box& b) {
  const double cy = b.y + b.h / 2;
  if (direction == Direction::Left) return {b.x + b.w * 2 / 3, cy};
  if (direction == Direction::Right) return {b.x + b.w / 3, cy};
  return {b.x + b.w / 2, cy};
}

std::string fraction_of_turn(double angle_rad) {
  const int eighths = static_cast<int>(std::lround(angle_rad / (std::numbers::pi / 4)));
  if (eighths <= 0) return fmt(angle_rad * 180 / std::numbers::pi) + "\u00b0";
  static const char* names[] = {"", "1/8", "1/4", "3/8", "1/2", "5/8", "3/4", "7/8", "1"};
  if (eighths <= 8) return names[eighths];
  return std::to_string(eighths / 8) + (eighths % 8 ? " " + std::string(names[eighths % 8]) : "");
}

// Page geometry: time columns of a fixed number of bars, side by side; in each, one staff per dancer.
struct Layout {
  double from = 0, to = 0, column_s = 0, pps = 0, cw = 0, gap = 6;
  double staff_margin_left = 30;  // bar numbers, left of the staff
  double staff_width = 0, group_width = 0, top = 0, column_height = 0;
  int columns = 0, dancers = 1;

  double staff_x(int column, int dancer) const { return 12 + column * group_width + dancer * staff_width; }
  double part_x(int column, int dancer, int index) const {
    return staff_x(column, dancer) + staff_margin_left + index * (cw + gap);
  }
  // y of time t inside time column c (which covers [from + c * column_s, from + (c + 1) * column_s)).
  double y_of(int column, double t) const { return top + column_height - (t - column_begin(column)) * pps; }
  double column_begin(int column) const { return from + column * column_s; }
  double column_end(int column) const { return std::min(to, from + (column + 1) * column_s); }
};

int index_of(BodyPart part) {
  const auto order = staff_order();
  return static_cast<int>(std::find(order.begin(), order.end(), part) - order.begin());
}

// The spans [begin, end) of one time column a thing from `start` to `end` is drawn in, in column order.
template <typename F>
void for_each_piece(const Layout& layout, double start, double end, F&& draw) {
  for (int c = 0; c < layout.columns; ++c) {
    const double begin = std::max(start, layout.column_begin(c)), stop = std::min(end, layout.column_end(c));
    if (stop > begin + 1e-9) draw(c, begin, stop);
  }
}

void draw_staff(std::ostringstream& svg, const Score& score, const Layout& layout, int column, int dancer) {
  const double x_left = layout.part_x(column, dancer, index_of(P::LegLowerLeft)) - layout.gap / 2;
  const double x_centre = layout.part_x(column, dancer, index_of(P::SupportRight)) - layout.gap / 2;
  const double x_right = layout.part_x(column, dancer, index_of(P::LegLowerRight)) + layout.cw + layout.gap / 2;
  const double begin = layout.column_begin(column), end = layout.column_end(column);
  const double y0 = layout.y_of(column, begin), y1 = layout.y_of(column, end);
  svg << "<g class=\"staff\" data-column=\"" << column << "\" data-dancer=\"" << dancer
      << "\" stroke=\"black\" stroke-width=\"1.2\">\n";
  for (double x : {x_left, x_centre, x_right}) {
    svg << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(y0) << "\" x2=\"" << fmt(x) << "\" y2=\"" << fmt(y1)
        << "\"/>\n";
  }
  // Bar lines across the staff; the start of the score is the double line. Bar numbers stand left of the staff,
  // clear of its columns.
  const double bar = score.bar_duration_s();
  for (int n = static_cast<int>(std::ceil(begin / bar - 1e-9)); n * bar <= end + 1e-9; ++n) {
    const double y = layout.y_of(column, n * bar);
    svg << "<line class=\"bar\" x1=\"" << fmt(x_left) << "\" y1=\"" << fmt(y) << "\" x2=\"" << fmt(x_right)
        << "\" y2=\"" << fmt(y) << "\" stroke-width=\"" << (n == 0 ? "1.2" : "0.8") << "\"/>\n";
    if (n == 0) {
      svg << "<line x1=\"" << fmt(x_left) << "\" y1=\"" << fmt(y + 3) << "\" x2=\"" << fmt(x_right) << "\" y2=\""
          << fmt(y + 3) << "\" stroke-width=\"1.2\"/>\n";
    } else if (n * bar < end - 1e-9) {
      svg << "<text class=\"bar-number\" x=\"" << fmt(layout.staff_x(column, dancer) + 8) << "\" y=\"" << fmt(y - 3)
          << "\" font-size=\"11\" stroke=\"none\">" << n << "</text>\n";
    }
  }
  svg << "</g>\n";
}

void draw_symbol(std::ostringstream& svg, const Symbol& symbol, const Layout& layout, int column, double begin,
                 double end) {
  // A little air between consecutive symbols, as on paper; very short symbols keep a visible minimum.
  double y_top = layout.y_of(column, end) + 1.0, y_bottom = layout.y_of(column, begin) - 1.0;
  if (y_bottom - y_top < 6.0) y_top = y_bottom - 6.0;
  const Box box{layout.part_x(column, symbol.dancer, index_of(symbol.part)) + 1, y_top, layout.cw - 2,
                y_bottom - y_top};
  const std::string fill = symbol.level == Level::High ? "url(#hatch)" : symbol.level == Level::Low ? "black" : "white";
  svg << "<g class=\"symbol\" data-part=\"" << body_part_name(symbol.part) << "\" data-direction=\""
      << direction_name(symbol.direction) << "\" data-level=\"" << level_name(symbol.level) << "\" data-start-s=\""
      << symbol.start_s << "\" data-duration-s=\"" << symbol.duration_s << "\">"
      << "<polygon points=\"" << outline(symbol.direction, box, is_left(symbol.part)) << "\" fill=\"" << fill << "\"/>";
  if (symbol.level == Level::Middle) {
    const auto [dx, dy] = dot_position(symbol.direction, box);
    svg << "<circle cx=\"" << fmt(dx) << "\" cy=\"" << fmt(dy) << "\" r=\"2.2\" fill=\"black\" stroke=\"none\"/>";
  }
  svg << "</g>\n";
}

// The columns a turn sign stands in: the turning foot's support column, or both (on both feet, in the air).
std::vector<BodyPart> turn_columns(const Turn& turn) {
  if (turn.support == TurnSupport::Left) return {P::SupportLeft};
  if (turn.support == TurnSupport::Right) return {P::SupportRight};
  return {P::SupportLeft, P::SupportRight};
}

// Where a turn sign can be drawn without covering a step or hold drawn in its columns: the longest free stretch of
// its span (in seconds); the span after the last blocking symbol when none is free.
std::pair<double, double> turn_span(const Score& score, const Turn& turn, double min_s) {
  std::vector<std::pair<double, double>> busy;
  for (BodyPart part : turn_columns(turn)) {
    for (const Symbol& s : score.symbols) {
      if (s.part == part && s.dancer == turn.dancer) busy.push_back({s.start_s, s.end_s()});
    }
    for (const Hold& h : score.holds) {
      if (h.part == part && h.dancer == turn.dancer) busy.push_back({h.start_s, h.start_s + min_s});
    }
  }
  std::sort(busy.begin(), busy.end());
  std::pair<double, double> best{turn.start_s, turn.start_s};
  double cursor = turn.start_s;
  for (const auto& [b, e] : busy) {
    if (e <= cursor) continue;
    if (b >= turn.end_s()) break;
    if (b - cursor > best.second - best.first) best = {cursor, b};
    cursor = std::max(cursor, e);
  }
  if (turn.end_s() - cursor > best.second - best.first) best = {cursor, turn.end_s()};
  if (best.second - best.first < min_s) best = {std::max(cursor, turn.start_s), std::max(cursor, turn.start_s) + min_s};
  return best;
}

void draw_turn(std::ostringstream& svg, const Turn& turn, const Layout& layout, int column, double begin, double end) {
  const std::vector<BodyPart> parts = turn_columns(turn);
  const double x0 = layout.part_x(column, turn.dancer, index_of(parts.front())) + 1;
  const double x1 = layout.part_x(column, turn.dancer, index_of(parts.back())) + layout.cw - 1;
  double y0 = layout.y_of(column, end) + 1, y1 = layout.y_of(column, begin) - 1;
  if (y1 - y0 < 10) y0 = y1 - 10;
  const double slant = std::min(8.0, (y1 - y0) / 3);
  // The ends slant: up to the left for a turn to the left (counter-clockwise), up to the right for the right.
  std::string points;
  if (turn.direction == TurnDirection::Left) {
    points = fmt(x0) + "," + fmt(y0) + " " + fmt(x1) + "," + fmt(y0 + slant) + " " + fmt(x1) + "," + fmt(y1) + " " +
             fmt(x0) + "," + fmt(y1 - slant);
  } else {
    points = fmt(x0) + "," + fmt(y0 + slant) + " " + fmt(x1) + "," + fmt(y0) + " " + fmt(x1) + "," + fmt(y1 - slant) +
             " " + fmt(x0) + "," + fmt(y1);
  }
  svg << "<g class=\"turn\" data-direction=\"" << (turn.direction == TurnDirection::Left ? "left" : "right")
      << "\" data-angle-rad=\"" << turn.angle_rad << "\" data-support=\"" << turn_support_name(turn.support)
      << "\" data-start-s=\"" << turn.start_s << "\">"
      << "<polygon points=\"" << points << "\" fill=\"white\""
      << (turn.support == TurnSupport::Air ? " stroke-dasharray=\"3,2\"" : "") << "/>"
      << "<text x=\"" << fmt((x0 + x1) / 2) << "\" y=\"" << fmt((y0 + y1) / 2 + 3) << "\" font-size=\"7\" "
      << "text-anchor=\"middle\" stroke=\"none\">" << fraction_of_turn(turn.angle_rad) << "</text></g>\n";
}

void draw_labels(std::ostringstream& svg, const Score& score, const Layout& layout, int column, int dancer) {
  const auto order = staff_order();
  const double bottom = layout.top + layout.column_height;
  svg << "<g class=\"column-labels\" font-size=\"9\" fill=\"#333\">\n";
  for (size_t i = 0; i < order.size(); ++i) {
    const BodyPart part = order[i];
    const double x = layout.part_x(column, dancer, static_cast<int>(i)) + layout.cw / 2;
    const std::string side = part == P::Head ? "" : is_left(part) ? "L " : "R ";
    // Upright text reading downwards from just under the staff.
    svg << "<text x=\"" << fmt(x - 3) << "\" y=\"" << fmt(bottom + 8) << "\" transform=\"rotate(90 " << fmt(x - 3)
        << " " << fmt(bottom + 8) << ")\">" << side << column_label(part) << "</text>\n";
  }
  svg << "</g>\n";
  if (score.dancer_count() > 1) {
    svg << "<text class=\"dancer\" x=\"" << fmt(layout.part_x(column, dancer, 0)) << "\" y=\"" << fmt(layout.top - 6)
        << "\" font-size=\"11\">" << escape(score.dancers[dancer]) << "</text>\n";
  }
}

// The page's geometry for the range asked for. A range shorter than a column is one column as tall as its whole
// bars.
Layout page_layout(const Score& score, const RenderOptions& options) {
  Layout layout;
  layout.from = std::max(0.0, options.from_s);
  layout.to = options.to_s >= 0 ? options.to_s : score.duration_s();
  if (layout.to <= layout.from) layout.to = layout.from + score.bar_duration_s();
  layout.pps = options.pixels_per_second;
  layout.cw = options.column_width_px;
  layout.dancers = score.dancer_count();
  const double bar = score.bar_duration_s();
  layout.column_s = std::min(std::max(1, options.bars_per_column) * bar,
                             std::max(1.0, std::ceil((layout.to - layout.from) / bar - 1e-9)) * bar);
  layout.columns = std::max(1, static_cast<int>(std::ceil((layout.to - layout.from) / layout.column_s - 1e-9)));
  const int parts = static_cast<int>(staff_order().size());
  layout.staff_width = layout.staff_margin_left + parts * (layout.cw + layout.gap) + 14;
  layout.group_width = layout.dancers * layout.staff_width + 24;
  layout.top = (options.title ? 36 : 12) + (layout.dancers > 1 ? 16 : 0);
  layout.column_height = layout.column_s * layout.pps;
  return layout;
}

StaffSize page_size(const Layout& layout, const RenderOptions& options) {
  return {24 + layout.columns * layout.group_width,
          layout.top + layout.column_height + (options.column_labels ? 70 : 12)};
}

// The document's start: its size, the hatching pattern, the white page and the title with the range.
void write_header(std::ostringstream& svg, const Score& score, const RenderOptions& options, const Layout& layout) {
  const auto [width, height] = page_size(layout, options);
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(width) << "\" height=\"" << fmt(height)
      << "\" viewBox=\"0 0 " << fmt(width) << " " << fmt(height) << "\" font-family=\"sans-serif\">\n"
      << "<defs><pattern id=\"hatch\" patternUnits=\"userSpaceOnUse\" width=\"5\" height=\"5\" "
         "patternTransform=\"rotate(45)\"><rect width=\"5\" height=\"5\" fill=\"white\"/>"
         "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"5\" stroke=\"black\" stroke-width=\"1.6\"/></pattern></defs>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (options.title) {
    char range[64];
    std::snprintf(range, sizeof range, "  (%.1f-%.1f s)", layout.from, layout.to);
    svg << "<text class=\"title\" x=\"12\" y=\"22\" font-size=\"15\">"
        << escape(score.title.empty() ? "score" : score.title) << "<tspan font-size=\"10\" fill=\"#555\">" << range
        << "</tspan></text>\n";
  }
}

// Each dancer's staff in every time column, with its column labels.
void draw_staves(std::ostringstream& svg, const Score& score, const Layout& layout, bool column_labels) {
  for (int c = 0; c < layout.columns; ++c) {
    for (int d = 0; d < layout.dancers; ++d) {
      draw_staff(svg, score, layout, c, d);
      if (column_labels) draw_labels(svg, score, layout, c, d);
    }
  }
}

// The direction symbols; returns how many were drawn (in one piece or more).
int draw_symbols(std::ostringstream& svg, const Score& score, const Layout& layout) {
  int count = 0;
  svg << "<g class=\"symbols\" stroke=\"black\" stroke-width=\"1\">\n";
  for (const Symbol& symbol : score.symbols) {
    bool drawn = false;
    for_each_piece(layout, symbol.start_s, symbol.end_s(), [&](int c, double b, double e) {
      draw_symbol(svg, symbol, layout, c, b, e);
      drawn = true;
    });
    count += drawn;
  }
  svg << "</g>\n";
  return count;
}

// The hold signs: a small circle at the start of each hold. Returns how many were drawn.
int draw_holds(std::ostringstream& svg, const Score& score, const Layout& layout) {
  int count = 0;
  svg << "<g class=\"holds\" stroke=\"black\" stroke-width=\"1.2\" fill=\"white\">\n";
  for (const Hold& hold : score.holds) {
    for_each_piece(layout, hold.start_s, hold.start_s + 1e-6, [&](int c, double b, double) {
      svg << "<circle class=\"hold\" data-part=\"" << body_part_name(hold.part) << "\" data-start-s=\"" << hold.start_s
          << "\" cx=\"" << fmt(layout.part_x(c, hold.dancer, index_of(hold.part)) + layout.cw / 2) << "\" cy=\""
          << fmt(layout.y_of(c, b) - 5) << "\" r=\"3.5\"/>\n";
      ++count;
    });
  }
  svg << "</g>\n";
  return count;
}

// The turn signs, each where it covers no step or hold; returns how many were drawn (in one piece or more).
int draw_turns(std::ostringstream& svg, const Score& score, const Layout& layout) {
  int count = 0;
  svg << "<g class=\"turns\" stroke=\"black\" stroke-width=\"1\">\n";
  for (const Turn& turn : score.turns) {
    const auto [begin, end] = turn_span(score, turn, 10.0 / layout.pps);
    bool drawn = false;
    for_each_piece(layout, begin, end, [&](int c, double b, double e) {
      draw_turn(svg, turn, layout, c, b, e);
      drawn = true;
    });
    count += drawn;
  }
  svg << "</g>\n";
  return count;
}

// The marks, labelled in their column (beside the staff when they have none); returns how many were drawn.
int draw_marks(std::ostringstream& svg, const Score& score, const Layout& layout) {
  const int parts = static_cast<int>(staff_order().size());
  int count = 0;
  svg << "<g class=\"marks\" font-size=\"7\" text-anchor=\"middle\">\n";
  for (const Mark& mark : score.marks) {
    for_each_piece(layout, mark.start_s, mark.start_s + 1e-6, [&](int c, double b, double) {
      const double x = mark.part ? layout.part_x(c, mark.dancer, index_of(*mark.part)) + layout.cw / 2
                                 : layout.part_x(c, mark.dancer, parts - 1) + layout.cw + 8;
      svg << "<g class=\"mark\" data-kind=\"" << escape(mark.kind) << "\" data-code=\"" << mark.code << "\">"
          << "<text x=\"" << fmt(x) << "\" y=\"" << fmt(layout.y_of(c, b) - 2) << "\">"
          << escape(mark.kind == "text" || mark.kind == "key" ? mark.text : mark.kind) << "</text></g>\n";
      ++count;
    });
  }
  svg << "</g>\n";
  return count;
}

}  // namespace

StaffSize staff_size(const Score& score, const RenderOptions& options) {
  return page_size(page_layout(score, options), options);
}

std::string render_svg(const Score& score, const RenderOptions& options, RenderSummary* summary) {
  const Layout layout = page_layout(score, options);
  std::ostringstream svg;
  write_header(svg, score, options, layout);
  draw_staves(svg, score, layout, options.column_labels);
  RenderSummary counted;
  counted.columns = layout.columns;
  counted.symbols = draw_symbols(svg, score, layout);
  counted.holds = draw_holds(svg, score, layout);
  counted.turns = draw_turns(svg, score, layout);
  counted.marks = draw_marks(svg, score, layout);
  svg << "</svg>\n";
  if (summary != nullptr) *summary = counted;
  return svg.str();
}

}  // namespace mw
