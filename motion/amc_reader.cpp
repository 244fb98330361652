// The AMC parser, and read_asf_amc: an ASF and an AMC read into one ParsedMotion (motion/asf_amc.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motion/asf_amc.h"
#include "motion/impl/acclaim.h"
#include "motion/text_scan.h"
#include "motion/units.h"

namespace mw::impl {
namespace {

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
      // The motion keeps floats: a value finite as a double but not as a float would be stored as inf or NaN.
      if (!fits_float(value)) return fail(line, token, in_quotes(name.text) + ": " + outside_float_range(value));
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
      for (int c = 0; c < 3; ++c) {
        if (!fits_float(position[c])) {
          return fail(line, name, "root position in metres: " + outside_float_range(position[c]));
        }
        motion_.root_positions[3 * frame + c] = static_cast<float>(position[c]);
      }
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

Result<Motion> parse_amc(std::string_view text, std::string_view file, const Layout& layout, bool asf_degrees) {
  return AmcParser(text, file, layout, asf_degrees).parse();
}

}  // namespace mw::impl

namespace mw {

Result<ParsedMotion> read_asf_amc(std::string_view asf_text, std::string_view asf_name, std::string_view amc_text,
                                  std::string_view amc_name, const ReadOptions& options) {
  MW_TRY(check_line_endings(asf_text, asf_name));
  MW_TRY(check_line_endings(amc_text, amc_name));
  Result<impl::Asf> asf = impl::parse_asf(asf_text, asf_name);
  if (!asf) return asf.error();
  // File lengths are inches times the `length` factor (Acclaim), unless the caller names the unit.
  const double scale_m = options.unit ? metres_per_unit(*options.unit) : impl::kMetresPerInch / asf->length_factor;
  const impl::Layout layout = impl::build_layout(*asf, scale_m);
  if (const auto problem = skeleton_limits_problem(layout.skeleton)) return parse_error(asf_name, 0, 0, *problem);
  Result<Motion> motion = impl::parse_amc(amc_text, amc_name, layout, asf->degrees);
  if (!motion) return motion.error();

  ParsedMotion parsed;
  parsed.skeleton = layout.skeleton;
  parsed.motion = std::move(*motion);
  parsed.unit_source = options.unit ? "given" : "ASF units";
  const double height_m = parsed.skeleton.rest_height();
  if (height_doubts_unit(height_m)) {
    char note[200];
    std::snprintf(note, sizeof note,
                  "; rest height %.3f m is outside %.1f-%.1f m, where a wrong unit (by 2.54 or 10) would put it",
                  height_m, kMinPlausibleHeightM, kMaxPlausibleHeightM);
    parsed.unit_source += note;
    parsed.unit_in_doubt = !options.unit;
  }
  return parsed;
}

}  // namespace mw
