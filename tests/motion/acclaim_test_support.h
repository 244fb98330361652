// Shared by the ASF and AMC reader tests: line editing of real files, poses, and the fixtures over CMU subject 86,
// HDM05 and malformed variants of the real files.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_data.h"
#include "motion/asf_amc.h"
#include "motion/kinematics.h"
#include "motion/units.h"

namespace mw::acclaim_test {

inline constexpr double kCmuMetresPerUnit = 0.0254 / 0.45;  // `length 0.45`: one unit is 1/0.45 inch

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // the files have CRLF line ends
    lines.push_back(line);
  }
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + '\n';
  return text;
}

// 1-based number of the `occurrence`-th (1-based) line that starts with `prefix`.
inline int line_starting_with(const std::vector<std::string>& lines, const std::string& prefix, int occurrence = 1) {
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(prefix, 0) == 0 && --occurrence == 0) return static_cast<int>(i) + 1;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return 0;
}

// Replaces the `token`-th (0-based) whitespace-separated token of line `number`; returns its 1-based column.
inline int replace_token(std::vector<std::string>& lines, int number, int token, const std::string& replacement) {
  std::string& line = lines[number - 1];
  size_t pos = 0;
  for (int t = 0;; ++t) {
    pos = line.find_first_not_of(' ', pos);
    const size_t end = std::min(line.find(' ', pos), line.size());
    if (t == token) {
      line.replace(pos, end - pos, replacement);
      return static_cast<int>(pos) + 1;
    }
    pos = end;
  }
}

inline std::string location(const std::string& file, int line, int column = 0) {
  return file + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "") + ": ";
}

inline Eigen::Vector3d joint_position(const std::vector<float>& positions, int joint) {
  return Eigen::Vector3d(positions[3 * joint], positions[3 * joint + 1], positions[3 * joint + 2]);
}

struct FramePose {
  std::vector<float> positions;  // [joints x 3]
  std::vector<float> rotations;  // [joints x 4]
};

inline FramePose pose_of(const ParsedMotion& parsed, int frame) {
  FramePose pose;
  pose.positions.resize(parsed.skeleton.joints.size() * 3);
  pose.rotations.resize(parsed.skeleton.joints.size() * 4);
  frame_global_pose(parsed.skeleton, parsed.motion, frame, pose.positions.data(), pose.rotations.data());
  return pose;
}

inline Eigen::Quaterniond global_rotation(const FramePose& pose, int joint) {
  const float* q = &pose.rotations[4 * joint];
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);  // stored x, y, z, w
}

// The lowest and highest Y of a pose, end sites included.
inline std::pair<double, double> vertical_extent(const ParsedMotion& parsed, const FramePose& pose) {
  double low = 1e9;
  double high = -1e9;
  for (int j = 0; j < parsed.skeleton.joint_count(); ++j) {
    Eigen::Vector3d p = joint_position(pose.positions, j);
    low = std::min(low, p.y());
    high = std::max(high, p.y());
    if (const auto& end = parsed.skeleton.joints[j].end_site) {
      p += global_rotation(pose, j) * end->cast<double>();
      low = std::min(low, p.y());
      high = std::max(high, p.y());
    }
  }
  return {low, high};
}

// Acclaim's own matrices, written out independently of the reader: a rotation of `degrees` about one axis.
inline Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}
// `axis x y z XYZ` and `dof rx ry rz` about fixed axes, x first: Rz * Ry * Rx.
inline Eigen::Matrix3d xyz_rotation(double x, double y, double z) {
  return axis_rotation(2, z) * axis_rotation(1, y) * axis_rotation(0, x);
}

// --------------------------------------------------------------------------------------------------------------
// CMU subject 86, trial 01

class AsfAmcCmu86 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asf_text_ = new std::string(testing::read_data_file("amc/cmu86/86.asf"));
    amc_text_ = new std::string(testing::read_data_file("amc/cmu86/86_01.amc"));
    auto result = read_asf_amc(*asf_text_, "86.asf", *amc_text_, "86_01.amc");
    ASSERT_TRUE(result.ok()) << result.error().message;
    parsed_ = new ParsedMotion(std::move(*result));
  }
  static void TearDownTestSuite() {
    delete parsed_;
    delete asf_text_;
    delete amc_text_;
    parsed_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(parsed_, nullptr); }

  static const Skeleton& skeleton() { return parsed_->skeleton; }
  static const Motion& motion() { return parsed_->motion; }
  static int joint(const char* name) {
    const int j = parsed_->skeleton.find_joint(name);
    EXPECT_GE(j, 0) << name;
    return j;
  }

  static inline ParsedMotion* parsed_ = nullptr;
  static inline std::string* asf_text_ = nullptr;
  static inline std::string* amc_text_ = nullptr;
};

// --------------------------------------------------------------------------------------------------------------
// HDM05: lower-case keywords, `:fully-specified` / `:degrees`, a `# Sampling rate` comment

class AsfAmcHdm05 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asf_text_ = new std::string(testing::read_data_file("amc/hdm05/HDM_bk.asf"));
    amc_text_ = new std::string(testing::read_data_file("amc/hdm05/HDM_bk_walk.amc"));
  }
  static void TearDownTestSuite() {
    delete asf_text_;
    delete amc_text_;
  }
  static inline std::string* asf_text_ = nullptr;
  static inline std::string* amc_text_ = nullptr;
};

// --------------------------------------------------------------------------------------------------------------
// Small hand-made files: dof order, axis folding, translations, units

inline constexpr const char* kTinyAsf = R"(# a chain along +Y, then +X
:version 1.10
:name tiny
:units
  mass 1.0
  length 1.0
  angle rad
:documentation
  anything: here # even keywords-like text
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    id 1
    name a
    direction 0 1 0
    length 2
    axis 0 0 0 XYZ
    dof rz rx tx ty tz
    limits (-inf inf)
           (-3.14 3.14)
           (-1 1) (-1 1)
           (-1 1)
    bodymass 1.0
    cofmass 0.5
  end
  begin
    id 2
    name b
    direction 1 0 0
    length 1
    axis 0 0 1.5707963267948966 XYZ
    dof rx l
  end
  begin
    id 3
    name c
    direction 1 0 0
    length 0.5
    axis 0 0 0 XYZ
  end
:hierarchy
  begin
    root a
    a b
    b c
  end
)";

inline Result<ParsedMotion> read_tiny(const std::string& amc, const std::string& asf = kTinyAsf) {
  ReadOptions options;
  options.unit = LengthUnit::Metre;  // lengths in the text are metres
  return read_asf_amc(asf, "tiny.asf", amc, "tiny.amc", options);
}

// --------------------------------------------------------------------------------------------------------------
// Malformed variants of the real files: one error naming the file, line and column and what was expected.

class AsfAmcMalformed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asf_ = new std::vector<std::string>(split_lines(testing::read_data_file("amc/cmu86/86.asf")));
    // The first 20 frames keep the variants quick; header (3 lines) + 30 lines a frame.
    const auto amc = split_lines(testing::read_data_file("amc/cmu86/86_01.amc"));
    amc_ = new std::vector<std::string>(amc.begin(), amc.begin() + std::min<size_t>(amc.size(), 3 + 30 * 20));
  }
  static void TearDownTestSuite() {
    delete asf_;
    delete amc_;
  }

  // Reads the variant; it must fail with a message that starts with the location.
  static std::string error_of(const std::vector<std::string>& asf, const std::vector<std::string>& amc) {
    return error_of_text(join_lines(asf), join_lines(amc));
  }
  static std::string error_of_text(const std::string& asf, const std::string& amc) {
    auto result = read_asf_amc(asf, "86.asf", amc, "86_01.amc");
    EXPECT_FALSE(result.ok()) << "a malformed file was read";
    return result.ok() ? std::string() : result.error().message;
  }

  static inline std::vector<std::string>* asf_ = nullptr;
  static inline std::vector<std::string>* amc_ = nullptr;
};

}  // namespace mw::acclaim_test
