#include "motion/kinect_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "motion/file_io.h"
#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

constexpr int kKinectJoints = 25;
constexpr int kFieldsPerLine = 1 + 4 * kKinectJoints;

bool parse_field(std::string_view field, double& out) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r'))
    field.remove_suffix(1);
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
  return ec == std::errc() && end == field.data() + field.size();
}

}  // namespace

Result<PositionCapture> read_kinect_csv(std::string_view text, std::string_view file_name) {
  MW_TRY(check_line_endings(text, file_name));
  PositionCapture capture;
  for (std::string_view name : kinect_v2_joint_names()) capture.joint_names.emplace_back(name);
  double first_stamp = 0, last_stamp = 0;
  LineCursor cursor(text);
  std::string_view line;
  while (cursor.next(line)) {
    const int line_number = cursor.line_number();
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;

    int field_index = 0;
    size_t field_start = 0;
    double values[kFieldsPerLine];
    while (true) {
      const size_t comma = line.find(',', field_start);
      const std::string_view field =
          line.substr(field_start, comma == std::string_view::npos ? line.npos : comma - field_start);
      // KinectReader ends each line with a comma.
      if (comma == std::string_view::npos && field.find_first_not_of(" \t\r") == std::string_view::npos &&
          field_index > 0) {
        break;
      }
      if (field_index >= kFieldsPerLine) {
        return parse_error(file_name, line_number, static_cast<int>(field_start) + 1,
                           "more than " + std::to_string(kFieldsPerLine) + " fields");
      }
      if (!parse_field(field, values[field_index])) {
        return parse_error(file_name, line_number, static_cast<int>(field_start) + 1,
                           "expected a number, got '" + std::string(field.substr(0, 40)) + "'");
      }
      // std::from_chars reads "inf" and "nan"; positions are kept as floats, so 1e39 is as bad.
      if (!std::isfinite(values[field_index]) || (field_index > 0 && !fits_float(values[field_index]))) {
        return parse_error(file_name, line_number, static_cast<int>(field_start) + 1,
                           std::isfinite(values[field_index])
                               ? outside_float_range(values[field_index])
                               : "expected a finite number, got '" + std::string(trim(field).substr(0, 40)) + "'");
      }
      ++field_index;
      if (comma == std::string_view::npos) break;
      field_start = comma + 1;
    }
    if (field_index != kFieldsPerLine) {
      return parse_error(file_name, line_number, 0,
                         "expected " + std::to_string(kFieldsPerLine) + " fields (timestamp, 25 joints x 4), got " +
                             std::to_string(field_index));
    }
    const double stamp = values[0];
    if (capture.frame_times_s.empty())
      first_stamp = stamp;
    else if (stamp <= last_stamp) {
      return parse_error(file_name, line_number, 1, "timestamp does not increase");
    }
    last_stamp = stamp;
    capture.frame_times_s.push_back((stamp - first_stamp) * 1e-7);
    for (int j = 0; j < kKinectJoints; ++j) {
      for (int c = 0; c < 3; ++c) capture.positions.push_back(static_cast<float>(values[1 + 4 * j + c]));
      const double state = values[4 + 4 * j];
      if (state != 0 && state != 1 && state != 2) {
        return parse_error(file_name, line_number, 0,
                           "tracking state of joint " + std::to_string(j + 1) + " must be 0, 1 or 2");
      }
      capture.tracking.push_back(static_cast<unsigned char>(state));
    }
  }
  if (capture.frame_times_s.empty()) return parse_error(file_name, 0, 0, "no frames");
  // The mean rate of the timestamps (100 ns ticks) must be one the project handles, as every reader's must.
  if (capture.frame_times_s.size() > 1) {
    const double rate = static_cast<double>(capture.frame_times_s.size() - 1) / capture.frame_times_s.back();
    if (const auto problem = frame_rate_problem(rate)) {
      return parse_error(file_name, 0, 0, "timestamps give a mean " + *problem);
    }
  }
  return capture;
}

Result<PositionCapture> read_kinect_csv_file(const std::filesystem::path& path) {
  auto text = read_regular_file(path, kMaxTextFileBytes);
  if (!text) return text.error();
  return read_kinect_csv(*text, path.string());
}

std::vector<float> resample_positions(const PositionCapture& capture, double frame_rate, int& frame_count) {
  const int joints = capture.joint_count();
  const double last = capture.frame_times_s.empty() ? 0.0 : capture.frame_times_s.back();
  frame_count = capture.frame_times_s.empty() ? 0 : static_cast<int>(std::floor(last * frame_rate + 1e-9)) + 1;
  std::vector<float> out(static_cast<size_t>(frame_count) * joints * 3);
  size_t segment = 0;
  for (int f = 0; f < frame_count; ++f) {
    const double t = f / frame_rate;
    while (segment + 1 < capture.frame_times_s.size() && capture.frame_times_s[segment + 1] < t) ++segment;
    const size_t next = std::min(segment + 1, capture.frame_times_s.size() - 1);
    const double t0 = capture.frame_times_s[segment], t1 = capture.frame_times_s[next];
    const float w = t1 > t0 ? static_cast<float>(std::clamp((t - t0) / (t1 - t0), 0.0, 1.0)) : 0.0f;
    const float* a = &capture.positions[segment * joints * 3];
    const float* b = &capture.positions[next * joints * 3];
    float* o = &out[static_cast<size_t>(f) * joints * 3];
    for (int i = 0; i < joints * 3; ++i) o[i] = a[i] + w * (b[i] - a[i]);
  }
  return out;
}

}  // namespace mw
