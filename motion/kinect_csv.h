// Kinect v2 joint captures as LabanotationSuite's KinectReader writes them: one CSV line per frame, a timestamp in
// 100 ns units, then 25 joints x (x, y, z, tracking state) in camera space (metres, Y up, right-handed).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

// Global joint positions sampled at (possibly uneven) times.
struct PositionCapture {
  std::vector<std::string> joint_names;
  std::vector<double> frame_times_s;    // seconds from the first sample (the first is 0)
  std::vector<float> positions;         // [frames x joints x 3], metres
  std::vector<unsigned char> tracking;  // [frames x joints]: 0 not tracked, 1 inferred, 2 tracked

  int frame_count() const { return static_cast<int>(frame_times_s.size()); }
  int joint_count() const { return static_cast<int>(joint_names.size()); }
};

Result<PositionCapture> read_kinect_csv(std::string_view text, std::string_view file_name);
Result<PositionCapture> read_kinect_csv_file(const std::filesystem::path& path);

// Positions at uniform times 0, 1/frame_rate, ... up to the last sample, linearly interpolated:
// [frames x joints x 3]. Kinect drops frames now and then; generation wants a fixed rate.
std::vector<float> resample_positions(const PositionCapture& capture, double frame_rate, int& frame_count);

}  // namespace mw
