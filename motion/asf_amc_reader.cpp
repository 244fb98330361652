// Acclaim ASF/AMC reading (Acclaim Skeleton File Definition V1.10, as CMU and HDM05 write it).
//
// Conventions of the format, as this reader applies them:
// - `:units length f` means file lengths are inches times f, so one file unit is 0.0254 / f metres
//   (CMU: length 0.45, one unit = 1/0.45 inch).
// - Rotation sequences (`axis 0 0 20 XYZ`, root `order ... RX RY RZ`, `dof rx ry rz`) are about fixed axes,
//   first listed applied first: on column vectors R = R(last) * ... * R(first), e.g. XYZ gives Rz * Ry * Rx.
//   The `axis` angles are always written x y z; the token only gives the sequence.
// - A bone's `axis` C is its local frame in world at rest and the AMC values M rotate it in that frame, so the
//   bone frame in world is W = W_parent * C_parent^-1 * C * M. The motion model keeps every rest frame
//   world-aligned (Q = W * C^-1), which gives the local rotation Q_parent^-1 * Q = C * M * C^-1.
#include "motion/asf_amc.h"

#include <fast_float/fast_float.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "motion/euler.h"
#include "motion/units.h"

namespace mw {
namespace {

constexpr double kMetresPerInch = 0.0254;
constexpr double kDefaultFrameRate = 120.0;  // CMU's rate; an AMC states none unless a comment does (HDM05)
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------------------------------
// Lines and tokens

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

struct Line {
  int number = 0;  // 1-based
  std::string_view text;
  std::string_view comment;  // the text after '#', if any
  std::vector<Token> tokens;
  int end_column() const { return static_cast<int>(text.size()) + 1; }
};

// Commas and parentheses separate tokens like spaces (the spec's rule; `limits (-160.0 20.0)`).
bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == ',' || c == '(' || c == ')';
}

class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // Splits the next line into `line`; false at the end of the text.
  bool next(Line& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line.number = ++number_;
    line.text = text_.substr(pos_, end - pos_);
    if (!line.text.empty() && line.text.back() == '\r') line.text.remove_suffix(1);  // CRLF, as CMU and HDM05 write
    line.comment = {};
    line.tokens.clear();
    pos_ = end + 1;
    size_t i = 0;
    const std::string_view s = line.text;
    while (i < s.size()) {
      if (s[i] == '#') {
        line.comment = s.substr(i + 1);
        break;
      }
      if (is_separator(s[i])) {
        ++i;
        continue;
      }
      const size_t start = i;
      while (i < s.size() && !is_separator(s[i]) && s[i] != '#') ++i;
      line.tokens.push_back({s.substr(start, i - start), static_cast<int>(start) + 1});
    }
    return true;
  }

  int lines_read() const { return number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 0;
};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool istarts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && iequals(text.substr(0, prefix.size()), prefix);
}

std::string in_quotes(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  std::string out = "'";
  out += text.substr(0, kMaxShown);
  if (text.size() > kMaxShown) out += "...";
  out += '\'';
  return out;
}

// A whole token as a finite number. fast_float rather than streams: an AMC file holds ~10^5 numbers.
bool parse_number(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = fast_float::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && first != last && std::isfinite(value);
}

bool parse_int(std::string_view token, long& value) {
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, value);
  return ec == std::errc() && ptr == last && !token.empty();
}

bool all_digits(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A text file must not hold NUL bytes; report the first one where an editor would show it.
std::optional<Error> check_text(std::string_view text, std::string_view file, std::string_view kind) {
  if (text.empty()) {
    return parse_error(file, 1, 1, "empty file; expected " + std::string(kind));
  }
  const size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return std::nullopt;
  const size_t line_start = text.rfind('\n', nul);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
  const int column = static_cast<int>(line_start == std::string_view::npos ? nul : nul - line_start - 1) + 1;
  return parse_error(file, line, column, "binary data (a NUL byte); expected " + std::string(kind) + " as text");
}

// ---------------------------------------------------------------------------------------------------------------
// The ASF as written, before it becomes a Skeleton

enum class Dof : unsigned char { Tx, Ty, Tz, Rx, Ry, Rz, L };

std::optional<Dof> parse_dof(std::string_view token) {
  static constexpr std::array<std::string_view, 7> kNames = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (iequals(token, kNames[i])) return Dof(i);
  }
  return std::nullopt;
}

bool is_rotation(Dof dof) { return dof == Dof::Rx || dof == Dof::Ry || dof == Dof::Rz; }
bool is_translation(Dof dof) { return dof == Dof::Tx || dof == Dof::Ty || dof == Dof::Tz; }
int dof_axis(Dof dof) { return is_rotation(dof) ? int(dof) - int(Dof::Rx) : int(dof) - int(Dof::Tx); }

std::string dof_list(const std::vector<Dof>& dofs) {
  static constexpr std::array<std::string_view, 7> kNames = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  std::string out;
  for (const Dof dof : dofs) {
    if (!out.empty()) out += ' ';
    out += kNames[static_cast<int>(dof)];
  }
  return out;
}

struct AsfRoot {
  std::vector<Dof> order;                                 // the AMC root values, in file order
  EulerOrder axis = EulerOrder::XYZ;                      // sequence of the orientation preset
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // file length units
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  // ASF angle units, about x, y, z
};

struct AsfBone {
  std::string name;
  int line = 0;  // of its `begin`
  bool has_direction = false;
  bool has_length = false;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // world, at rest
  double length = 0.0;                                  // file length units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();       // ASF angle units, about x, y, z
  EulerOrder axis_order = EulerOrder::XYZ;
  std::vector<Dof> dofs;  // the AMC values of this bone, in file order
  int parent = -2;        // bone index, -1 for the root, -2 before the hierarchy names one
  std::vector<int> children;
};

struct Asf {
  double length_factor = 1.0;  // `:units length`: file lengths are inches times this
  bool degrees = true;         // `:units angle`
  AsfRoot root;
  std::vector<AsfBone> bones;
  std::vector<int> root_children;
  std::map<std::string, int, std::less<>> bone_index;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, std::string_view file) : text_(text), file_(file) {}

  Result<Asf> parse() {
    if (auto error = check_text(text_, file_, "an ASF skeleton")) return *error;
    LineReader reader(text_);
    Line line;
    while (reader.next(line)) {
      if (line.tokens.empty()) continue;
      const Status status = line.tokens[0].text.front() == ':' ? on_keyword(line) : on_section_line(line);
      if (!status) return status.error();
    }
    const int last = std::max(1, reader.lines_read());
    if (in_bone_) {
      return fail(
          last, 0,
          "the file ends inside the bone block begun at line " + std::to_string(bone_line_) + "; expected 'end'");
    }
    if (!seen(Section::Root)) return fail(last, 0, "no :root section before the end of the file; expected one");
    if (!seen(Section::Bonedata)) return fail(last, 0, "no :bonedata section before the end of the file; expected one");
    if (!seen(Section::Hierarchy))
      return fail(last, 0, "no :hierarchy section before the end of the file; expected one");
    if (hierarchy_state_ != HierarchyState::Ended) {
      return fail(last, 0, "the :hierarchy is not closed; expected 'end'");
    }
    for (const AsfBone& bone : asf_.bones) {
      if (bone.parent == -2) {
        return fail(bone.line, 0, "bone " + in_quotes(bone.name) + " is not in the :hierarchy; expected it under root");
      }
    }
    if (auto error = check_reachable()) return *error;
    return std::move(asf_);
  }

 private:
  enum class Section { None, Units, Documentation, Root, Bonedata, Hierarchy };
  enum class HierarchyState { Begin, Open, Ended };

  Error fail(int line, int column, std::string_view what) const { return parse_error(file_, line, column, what); }
  Error fail(const Line& line, const Token& token, std::string_view what) const {
    return parse_error(file_, line.number, token.column, what);
  }
  bool seen(Section section) const { return seen_[static_cast<int>(section)]; }

  Status on_keyword(const Line& line) {
    const Token& key = line.tokens[0];
    if (in_bone_) {
      return fail(line, key,
                  "section " + in_quotes(key.text) + " inside the bone block begun at line " +
                      std::to_string(bone_line_) + "; expected 'end'");
    }
    const std::string_view name = key.text.substr(1);
    // :version and :name carry their value on the same line; nothing of them is needed.
    if (iequals(name, "version") || iequals(name, "name")) {
      section_ = Section::None;
      return {};
    }
    const std::array<std::pair<std::string_view, Section>, 5> kSections = {{{"units", Section::Units},
                                                                            {"documentation", Section::Documentation},
                                                                            {"root", Section::Root},
                                                                            {"bonedata", Section::Bonedata},
                                                                            {"hierarchy", Section::Hierarchy}}};
    const auto found =
        std::find_if(kSections.begin(), kSections.end(), [&](const auto& entry) { return iequals(name, entry.first); });
    if (found == kSections.end()) {
      return fail(line, key,
                  "unknown section " + in_quotes(key.text) +
                      "; expected :version, :name, :units, :documentation, :root, :bonedata or :hierarchy");
    }
    const Section next = found->second;
    if (seen(next)) return fail(line, key, "a second " + in_quotes(key.text) + " section; expected one");
    seen_[static_cast<int>(next)] = true;
    if (next == Section::Hierarchy && !seen(Section::Bonedata)) {
      return fail(line, key, ":hierarchy before :bonedata; expected the bones to be defined first");
    }
    if (next != Section::Documentation && line.tokens.size() > 1) {
      return fail(line, line.tokens[1],
                  "unexpected " + in_quotes(line.tokens[1].text) + " after " + in_quotes(key.text) +
                      "; expected the section's lines to follow on their own lines");
    }
    section_ = next;
    return {};
  }

  Status on_section_line(const Line& line) {
    switch (section_) {
      case Section::None:
        return fail(line, line.tokens[0],
                    "unexpected " + in_quotes(line.tokens[0].text) + "; expected a section keyword such as :bonedata");
      case Section::Documentation:
        return {};  // free text until the next keyword
      case Section::Units:
        return on_units(line);
      case Section::Root:
        return on_root(line);
      case Section::Bonedata:
        return on_bonedata(line);
      case Section::Hierarchy:
        return on_hierarchy(line);
    }
    return {};
  }

  // Reads `count` numbers after the keyword (tokens 1..count) into out[0..count).
  Status numbers(const Line& line, size_t count, double* out) const {
    const Token& key = line.tokens[0];
    for (size_t k = 0; k < count; ++k) {
      if (k + 1 >= line.tokens.size()) {
        return fail(line.number, line.end_column(),
                    "expected " + std::to_string(count) + " number" + (count > 1 ? "s" : "") + " after " +
                        in_quotes(key.text) + ", found " + std::to_string(k));
      }
      const Token& token = line.tokens[k + 1];
      if (!parse_number(token.text, out[k])) {
        return fail(line, token,
                    "expected a finite number for " + in_quotes(key.text) + ", got " + in_quotes(token.text));
      }
    }
    return {};
  }

  Status no_more(const Line& line, size_t used) const {
    if (line.tokens.size() <= used) return {};
    return fail(line, line.tokens[used],
                "unexpected " + in_quotes(line.tokens[used].text) + " after " + in_quotes(line.tokens[0].text) +
                    "; expected the end of the line");
  }

  Status vector3(const Line& line, Eigen::Vector3d& out) const {
    std::array<double, 3> values{};
    if (Status s = numbers(line, 3, values.data()); !s) return s;
    out = Eigen::Vector3d(values[0], values[1], values[2]);
    return {};
  }

  Status on_units(const Line& line) {
    const Token& key = line.tokens[0];
    if (iequals(key.text, "mass")) {
      double mass = 0.0;
      if (Status s = numbers(line, 1, &mass); !s) return s;
      return no_more(line, 2);
    }
    if (iequals(key.text, "length")) {
      if (Status s = numbers(line, 1, &asf_.length_factor); !s) return s;
      if (asf_.length_factor <= 0.0) {
        return fail(line, line.tokens[1], "expected a positive length factor, got " + in_quotes(line.tokens[1].text));
      }
      return no_more(line, 2);
    }
    if (iequals(key.text, "angle")) {
      if (line.tokens.size() < 2) return fail(line.number, line.end_column(), "expected 'deg' or 'rad' after 'angle'");
      const std::string_view unit = line.tokens[1].text;
      if (istarts_with(unit, "deg")) {
        asf_.degrees = true;
      } else if (istarts_with(unit, "rad")) {
        asf_.degrees = false;
      } else {
        return fail(line, line.tokens[1], "unknown angle unit " + in_quotes(unit) + "; expected 'deg' or 'rad'");
      }
      return no_more(line, 2);
    }
    return fail(line, key, "unknown keyword " + in_quotes(key.text) + " in :units; expected mass, length or angle");
  }

  Status on_root(const Line& line) {
    const Token& key = line.tokens[0];
    AsfRoot& root = asf_.root;
    if (iequals(key.text, "order")) {
      root.order.clear();
      for (size_t k = 1; k < line.tokens.size(); ++k) {
        const std::optional<Dof> dof = parse_dof(line.tokens[k].text);
        if (!dof || *dof == Dof::L) {
          return fail(line, line.tokens[k],
                      "unknown root channel " + in_quotes(line.tokens[k].text) + "; expected TX, TY, TZ, RX, RY or RZ");
        }
        if (std::find(root.order.begin(), root.order.end(), *dof) != root.order.end()) {
          return fail(line, line.tokens[k], "root channel " + in_quotes(line.tokens[k].text) + " given twice");
        }
        root.order.push_back(*dof);
      }
      return {};
    }
    if (iequals(key.text, "axis")) {
      if (line.tokens.size() < 2) return fail(line.number, line.end_column(), "expected an order such as XYZ");
      const std::optional<EulerOrder> order = parse_euler_order(line.tokens[1].text);
      if (!order) {
        return fail(line, line.tokens[1],
                    "unknown axis order " + in_quotes(line.tokens[1].text) + "; expected e.g. XYZ");
      }
      root.axis = *order;
      return no_more(line, 2);
    }
    if (iequals(key.text, "position")) {
      if (Status s = vector3(line, root.position); !s) return s;
      return no_more(line, 4);
    }
    if (iequals(key.text, "orientation")) {
      if (Status s = vector3(line, root.orientation); !s) return s;
      return no_more(line, 4);
    }
    return fail(line, key,
                "unknown keyword " + in_quotes(key.text) + " in :root; expected order, axis, position or orientation");
  }

  Status on_bonedata(const Line& line) {
    const Token& key = line.tokens[0];
    if (!in_bone_) {
      if (!iequals(key.text, "begin")) {
        return fail(line, key, "unexpected " + in_quotes(key.text) + " in :bonedata; expected 'begin'");
      }
      in_bone_ = true;
      in_limits_ = false;
      bone_line_ = line.number;
      bone_ = AsfBone{};
      bone_.line = line.number;
      return no_more(line, 1);
    }
    if (iequals(key.text, "end")) return end_bone(line);
    if (iequals(key.text, "id")) {
      in_limits_ = false;
      return {};  // ids are not needed: bones are named in the hierarchy and the AMC
    }
    if (iequals(key.text, "name")) {
      in_limits_ = false;
      if (line.tokens.size() < 2) return fail(line.number, line.end_column(), "expected a bone name after 'name'");
      bone_.name = std::string(line.tokens[1].text);
      if (iequals(bone_.name, "root")) {
        return fail(line, line.tokens[1], "a bone named 'root'; expected another name (root is the :root section)");
      }
      return no_more(line, 2);
    }
    if (iequals(key.text, "direction")) {
      in_limits_ = false;
      if (Status s = vector3(line, bone_.direction); !s) return s;
      bone_.has_direction = true;
      return no_more(line, 4);
    }
    if (iequals(key.text, "length")) {
      in_limits_ = false;
      if (Status s = numbers(line, 1, &bone_.length); !s) return s;
      if (bone_.length < 0.0) return fail(line, line.tokens[1], "expected a length >= 0");
      bone_.has_length = true;
      return no_more(line, 2);
    }
    if (iequals(key.text, "axis")) {
      in_limits_ = false;
      if (Status s = vector3(line, bone_.axis); !s) return s;
      if (line.tokens.size() < 5) {
        return fail(line.number, line.end_column(), "expected an axis order such as XYZ after the three angles");
      }
      const std::optional<EulerOrder> order = parse_euler_order(line.tokens[4].text);
      if (!order) {
        return fail(line, line.tokens[4],
                    "unknown axis order " + in_quotes(line.tokens[4].text) + "; expected e.g. XYZ");
      }
      bone_.axis_order = *order;
      return no_more(line, 5);
    }
    if (iequals(key.text, "dof")) {
      in_limits_ = false;
      bone_.dofs.clear();
      for (size_t k = 1; k < line.tokens.size(); ++k) {
        const std::optional<Dof> dof = parse_dof(line.tokens[k].text);
        if (!dof) {
          return fail(line, line.tokens[k],
                      "unknown dof " + in_quotes(line.tokens[k].text) + "; expected rx, ry, rz, tx, ty, tz or l");
        }
        if (std::find(bone_.dofs.begin(), bone_.dofs.end(), *dof) != bone_.dofs.end()) {
          return fail(line, line.tokens[k], "dof " + in_quotes(line.tokens[k].text) + " given twice");
        }
        bone_.dofs.push_back(*dof);
      }
      return {};
    }
    if (iequals(key.text, "limits")) {
      in_limits_ = true;  // one (min max) pair per dof, the later pairs on lines of their own
      return limit_values(line, 1);
    }
    if (iequals(key.text, "bodymass") || iequals(key.text, "cofmass")) {
      in_limits_ = false;
      double value = 0.0;
      return numbers(line, 1, &value);
    }
    if (in_limits_) return limit_values(line, 0);
    return fail(line, key,
                "unknown keyword " + in_quotes(key.text) +
                    " in a bone; expected id, name, direction, length, axis, dof, limits, bodymass, cofmass or end");
  }

  // Limits are not used, but a limits line must hold numbers (or inf) so that a misspelt keyword is not hidden.
  Status limit_values(const Line& line, size_t from) const {
    for (size_t k = from; k < line.tokens.size(); ++k) {
      std::string_view text = line.tokens[k].text;
      if (!text.empty() && (text.front() == '-' || text.front() == '+')) text.remove_prefix(1);
      double value = 0.0;
      if (!parse_number(line.tokens[k].text, value) && !iequals(text, "inf")) {
        return fail(line, line.tokens[k], "expected a limit (a number or inf), got " + in_quotes(line.tokens[k].text));
      }
    }
    return {};
  }

  Status end_bone(const Line& line) {
    in_bone_ = false;
    in_limits_ = false;
    const std::string where = " in the bone block begun at line " + std::to_string(bone_line_);
    if (bone_.name.empty()) return fail(line, line.tokens[0], "no 'name'" + where + "; expected one before 'end'");
    if (!bone_.has_direction) {
      return fail(line, line.tokens[0], "no 'direction'" + where + "; expected one before 'end'");
    }
    if (!bone_.has_length) return fail(line, line.tokens[0], "no 'length'" + where + "; expected one before 'end'");
    if (asf_.bone_index.count(bone_.name) > 0) {
      return fail(line, line.tokens[0], "a second bone named " + in_quotes(bone_.name) + "; expected unique names");
    }
    // With the root, the bones are the skeleton's joints: refuse the one past the limit here, before the
    // hierarchy of a 10,000-bone file is read at all.
    if (static_cast<int>(asf_.bones.size()) + 1 >= kMaxJointCount) {
      return fail(line, line.tokens[0],
                  "more than " + std::to_string(kMaxJointCount - 1) + " bones; at most " +
                      std::to_string(kMaxJointCount) + " joints with the root");
    }
    asf_.bone_index.emplace(bone_.name, static_cast<int>(asf_.bones.size()));
    asf_.bones.push_back(std::move(bone_));
    return no_more(line, 1);
  }

  Status on_hierarchy(const Line& line) {
    const Token& first = line.tokens[0];
    switch (hierarchy_state_) {
      case HierarchyState::Begin:
        if (!iequals(first.text, "begin")) {
          return fail(line, first, "unexpected " + in_quotes(first.text) + " in :hierarchy; expected 'begin'");
        }
        hierarchy_state_ = HierarchyState::Open;
        return no_more(line, 1);
      case HierarchyState::Ended:
        return fail(line, first, "unexpected " + in_quotes(first.text) + " after the :hierarchy's 'end'");
      case HierarchyState::Open:
        break;
    }
    if (iequals(first.text, "end")) {
      hierarchy_state_ = HierarchyState::Ended;
      return no_more(line, 1);
    }
    int parent = -1;
    if (first.text != "root") {
      const auto it = asf_.bone_index.find(first.text);
      if (it == asf_.bone_index.end()) {
        return fail(line, first,
                    "unknown bone " + in_quotes(first.text) + " in :hierarchy; expected root or a bone of :bonedata");
      }
      parent = it->second;
    }
    if (line.tokens.size() < 2) {
      return fail(line.number, line.end_column(), "expected the children of " + in_quotes(first.text) + " after it");
    }
    for (size_t k = 1; k < line.tokens.size(); ++k) {
      const Token& token = line.tokens[k];
      const auto it = asf_.bone_index.find(token.text);
      if (it == asf_.bone_index.end()) {
        return fail(line, token,
                    "unknown bone " + in_quotes(token.text) + " in :hierarchy; expected a bone of :bonedata");
      }
      AsfBone& child = asf_.bones[it->second];
      if (child.parent != -2)
        return fail(line, token, "bone " + in_quotes(token.text) + " has a second parent; expected one");
      child.parent = parent;
      (parent < 0 ? asf_.root_children : asf_.bones[parent].children).push_back(it->second);
    }
    return {};
  }

  // Every bone has a parent; a loop of bones (a -> b -> a) would still not hang from the root.
  std::optional<Error> check_reachable() const {
    std::vector<char> reached(asf_.bones.size(), 0);
    std::vector<int> stack(asf_.root_children.begin(), asf_.root_children.end());
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      reached[b] = 1;
      for (const int c : asf_.bones[b].children) stack.push_back(c);
    }
    for (size_t b = 0; b < asf_.bones.size(); ++b) {
      if (!reached[b]) {
        return fail(
            asf_.bones[b].line, 0,
            "bone " + in_quotes(asf_.bones[b].name) + " is in a loop of the :hierarchy; expected a tree under root");
      }
    }
    return std::nullopt;
  }

  std::string_view text_;
  std::string_view file_;
  Asf asf_;
  Section section_ = Section::None;
  std::array<bool, 6> seen_{};  // per Section
  bool in_bone_ = false;
  bool in_limits_ = false;
  int bone_line_ = 0;
  AsfBone bone_;
  HierarchyState hierarchy_state_ = HierarchyState::Begin;
};

// ---------------------------------------------------------------------------------------------------------------
// The skeleton, and how each joint's AMC values become its tracks

// Rotations about fixed axes, the first listed applied first (Acclaim): R = R(last) * ... * R(first).
Eigen::Quaterniond fixed_axes_rotation(const std::array<Axis, 3>& sequence, const Eigen::Vector3d& xyz_rad) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (const Axis axis : sequence) {
    const int a = static_cast<int>(axis);
    q = Eigen::AngleAxisd(xyz_rad[a], Eigen::Vector3d::Unit(a)) * q;
  }
  return q;
}

// The listed rotation axes first, then the missing ones in x, y, z order: `rx rz` gives XZY.
EulerOrder order_of_rotations(const std::vector<Dof>& dofs) {
  std::array<Axis, 3> axes{};
  std::array<bool, 3> used{};
  int n = 0;
  for (const Dof dof : dofs) {
    if (is_rotation(dof)) axes[n++] = Axis(dof_axis(dof)), used[dof_axis(dof)] = true;
  }
  for (int a = 0; a < 3; ++a) {
    if (!used[a]) axes[n++] = Axis(a);
  }
  return euler_order_from_axes(axes[0], axes[1], axes[2]).value_or(EulerOrder::XYZ);
}

std::vector<Channel> channels_of(const std::vector<Dof>& dofs) {
  std::vector<Channel> channels;
  for (const Dof dof : dofs) {
    if (is_rotation(dof)) channels.push_back(Channel(int(Channel::Xrotation) + dof_axis(dof)));
    if (is_translation(dof)) channels.push_back(Channel(int(Channel::Xposition) + dof_axis(dof)));
    // `l` (stretch along the bone) has no channel in the model; it moves the children (see JointTrack).
  }
  return channels;
}

struct JointTrack {
  std::vector<Dof> dofs;                                     // the joint's AMC values, in file order
  Eigen::Quaterniond axis = Eigen::Quaterniond::Identity();  // C; for the root the orientation preset
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();       // unit, world at rest (for `l`)
  bool translates = false;                                   // has tx, ty or tz (not the root)
  bool stretches = false;                                    // has l
};

struct Layout {
  Skeleton skeleton;
  std::vector<JointTrack> tracks;                         // per joint
  std::map<std::string, int, std::less<>> joint_by_name;  // "root" and the bone names
  std::vector<int> translated_joints;
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // metres, the `position` preset
  double metres_per_unit = 1.0;
  double angle_scale = 1.0;  // ASF angle unit to radians
};

Layout build_layout(const Asf& asf, double metres_per_unit) {
  Layout layout;
  layout.metres_per_unit = metres_per_unit;
  layout.angle_scale = asf.degrees ? kRadiansPerDegree : 1.0;
  layout.root_position = asf.root.position * metres_per_unit;
  Skeleton& skeleton = layout.skeleton;
  skeleton.unit_scale = metres_per_unit;
  skeleton.source_format = "asf";

  Joint root;
  root.name = "root";
  root.channels = channels_of(asf.root.order);
  root.rotation_order = order_of_rotations(asf.root.order);
  skeleton.joints.push_back(std::move(root));
  JointTrack root_track;
  root_track.dofs = asf.root.order;
  root_track.axis = fixed_axes_rotation(euler_axes(asf.root.axis), asf.root.orientation * layout.angle_scale);
  layout.tracks.push_back(root_track);
  layout.joint_by_name.emplace("root", 0);

  // Depth first in the hierarchy's order, so that parents precede children as in a BVH file.
  struct Pending {
    int bone;
    int parent_joint;
  };
  std::vector<Pending> stack;
  for (auto it = asf.root_children.rbegin(); it != asf.root_children.rend(); ++it) stack.push_back({*it, 0});
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const AsfBone& bone = asf.bones[pending.bone];
    const int joint_index = skeleton.joint_count();
    const double norm = bone.direction.norm();
    const Eigen::Vector3d direction = norm > 0.0 ? Eigen::Vector3d(bone.direction / norm) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d bone_end = direction * bone.length * metres_per_unit;

    Joint joint;
    joint.name = bone.name;
    joint.parent = pending.parent_joint;
    joint.channels = channels_of(bone.dofs);
    joint.rotation_order = order_of_rotations(bone.dofs);
    if (bone.children.empty()) joint.end_site = bone_end.cast<float>();
    // The joint sits at the bone's start, which is the parent bone's end (the root's children start at the root).
    if (pending.parent_joint > 0) {
      const AsfBone& parent_bone = asf.bones[asf.bones[pending.bone].parent];
      const double parent_norm = parent_bone.direction.norm();
      if (parent_norm > 0.0) {
        joint.offset = (parent_bone.direction / parent_norm * parent_bone.length * metres_per_unit).cast<float>();
      }
    }
    skeleton.joints.push_back(std::move(joint));

    JointTrack track;
    track.dofs = bone.dofs;
    track.axis = fixed_axes_rotation(euler_axes(bone.axis_order), bone.axis * layout.angle_scale);
    track.direction = direction;
    track.translates = std::any_of(bone.dofs.begin(), bone.dofs.end(), is_translation);
    track.stretches = std::find(bone.dofs.begin(), bone.dofs.end(), Dof::L) != bone.dofs.end();
    layout.tracks.push_back(track);
    layout.joint_by_name.emplace(bone.name, joint_index);

    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) stack.push_back({*it, joint_index});
  }

  // A joint's translation is animated when its bone has tx/ty/tz or its parent bone stretches (`l`).
  for (int j = 1; j < skeleton.joint_count(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (layout.tracks[j].translates || (parent > 0 && layout.tracks[parent].stretches)) {
      layout.translated_joints.push_back(j);
    }
  }
  return layout;
}

// ---------------------------------------------------------------------------------------------------------------
// The AMC

// "# Sampling rate: 120" -> 120 when the comment starts with `key`.
std::optional<std::string_view> comment_value(std::string_view comment, std::string_view key) {
  while (!comment.empty() && is_separator(comment.front())) comment.remove_prefix(1);
  if (!istarts_with(comment, key)) return std::nullopt;
  comment.remove_prefix(key.size());
  while (!comment.empty() && (is_separator(comment.front()) || comment.front() == ':' || comment.front() == '=')) {
    comment.remove_prefix(1);
  }
  while (!comment.empty() && is_separator(comment.back())) comment.remove_suffix(1);
  return comment;
}

class AmcParser {
 public:
  AmcParser(std::string_view text, std::string_view file, const Layout& layout, bool asf_degrees)
      : text_(text), file_(file), layout_(layout), degrees_(asf_degrees) {
    const size_t joints = layout.tracks.size();
    listed_first_.assign(joints, 0);
    listed_.assign(joints, 0);
    translation_.assign(joints, Eigen::Vector3d::Zero());
    stretch_.assign(joints, 0.0);
  }

  Result<Motion> parse() {
    if (auto error = check_text(text_, file_, "AMC motion")) return *error;
    LineReader reader(text_);
    Line line;
    while (reader.next(line)) {
      if (line.tokens.empty()) {
        if (frame_count_ == 0 && !line.comment.empty()) {
          if (Status s = on_header_comment(line); !s) return s.error();
        }
        continue;
      }
      const Token& first = line.tokens[0];
      if (first.text.front() == ':') {
        if (Status s = on_keyword(line); !s) return s.error();
      } else if (all_digits(first.text)) {
        if (Status s = on_frame_number(line); !s) return s.error();
      } else if (frame_count_ == 0) {
        return fail(line, first,
                    "unexpected " + in_quotes(first.text) + " before the first frame; expected a frame number");
      } else if (Status s = on_bone(line); !s) {
        return s.error();
      }
    }
    const int last = std::max(1, reader.lines_read());
    if (frame_count_ == 0) return fail(last, 0, "no frames; expected a frame number line followed by bone lines");
    if (Status s = finish_frame(last, true); !s) return s.error();
    if (stated_frames_ && *stated_frames_ != frame_count_) {
      return fail(last, 0,
                  "the file ends after " + std::to_string(frame_count_) + " frames; expected " +
                      std::to_string(*stated_frames_) + " as the comment on line " +
                      std::to_string(stated_frames_line_) + " says");
    }
    motion_.frame_rate = frame_rate_;
    motion_.frame_count = frame_count_;
    motion_.joint_count = static_cast<int>(layout_.tracks.size());
    motion_.translated_joints = layout_.translated_joints;
    return std::move(motion_);
  }

 private:
  Error fail(int line, int column, std::string_view what) const { return parse_error(file_, line, column, what); }
  Error fail(const Line& line, const Token& token, std::string_view what) const {
    return parse_error(file_, line.number, token.column, what);
  }

  Status on_header_comment(const Line& line) {
    if (const auto rate = comment_value(line.comment, "sampling rate")) {
      const int column = static_cast<int>(line.comment.data() - line.text.data()) + 1;
      double value = 0.0;
      if (!parse_number(*rate, value) || value <= 0.0) {
        return fail(line.number, column,
                    "expected a positive sampling rate in frames per second, got " + in_quotes(*rate));
      }
      if (const auto problem = frame_rate_problem(value))
        return fail(line.number, column, "sampling rate: " + *problem);
      frame_rate_ = value;
    } else if (const auto frames = comment_value(line.comment, "number of frames")) {
      const int column = static_cast<int>(line.comment.data() - line.text.data()) + 1;
      long value = 0;
      if (!parse_int(*frames, value) || value < 0 || value > std::numeric_limits<int>::max()) {
        return fail(line.number, column, "expected a number of frames, got " + in_quotes(*frames));
      }
      stated_frames_ = static_cast<int>(value);
      stated_frames_line_ = line.number;
    }
    return {};
  }

  Status on_keyword(const Line& line) {
    const Token& key = line.tokens[0];
    if (frame_count_ > 0) {
      return fail(line, key, "unexpected " + in_quotes(key.text) + " after the first frame; expected a bone line");
    }
    const std::string_view name = key.text.substr(1);
    if (iequals(name, "fully-specified")) {
      // Every frame lists every animated bone; the reader requires that anyway.
    } else if (iequals(name, "degrees")) {
      degrees_ = true;
    } else if (iequals(name, "radians")) {
      degrees_ = false;
    } else {
      return fail(line, key,
                  "unknown keyword " + in_quotes(key.text) + "; expected :FULLY-SPECIFIED, :DEGREES or :RADIANS");
    }
    if (line.tokens.size() > 1) {
      return fail(line, line.tokens[1],
                  "unexpected " + in_quotes(line.tokens[1].text) + "; expected the end of the line");
    }
    return {};
  }

  Status on_frame_number(const Line& line) {
    const Token& token = line.tokens[0];
    long number = 0;
    if (!parse_int(token.text, number) || number > std::numeric_limits<int>::max()) {
      return fail(line, token, "frame number " + in_quotes(token.text) + " is too large");
    }
    if (line.tokens.size() > 1) {
      return fail(line, line.tokens[1],
                  "unexpected " + in_quotes(line.tokens[1].text) + " after frame number " + std::string(token.text) +
                      "; expected the frame number alone on its line");
    }
    if (frame_count_ > 0) {
      if (Status s = finish_frame(line.number, false); !s) return s;
      // In long: frame_number_ + 1 overflows an int at the last frame number an int holds.
      const long expected = static_cast<long>(frame_number_) + 1;
      if (number != expected) {
        return fail(line, token, "frame number " + std::string(token.text) + "; expected " + std::to_string(expected));
      }
    } else {
      angle_scale_ = degrees_ ? kRadiansPerDegree : 1.0;
      reserve(line.number);
    }
    frame_number_ = static_cast<int>(number);
    frame_line_ = line.number;
    start_frame();
    return {};
  }

  // Sizes the arrays once, from the stated frame count or from the line count.
  void reserve(int first_frame_line) {
    size_t frames = 0;
    if (stated_frames_) {
      frames = static_cast<size_t>(*stated_frames_);
    } else {
      const size_t lines = static_cast<size_t>(std::count(text_.begin(), text_.end(), '\n')) + 1;
      frames = (lines - static_cast<size_t>(first_frame_line) + 1) / (layout_.tracks.size() + 1) + 1;
    }
    frames = std::min<size_t>(frames, 1u << 22);  // a bound against a lying comment
    motion_.root_positions.reserve(frames * 3);
    motion_.local_rotations.reserve(frames * layout_.tracks.size() * 4);
    motion_.joint_translations.reserve(frames * layout_.translated_joints.size() * 3);
  }

  void start_frame() {
    ++frame_count_;
    for (int c = 0; c < 3; ++c) motion_.root_positions.push_back(static_cast<float>(layout_.root_position[c]));
    for (size_t j = 0; j < layout_.tracks.size(); ++j) {
      motion_.local_rotations.insert(motion_.local_rotations.end(), {0.0f, 0.0f, 0.0f, 1.0f});
    }
    std::fill(listed_.begin(), listed_.end(), 0);
    std::fill(translation_.begin(), translation_.end(), Eigen::Vector3d::Zero());
    std::fill(stretch_.begin(), stretch_.end(), 0.0);
    listed_count_ = 0;
  }

  // Checks the frame against frame 1 and writes the translated joints' translations.
  Status finish_frame(int line, bool at_end) {
    if (frame_count_ == 1) {
      if (listed_count_ == 0) {
        return fail(frame_line_, 0,
                    "frame " + std::to_string(frame_number_) + " lists no bones; expected bone lines after it");
      }
      listed_first_ = listed_;
      first_count_ = listed_count_;
    } else if (listed_count_ != first_count_) {
      // Name the first bone missing in the first frame's order: where a cut-off file stops.
      std::string missing;
      for (const int j : first_order_) {
        if (!listed_[j]) {
          missing = layout_.skeleton.joints[j].name;
          break;
        }
      }
      return fail(line, 0,
                  "frame " + std::to_string(frame_number_) + (at_end ? " is cut off by the end of the file" : " ends") +
                      " after " + std::to_string(listed_count_) + " of " + std::to_string(first_count_) +
                      " bones; expected " + in_quotes(missing) + " (every frame lists the bones of the first)");
    }
    for (const int j : layout_.translated_joints) {
      const Joint& joint = layout_.skeleton.joints[j];
      const JointTrack& track = layout_.tracks[j];
      // tx/ty/tz move the bone's start in its axis frame C; the parent's `l` lengthens the parent bone.
      Eigen::Vector3d t = joint.offset.cast<double>() + track.axis * translation_[j] * layout_.metres_per_unit;
      const JointTrack& parent = layout_.tracks[joint.parent];
      if (parent.stretches) t += parent.direction * stretch_[joint.parent] * layout_.metres_per_unit;
      for (int c = 0; c < 3; ++c) motion_.joint_translations.push_back(static_cast<float>(t[c]));
    }
    return {};
  }

  Status on_bone(const Line& line) {
    const Token& name = line.tokens[0];
    const auto it = layout_.joint_by_name.find(name.text);
    if (it == layout_.joint_by_name.end()) {
      return fail(line, name, "unknown bone " + in_quotes(name.text) + "; expected root or a bone of the ASF");
    }
    const int j = it->second;
    if (listed_[j]) {
      return fail(line, name,
                  "bone " + in_quotes(name.text) + " listed twice in frame " + std::to_string(frame_number_) +
                      "; expected once");
    }
    if (frame_count_ > 1 && !listed_first_[j]) {
      return fail(
          line, name,
          "bone " + in_quotes(name.text) + " is not in the first frame; expected every frame to list the same bones");
    }
    const JointTrack& track = layout_.tracks[j];
    const std::vector<Dof>& dofs = track.dofs;
    const size_t values = line.tokens.size() - 1;
    if (values != dofs.size()) {
      const int column = values > dofs.size() ? line.tokens[dofs.size() + 1].column : line.end_column();
      return fail(line.number, column,
                  "bone " + in_quotes(name.text) + " has " + std::to_string(values) + " value" +
                      (values == 1 ? "" : "s") + "; expected " + std::to_string(dofs.size()) +
                      (dofs.empty() ? "" : " (dof " + dof_list(dofs) + ")"));
    }
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double stretch = 0.0;
    for (size_t k = 0; k < dofs.size(); ++k) {
      const Token& token = line.tokens[k + 1];
      double value = 0.0;
      if (!parse_number(token.text, value)) {
        return fail(line, token,
                    "expected a finite number for " + in_quotes(name.text) + ", got " + in_quotes(token.text));
      }
      const Dof dof = dofs[k];
      if (is_rotation(dof)) {
        // About fixed axes, the first listed applied first.
        rotation = Eigen::AngleAxisd(value * angle_scale_, Eigen::Vector3d::Unit(dof_axis(dof))) * rotation;
      } else if (is_translation(dof)) {
        translation[dof_axis(dof)] = value;
      } else {
        stretch = value;
      }
    }
    const size_t frame = static_cast<size_t>(frame_count_ - 1);
    if (j == 0) {
      // The root's values are global; the `position` and `orientation` presets offset the whole motion.
      const Eigen::Vector3d position = layout_.root_position + translation * layout_.metres_per_unit;
      for (int c = 0; c < 3; ++c) motion_.root_positions[3 * frame + c] = static_cast<float>(position[c]);
      rotation = track.axis * rotation;
    } else {
      rotation = track.axis * rotation * track.axis.conjugate();
      translation_[j] = translation;
      stretch_[j] = stretch;
    }
    const Eigen::Quaternionf q = rotation.normalized().cast<float>();
    float* out = &motion_.local_rotations[4 * (frame * layout_.tracks.size() + static_cast<size_t>(j))];
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z(), out[3] = q.w();
    listed_[j] = 1;
    ++listed_count_;
    if (frame_count_ == 1) first_order_.push_back(j);
    return {};
  }

  std::string_view text_;
  std::string_view file_;
  const Layout& layout_;
  bool degrees_;
  double angle_scale_ = kRadiansPerDegree;
  double frame_rate_ = kDefaultFrameRate;
  std::optional<int> stated_frames_;
  int stated_frames_line_ = 0;
  int frame_count_ = 0;
  int frame_number_ = 0;
  int frame_line_ = 0;
  std::vector<char> listed_first_;  // per joint: listed in the first frame
  std::vector<int> first_order_;    // joints in the order the first frame lists them
  std::vector<char> listed_;
  int listed_count_ = 0;
  int first_count_ = 0;
  std::vector<Eigen::Vector3d> translation_;  // file units, this frame's tx ty tz per joint
  std::vector<double> stretch_;               // file units, this frame's l per joint
  Motion motion_;
};

}  // namespace

Result<ParsedMotion> read_asf_amc(std::string_view asf_text, std::string_view asf_name, std::string_view amc_text,
                                  std::string_view amc_name, const ReadOptions& options) {
  Result<Asf> asf = AsfParser(asf_text, asf_name).parse();
  if (!asf) return asf.error();
  // File lengths are inches times the `length` factor (Acclaim), unless the caller names the unit.
  const double scale_m = options.unit ? metres_per_unit(*options.unit) : kMetresPerInch / asf->length_factor;
  const Layout layout = build_layout(*asf, scale_m);
  if (const auto problem = skeleton_limits_problem(layout.skeleton)) return parse_error(asf_name, 0, 0, *problem);
  Result<Motion> motion = AmcParser(amc_text, amc_name, layout, asf->degrees).parse();
  if (!motion) return motion.error();

  ParsedMotion parsed;
  parsed.skeleton = layout.skeleton;
  parsed.motion = std::move(*motion);
  parsed.unit_source = options.unit ? "given" : "ASF units";
  const double height_m = parsed.skeleton.rest_height();
  if (height_m < kMinHumanHeightM || height_m > kMaxHumanHeightM) {
    char note[160];
    std::snprintf(note, sizeof note, "; rest height %.2f m is outside a standing human's %.1f-%.1f m", height_m,
                  kMinHumanHeightM, kMaxHumanHeightM);
    parsed.unit_source += note;
  }
  return parsed;
}

}  // namespace mw
