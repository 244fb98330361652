// The ASF parser: Acclaim Skeleton File Definition V1.10, as CMU and HDM05 write it (motion/impl/acclaim.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "motion/impl/acclaim.h"
#include "motion/text_scan.h"
#include "motion/units.h"

namespace mw::impl {
namespace {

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
      if (!fits_float(out[k])) return fail(line, token, in_quotes(key.text) + ": " + outside_float_range(out[k]));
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
      const Result<EulerOrder> order = parse_euler_order(line.tokens[1].text);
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
    if (!in_bone_) return begin_bone(line);
    if (iequals(key.text, "end")) return end_bone(line);
    if (iequals(key.text, "id")) {
      in_limits_ = false;
      return {};  // ids are not needed: bones are named in the hierarchy and the AMC
    }
    if (iequals(key.text, "name")) {
      in_limits_ = false;
      return on_bone_name(line);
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
      return on_bone_axis(line);
    }
    if (iequals(key.text, "dof")) {
      in_limits_ = false;
      return on_bone_dofs(line);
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

  // The 'begin' that opens a bone block of :bonedata.
  Status begin_bone(const Line& line) {
    const Token& key = line.tokens[0];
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

  Status on_bone_name(const Line& line) {
    if (line.tokens.size() < 2) return fail(line.number, line.end_column(), "expected a bone name after 'name'");
    bone_.name = std::string(line.tokens[1].text);
    if (iequals(bone_.name, "root")) {
      return fail(line, line.tokens[1], "a bone named 'root'; expected another name (root is the :root section)");
    }
    return no_more(line, 2);
  }

  // axis: three angles, then their order.
  Status on_bone_axis(const Line& line) {
    if (Status s = vector3(line, bone_.axis); !s) return s;
    if (line.tokens.size() < 5) {
      return fail(line.number, line.end_column(), "expected an axis order such as XYZ after the three angles");
    }
    const Result<EulerOrder> order = parse_euler_order(line.tokens[4].text);
    if (!order) {
      return fail(line, line.tokens[4], "unknown axis order " + in_quotes(line.tokens[4].text) + "; expected e.g. XYZ");
    }
    bone_.axis_order = *order;
    return no_more(line, 5);
  }

  Status on_bone_dofs(const Line& line) {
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

}  // namespace

Result<Asf> parse_asf(std::string_view text, std::string_view file) { return AsfParser(text, file).parse(); }

}  // namespace mw::impl
