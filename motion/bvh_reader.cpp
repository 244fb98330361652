// BVH reader: one pass over the bytes, numbers parsed in place with fast_float.
//
// Positions in errors are found only when an error happens, by counting line ends up to the failing byte, so the
// hot loop carries no line bookkeeping beyond what the format needs (one frame per line).
#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "motion/bvh.h"
#include "motion/kinematics.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Where a joint's channels go, resolved once per joint from its CHANNELS line.
struct ChannelPlan {
  int channel_count = 0;
  int rotation_count = 0;
  std::array<int, 3> rotation_channel{};  // channel index within the joint for rotation k of the order
  std::array<Axis, 3> rotation_axis{};    // the axis of rotation k
  int position_count = 0;
  std::array<int, 3> position_axis{};  // for position channel k (in file order), its axis
  std::array<int, 3> position_channel{};
};

// q * (c + s e_axis), written out per axis: the Hamilton product with a single-axis quaternion, without building
// one (writing one lane of a vector and reading it whole stalls store-to-load forwarding in the hot loop).
inline void multiply_by_axis_rotation(float q[4], Axis axis, float c, float s) {
  const float x = q[0], y = q[1], z = q[2], w = q[3];
  switch (axis) {
    case Axis::X:
      q[0] = x * c + w * s;
      q[1] = y * c + z * s;
      q[2] = z * c - y * s;
      q[3] = w * c - x * s;
      break;
    case Axis::Y:
      q[0] = x * c - z * s;
      q[1] = y * c + w * s;
      q[2] = z * c + x * s;
      q[3] = w * c - y * s;
      break;
    case Axis::Z:
      q[0] = x * c + y * s;
      q[1] = y * c - x * s;
      q[2] = z * c + w * s;
      q[3] = w * c - z * s;
      break;
  }
}

// The exact powers of ten a double holds.
constexpr std::array<double, 23> kPowersOfTen = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The common case of a motion line, [-+]digits[.digits] with at most 15 significant digits, by Clinger's fast
// path: the digits as an exact integer divided by an exact power of ten is the correctly rounded double, the
// same value fast_float gives. Anything else (exponents, long mantissas, nan, junk) returns nullptr and goes to
// fast_float, which also decides what is an error.
inline const char* parse_plain_decimal(const char* p, const char* end, double& value) {
  const bool negative = *p == '-';
  if (*p == '-' || *p == '+') ++p;
  uint64_t mantissa = 0;
  int digits = 0;
  while (p < end && static_cast<unsigned>(*p - '0') < 10u) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    ++p;
    ++digits;
  }
  int fraction_digits = 0;
  if (p < end && *p == '.') {
    ++p;
    while (p < end && static_cast<unsigned>(*p - '0') < 10u) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      ++p;
      ++fraction_digits;
    }
  }
  digits += fraction_digits;
  if (digits == 0 || digits > 15) return nullptr;
  if (p < end && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) return nullptr;
  const double magnitude = static_cast<double>(mantissa) / kPowersOfTen[fraction_digits];
  value = negative ? -magnitude : magnitude;
  return p;
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view file_name) : text_(text), file_(file_name), pos_(0) {}

  Result<ParsedMotion> run(const ReadOptions& options);

 private:
  // The error at byte `at`: line and column counted from the start of the text.
  Error error_at(size_t at, std::string_view what) const {
    const TextPosition position = text_position(text_, at);
    return parse_error(file_, position.line, position.column, what);
  }
  Error error_here(std::string_view what) const { return error_at(pos_, what); }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  void skip_blank() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
  }
  bool at_end() const { return pos_ >= text_.size(); }

  // The next whitespace-delimited token, or empty at the end.
  std::string_view next_token() {
    skip_space();
    const size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::string_view peek_token() {
    const size_t saved = pos_;
    const std::string_view token = next_token();
    pos_ = saved;
    return token;
  }
  // The rest of the line, trimmed (joint names may hold spaces).
  std::string_view rest_of_line() {
    skip_blank();
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    size_t end = pos_;
    while (end > start && is_blank(text_[end - 1])) --end;
    return text_.substr(start, end - start);
  }

  Status expect(std::string_view keyword, std::string_view context);
  Result<double> parse_number(std::string_view what);
  Status parse_joint(int parent, bool is_root, int depth);
  Status parse_offset(Eigen::Vector3f& offset);
  Status parse_channels(Joint& joint);
  Status parse_motion_header();
  Status parse_frames();
  std::vector<int> translated_joints() const;
  Status check_frame_count_fits(int channels);
  Status read_frame_values(const char*& p, int f, int channels, double* values);
  void store_frame(int f, const double* values);
  Status check_no_more_frames(const char* p);
  Status check_binary() const;

  std::string_view text_;
  std::string_view file_;
  size_t pos_;
  Skeleton skeleton_;
  std::unordered_map<std::string, size_t> joint_name_at_;  // each joint's name and where it was given
  std::vector<ChannelPlan> plans_;
  int frame_count_ = 0;
  double frame_time_s_ = 0.0;
  double frame_rate_ = 0.0;  // a whole rate when the frame time is its rounding
  Motion motion_;
};

Status Parser::check_binary() const {
  const size_t probe = std::min<size_t>(text_.size(), 4096);
  for (size_t i = 0; i < probe; ++i) {
    const unsigned char c = static_cast<unsigned char>(text_[i]);
    if (c == 0 || (c < 0x20 && !is_space(static_cast<char>(c)))) {
      return error_at(i, "binary data: expected a BVH text file starting with HIERARCHY");
    }
  }
  return {};
}

Status Parser::expect(std::string_view keyword, std::string_view context) {
  skip_space();
  const size_t at = pos_;
  const std::string_view token = next_token();
  if (token != keyword) {
    const std::string found = token.empty() ? "end of file" : "'" + std::string(token.substr(0, 40)) + "'";
    return error_at(at, "expected '" + std::string(keyword) + "' " + std::string(context) + ", found " + found);
  }
  return {};
}

Result<double> Parser::parse_number(std::string_view what) {
  skip_space();
  const size_t at = pos_;
  const char* first = text_.data() + pos_;
  const char* last = text_.data() + text_.size();
  if (first < last && *first == '+') ++first;
  double value = 0.0;
  const auto parsed = fast_float::from_chars(first, last, value);
  if (parsed.ec != std::errc() || (parsed.ptr < last && !is_space(*parsed.ptr))) {
    const std::string found = at_end() ? "end of file" : "'" + std::string(peek_token().substr(0, 40)) + "'";
    return error_at(at, "expected a number for " + std::string(what) + ", found " + found);
  }
  if (!std::isfinite(value)) return error_at(at, "expected a finite number for " + std::string(what));
  pos_ = static_cast<size_t>(parsed.ptr - text_.data());
  return value;
}

Status Parser::parse_offset(Eigen::Vector3f& offset) {
  if (auto status = expect("OFFSET", "after '{'"); !status) return status;
  for (int k = 0; k < 3; ++k) {
    skip_space();
    const size_t at = pos_;
    auto value = parse_number("OFFSET");
    if (!value) return value.error();
    if (!fits_float(*value)) return error_at(at, "OFFSET: " + outside_float_range(*value));
    offset[k] = static_cast<float>(*value);
  }
  return {};
}

Status Parser::parse_channels(Joint& joint) {
  ChannelPlan plan;
  if (auto status = expect("CHANNELS", "after OFFSET"); !status) return status;
  skip_space();
  const size_t count_at = pos_;
  auto count = parse_number("the channel count");
  if (!count) return count.error();
  if (*count < 0 || *count > 6 || *count != std::floor(*count)) {
    return error_at(count_at, "expected a channel count from 0 to 6");
  }
  std::array<Axis, 3> rotation_axes{};
  bool axis_used[3] = {false, false, false};
  for (int c = 0; c < static_cast<int>(*count); ++c) {
    skip_space();
    const size_t at = pos_;
    const std::string_view name = next_token();
    int index = -1;
    for (int k = 0; k < 6; ++k) {
      if (name == channel_name(Channel(k))) index = k;
    }
    if (index < 0) {
      return error_at(at,
                      "expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation, "
                      "Zrotation), found '" +
                          std::string(name.substr(0, 40)) + "'");
    }
    const Channel channel = Channel(index);
    if (std::find(joint.channels.begin(), joint.channels.end(), channel) != joint.channels.end()) {
      return error_at(at, "channel '" + std::string(name) + "' listed twice for joint '" + joint.name + "'");
    }
    joint.channels.push_back(channel);
    if (is_position_channel(channel)) {
      plan.position_axis[plan.position_count] = index;
      plan.position_channel[plan.position_count++] = c;
    } else {
      const int axis = index - 3;
      rotation_axes[plan.rotation_count] = Axis(axis);
      axis_used[axis] = true;
      plan.rotation_channel[plan.rotation_count++] = c;
    }
  }
  // Fewer than three rotation channels: the missing axes come last with a zero angle.
  for (int k = plan.rotation_count, axis = 0; k < 3; ++k) {
    while (axis_used[axis]) ++axis;
    rotation_axes[k] = Axis(axis);
    axis_used[axis] = true;
    plan.rotation_channel[k] = -1;
  }
  joint.rotation_order = *euler_order_from_axes(rotation_axes[0], rotation_axes[1], rotation_axes[2]);
  plan.rotation_axis = rotation_axes;
  plan.channel_count = static_cast<int>(joint.channels.size());
  plans_.push_back(plan);
  return {};
}

Status Parser::parse_joint(int parent, bool is_root, int depth) {
  if (depth > kMaxSkeletonDepth) {
    return error_here("joints nested deeper than " + std::to_string(kMaxSkeletonDepth) + " levels");
  }
  if (skeleton_.joint_count() >= kMaxJointCount) {
    return error_here("more than " + std::to_string(kMaxJointCount) + " joints, the most this build reads");
  }
  Joint joint;
  joint.parent = parent;
  const size_t name_at = pos_;
  joint.name = std::string(rest_of_line());
  if (joint.name.empty())
    return error_at(name_at, std::string("expected a joint name after ") + (is_root ? "ROOT" : "JOINT"));
  // Joints are found by name (roles, retargeting, the AMC and GLB writers): a second joint of a name is refused.
  if (const auto [first, added] = joint_name_at_.emplace(joint.name, name_at); !added) {
    return error_at(name_at, "a second joint named '" + joint.name + "' (the first is on line " +
                                 std::to_string(text_position(text_, first->second).line) +
                                 "); expected unique joint names");
  }
  if (auto status = expect("{", "after the joint name '" + joint.name + "'"); !status) return status;
  if (auto status = parse_offset(joint.offset); !status) return status;
  if (auto status = parse_channels(joint); !status) return status;
  const int index = skeleton_.joint_count();
  skeleton_.joints.push_back(std::move(joint));
  while (true) {
    skip_space();
    const size_t at = pos_;
    const std::string_view token = next_token();
    if (token == "}") return {};
    if (token == "JOINT") {
      if (auto status = parse_joint(index, false, depth + 1); !status) return status;
    } else if (token == "End") {
      if (auto status = expect("Site", "after 'End'"); !status) return status;
      if (auto status = expect("{", "after 'End Site'"); !status) return status;
      Eigen::Vector3f end_site;
      if (auto status = parse_offset(end_site); !status) return status;
      if (auto status = expect("}", "to close the End Site"); !status) return status;
      skeleton_.joints[index].end_site = end_site;
    } else if (token.empty()) {
      return error_at(at, "unexpected end of file: expected '}' to close joint '" + skeleton_.joints[index].name + "'");
    } else {
      return error_at(at, "unknown keyword '" + std::string(token.substr(0, 40)) +
                              "': expected JOINT, End Site or '}' in joint '" + skeleton_.joints[index].name + "'");
    }
  }
}

Status Parser::parse_motion_header() {
  if (auto status = expect("MOTION", "after the hierarchy"); !status) return status;
  if (auto status = expect("Frames:", "after MOTION"); !status) return status;
  skip_space();
  const size_t frames_at = pos_;
  auto frames = parse_number("Frames:");
  if (!frames) return frames.error();
  if (*frames < 0 || *frames != std::floor(*frames) || *frames > 1e8) {
    return error_at(frames_at, "expected a whole, non-negative frame count after 'Frames:'");
  }
  frame_count_ = static_cast<int>(*frames);
  if (auto status = expect("Frame", "after the frame count"); !status) return status;
  if (auto status = expect("Time:", "after 'Frame'"); !status) return status;
  skip_space();
  const size_t time_at = pos_;
  auto frame_time = parse_number("Frame Time:");
  if (!frame_time) return frame_time.error();
  if (!(*frame_time > 0.0)) return error_at(time_at, "expected a positive frame time in seconds");
  if (const auto problem = frame_rate_problem(1.0 / *frame_time)) {
    return error_at(time_at,
                    "'Frame Time: " + std::string(text_.substr(time_at, pos_ - time_at)) + "' is a " + *problem);
  }
  frame_time_s_ = *frame_time;
  // Exporters print 1/60 as 0.016667: when a whole frame rate explains the printed digits, it is that rate.
  const std::string_view printed = text_.substr(time_at, pos_ - time_at);
  const size_t point = printed.find('.');
  if (point != std::string_view::npos && printed.find_first_of("eE") == std::string_view::npos) {
    const double resolution = 0.5 * std::pow(10.0, -static_cast<double>(printed.size() - point - 1));
    const double whole_rate = std::round(1.0 / frame_time_s_);
    if (whole_rate >= 1.0 && std::abs(1.0 / whole_rate - frame_time_s_) <= resolution) frame_rate_ = whole_rate;
  }
  // The frames start on the next line.
  skip_blank();
  if (!at_end() && text_[pos_] != '\n') return error_here("expected the end of the 'Frame Time:' line");
  return {};
}

Status Parser::parse_frames() {
  const int joints = skeleton_.joint_count();
  const int channels = skeleton_.channel_count();
  const std::vector<int> translated = translated_joints();
  motion_.frame_rate = frame_rate_ > 0.0 ? frame_rate_ : 1.0 / frame_time_s_;
  if (auto status = check_frame_count_fits(channels); !status) return status;
  motion_.allocate(frame_count_, joints, translated);
  std::vector<double> values(static_cast<size_t>(channels));
  const char* p = text_.data() + pos_;
  for (int f = 0; f < frame_count_; ++f) {
    if (auto status = read_frame_values(p, f, channels, values.data()); !status) return status;
    store_frame(f, values.data());
  }
  return check_no_more_frames(p);
}

// The joints after the root with position channels: the motion's translation tracks, in joint order.
std::vector<int> Parser::translated_joints() const {
  std::vector<int> translated;
  for (int j = 1; j < skeleton_.joint_count(); ++j) {
    if (plans_[j].position_count > 0) translated.push_back(j);
  }
  return translated;
}

// 'Frames:' is a claim: a frame line holds at least one character and one separator per channel, so what the
// rest of the file can hold bounds the allocation (a 260 KB file claiming 10 million frames is refused here).
Status Parser::check_frame_count_fits(int channels) {
  const size_t bytes_left = text_.size() - std::min(pos_, text_.size());
  const size_t min_frame_bytes = 2 * static_cast<size_t>(std::max(channels, 1));
  if (static_cast<size_t>(frame_count_) > bytes_left / min_frame_bytes + 1) {
    return error_here("'Frames: " + std::to_string(frame_count_) + "' cannot fit in the " + std::to_string(bytes_left) +
                      " bytes left in the file (a frame of " + std::to_string(channels) + " channels takes at least " +
                      std::to_string(min_frame_bytes) + ")");
  }
  return {};
}

// Frame f's line, from `p` on: one number per channel into `values`; `p` is left at the line's end.
Status Parser::read_frame_values(const char*& p, int f, int channels, double* values) {
  const char* const begin = text_.data();
  const char* const end = begin + text_.size();
  // Move to the start of this frame's line: past the previous line end and any blank lines.
  while (p < end && (*p == '\n' || is_blank(*p))) ++p;
  if (p >= end) {
    pos_ = text_.size();
    return error_here("unexpected end of file: 'Frames:' says " + std::to_string(frame_count_) + " frames, found " +
                      std::to_string(f));
  }
  for (int c = 0; c < channels; ++c) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (p >= end || *p == '\n' || *p == '\r') {
      pos_ = static_cast<size_t>(p - begin);
      return error_here("frame " + std::to_string(f) + " has " + std::to_string(c) + " values, expected " +
                        std::to_string(channels) + " (one per channel)");
    }
    if (const char* after = parse_plain_decimal(p, end, values[c])) {
      p = after;
      continue;  // a plain decimal has at most a few digits before its point: it fits a float
    }
    const char* first = (*p == '+') ? p + 1 : p;
    const auto parsed = fast_float::from_chars(first, end, values[c]);
    if (parsed.ec != std::errc() || (parsed.ptr < end && !is_space(*parsed.ptr)) || !std::isfinite(values[c])) {
      pos_ = static_cast<size_t>(p - begin);
      return error_here("expected a finite number for channel " + std::to_string(c + 1) + " of frame " +
                        std::to_string(f) + ", found '" + std::string(peek_token().substr(0, 40)) + "'");
    }
    // Finite as a double is not enough: the motion keeps floats (1e39 would be inf, a rotation of 1e300 NaN).
    if (!fits_float(values[c])) {
      pos_ = static_cast<size_t>(p - begin);
      return error_here("channel " + std::to_string(c + 1) + " of frame " + std::to_string(f) + ": " +
                        outside_float_range(values[c]));
    }
    p = parsed.ptr;
  }
  while (p < end && is_blank(*p)) ++p;
  if (p < end && *p != '\n') {
    pos_ = static_cast<size_t>(p - begin);
    return error_here("frame " + std::to_string(f) + " has more than " + std::to_string(channels) +
                      " values (one per channel)");
  }
  return {};
}

// Converts frame f's line into the motion's tracks.
void Parser::store_frame(int f, const double* values) {
  const int joints = skeleton_.joint_count();
  const double* v = values;
  float* rotations = &motion_.local_rotations[static_cast<size_t>(f) * joints * 4];
  int slot = 0;
  for (int j = 0; j < joints; ++j) {
    const ChannelPlan& plan = plans_[j];
    if (plan.position_count > 0) {
      Eigen::Vector3f position = j == 0 ? Eigen::Vector3f::Zero() : skeleton_.joints[j].offset;
      for (int k = 0; k < plan.position_count; ++k) {
        position[plan.position_axis[k]] = static_cast<float>(v[plan.position_channel[k]]);
      }
      if (j == 0) {
        motion_.root_position(f) = position;
      } else {
        motion_.joint_translation(f, slot++) = position;
      }
    } else if (j == 0) {
      motion_.root_position(f) = skeleton_.joints[0].offset;
    }
    // Half-angle sines and cosines in float: enough for 1e-6 m over a body, and a third of double's cost.
    float* q = rotations + 4 * j;  // x, y, z, w, as Eigen stores a quaternion
    q[0] = q[1] = q[2] = 0.0f;
    q[3] = 1.0f;
    for (int k = 0; k < plan.rotation_count; ++k) {
      const float half = static_cast<float>(v[plan.rotation_channel[k]] * (0.5 * kDegToRad));
      multiply_by_axis_rotation(q, plan.rotation_axis[k], std::cos(half), std::sin(half));
    }
    v += plan.channel_count;
  }
}

// Anything but blank lines after the last frame is a frame too many.
Status Parser::check_no_more_frames(const char* p) {
  const char* const begin = text_.data();
  const char* const end = begin + text_.size();
  while (p < end && is_space(*p)) ++p;
  if (p < end) {
    pos_ = static_cast<size_t>(p - begin);
    return error_here("more motion lines than 'Frames: " + std::to_string(frame_count_) + "' says");
  }
  pos_ = text_.size();
  return {};
}

// The median over the take (up to 255 frames spread over it) of the body's lowest point along Y, joints and end
// sites, with the root positions as they are in `motion`.
float median_lowest_point(const Skeleton& skeleton, const Motion& motion) {
  const int samples = std::min(motion.frame_count, 255);
  std::vector<float> positions(static_cast<size_t>(skeleton.joint_count()) * 3);
  std::vector<float> rotations(static_cast<size_t>(skeleton.joint_count()) * 4);
  std::vector<float> lowest;
  lowest.reserve(static_cast<size_t>(samples));
  for (int s = 0; s < samples; ++s) {
    const int frame =
        samples == 1 ? 0 : static_cast<int>(static_cast<int64_t>(s) * (motion.frame_count - 1) / (samples - 1));
    frame_global_pose(skeleton, motion, frame, positions.data(), rotations.data());
    float low = positions[1];
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      low = std::min(low, positions[3 * j + 1]);
      if (skeleton.joints[j].end_site) {
        const Eigen::Map<const Eigen::Quaternionf> rotation(&rotations[4 * j]);
        low = std::min(low, positions[3 * j + 1] + (rotation * *skeleton.joints[j].end_site).y());
      }
    }
    lowest.push_back(low);
  }
  std::nth_element(lowest.begin(), lowest.begin() + lowest.size() / 2, lowest.end());
  return lowest[lowest.size() / 2];
}

// Whether the root's position channels are displacements from its OFFSET (the BVH convention, and iClone's export
// of CMU's data) rather than absolute positions (what most exporters write, with OFFSET 0 0 0 or the first frame's
// position). Decided by where each reading puts the feet over the whole take: on the floor (the lowest point near
// Y = 0), not an OFFSET's height above or below it. An OFFSET with hardly any height cannot move the feet; then the
// first frame decides: displacements when it lies much nearer zero than the offset.
RootReading choose_root_reading(const Skeleton& skeleton, const Motion& motion) {
  if (motion.frame_count == 0 || !skeleton.joints[0].has_position_channels()) return RootReading::Absolute;
  const Eigen::Vector3f offset = skeleton.joints[0].offset;
  if (offset.norm() == 0.0f) return RootReading::Absolute;
  const float body_height = std::max(static_cast<float>(skeleton.rest_height()), 1e-6f);
  if (std::abs(offset.y()) > 0.05f * body_height) {
    const float floor_if_absolute = median_lowest_point(skeleton, motion);
    const float floor_if_displaced = floor_if_absolute + offset.y();
    return std::abs(floor_if_displaced) < std::abs(floor_if_absolute) ? RootReading::Displacement
                                                                      : RootReading::Absolute;
  }
  const Eigen::Vector3f first = motion.root_position(0);
  return first.norm() < 0.25f * (first - offset).norm() ? RootReading::Displacement : RootReading::Absolute;
}

Result<ParsedMotion> Parser::run(const ReadOptions& options) {
  if (text_.empty()) return parse_error(file_, 0, 0, "empty file: expected a BVH file starting with HIERARCHY");
  if (auto status = check_binary(); !status) return status.error();
  if (auto status = check_line_endings(text_, file_); !status) return status.error();
  // A UTF-8 byte order mark is harmless.
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  if (auto status = expect("HIERARCHY", "at the start of a BVH file"); !status) return status.error();
  if (auto status = expect("ROOT", "after HIERARCHY"); !status) return status.error();
  if (auto status = parse_joint(-1, true, 0); !status) return status.error();
  if (peek_token() == "ROOT") return error_here("a second ROOT: MotionWave reads BVH files with one skeleton");
  if (auto status = parse_motion_header(); !status) return status.error();
  if (auto status = parse_frames(); !status) return status.error();

  ParsedMotion parsed;
  parsed.skeleton = std::move(skeleton_);
  parsed.motion = std::move(motion_);
  parsed.skeleton.source_format = "bvh";
  Skeleton& skeleton = parsed.skeleton;
  Motion& motion = parsed.motion;
  parsed.root_reading = choose_root_reading(skeleton, motion);
  if (parsed.root_reading == RootReading::Displacement) {
    for (int f = 0; f < motion.frame_count; ++f) motion.root_position(f) += skeleton.joints[0].offset;
  }
  double metres_per_source_unit = 1.0;
  if (options.unit) {
    metres_per_source_unit = metres_per_unit(*options.unit);
    parsed.unit_source = "given: " + std::string(length_unit_name(*options.unit));
  } else {
    const double height = estimate_standing_height(skeleton, motion);
    const UnitGuess guess = infer_length_unit(height);
    metres_per_source_unit = metres_per_unit(guess.unit);
    char buffer[160];
    const bool doubt = height_doubts_unit(guess.height_m);
    std::snprintf(buffer, sizeof buffer, "inferred: %s (standing height %.3f m%s)",
                  std::string(length_unit_name(guess.unit)).c_str(), guess.height_m,
                  doubt ? "; outside 0.9-2.8 m, where a wrong unit (by 2.54 or 10) would put it: check the unit" : "");
    parsed.unit_source = buffer;
    parsed.unit_in_doubt = doubt;
  }
  // Recorded with the take (the library keeps unit_source), so which reading was chosen can be seen later.
  if (skeleton.joints[0].has_position_channels()) {
    parsed.unit_source += parsed.root_reading == RootReading::Displacement
                              ? "; root positions: displacements from the root OFFSET"
                              : "; root positions: absolute";
  }
  scale_to_metres(skeleton, motion, metres_per_source_unit);
  return parsed;
}

}  // namespace

Result<ParsedMotion> read_bvh(std::string_view text, std::string_view file_name, const ReadOptions& options) {
  return Parser(text, file_name).run(options);
}

}  // namespace mw
