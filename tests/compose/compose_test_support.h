// Sample motions and rigid transforms for the compose tests.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/test_data.h"
#include "compose/root_alignment.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace mw::testing {

inline ParsedMotion load_sample(const std::string& relative) {
  auto parsed = read_skeleton_motion(data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  return parsed.ok() ? std::move(*parsed) : ParsedMotion{};
}

inline Motion cut_or_die(const Motion& motion, int begin, int end) {
  auto part = extract_frames(motion, begin, end);
  EXPECT_TRUE(part.ok());
  return part.ok() ? std::move(*part) : Motion{};
}

// A copy of `motion` turned and moved as a whole: p' = R_y(yaw) p + t.
inline Motion transformed(const Motion& motion, const RootAlignment& transform) {
  Motion out = motion;
  apply_root_alignment(out, transform);
  return out;
}

// The transform undoing `transform`.
inline RootAlignment inverse(const RootAlignment& transform) {
  const Eigen::Vector3d t(transform.dx_m, transform.dy_m, transform.dz_m);
  const Eigen::Vector3d back = Eigen::AngleAxisd(-transform.yaw_rad, Eigen::Vector3d::UnitY()) * t;
  return {-transform.yaw_rad, -back.x(), -back.z(), -back.y()};
}

inline double angle_difference(double a, double b) { return std::abs(wrap_heading_rad(a - b)); }

}  // namespace mw::testing
