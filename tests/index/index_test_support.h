// Helpers for the index tests: libraries made from the sample data, and motions made from real takes by
// mirroring, turning and resampling them (what the quality tests search for).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/test_data.h"
#include "db/library.h"
#include "index/pose_index.h"
#include "index/pose_index_store.h"
#include "motion/bvh.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"
#include "workflow/pose_library_view.h"

namespace mw::testing {

inline ParsedMotion read_data_motion(const std::string& relative) {
  auto parsed = read_skeleton_motion(data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  return parsed.ok() ? std::move(*parsed) : ParsedMotion{};
}

// Imports `parsed` as a take named `name` (its BVH text stands in for the original bytes). Returns the take id.
inline int64_t import_parsed(Library& library, const std::string& name, const ParsedMotion& parsed) {
  const std::string bytes = write_bvh(parsed.skeleton, parsed.motion);
  auto imported = library.import_take(TakeMetadata{}, name, bytes, parsed);
  EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
  return imported.ok() ? imported->take_id : 0;
}

// Imports sample files as they are. Returns their take ids in order.
inline std::vector<int64_t> import_data_files(Library& library, const std::vector<std::string>& relatives) {
  std::vector<int64_t> ids;
  for (const std::string& relative : relatives) {
    const auto path = data_path(relative);
    auto bytes = read_file_bytes(path);
    EXPECT_TRUE(bytes.ok());
    const ParsedMotion parsed = read_data_motion(relative);
    auto imported = library.import_take(TakeMetadata{}, path.filename().string(), bytes.ok() ? *bytes : "", parsed);
    EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
    ids.push_back(imported.ok() ? imported->take_id : 0);
  }
  return ids;
}

// Swaps the side markers of a joint name: "CC_Base_L_Hand" <-> "CC_Base_R_Hand", "LeftArm" <-> "RightArm".
inline std::string name_mirrored(std::string name) {
  static const std::pair<std::string, std::string> kMarkers[] = {{"_L_", "_R_"}, {"Left", "Right"}};
  for (const auto& [a, b] : kMarkers) {
    const size_t at_a = name.find(a);
    const size_t at_b = name.find(b);
    if (at_a != std::string::npos) return name.replace(at_a, a.size(), b);
    if (at_b != std::string::npos) return name.replace(at_b, b.size(), a);
  }
  return name;
}

// The motion reflected through the vertical plane X = 0, with left and right joints renamed: a performance of the
// same dance on the other side. A reflection M = diag(-1, 1, 1) turns a rotation q = (x, y, z, w) into
// M q M = (x, -y, -z, w) and an offset (x, y, z) into (-x, y, z).
inline ParsedMotion parsed_mirrored(const ParsedMotion& parsed) {
  ParsedMotion out = parsed;
  for (Joint& joint : out.skeleton.joints) {
    joint.name = name_mirrored(joint.name);
    joint.offset.x() = -joint.offset.x();
    if (joint.end_site) joint.end_site->x() = -joint.end_site->x();
  }
  Motion& motion = out.motion;
  for (int f = 0; f < motion.frame_count; ++f) {
    motion.root_position(f).x() = -motion.root_position(f).x();
    for (int j = 0; j < motion.joint_count; ++j) {
      auto q = motion.local_rotation(f, j);
      q.y() = -q.y();
      q.z() = -q.z();
    }
    for (size_t s = 0; s < motion.translated_joints.size(); ++s) {
      motion.joint_translation(f, static_cast<int>(s)).x() = -motion.joint_translation(f, static_cast<int>(s)).x();
    }
  }
  return out;
}

// The motion turned about +Y by `angle_rad` and moved by `shift_m` on the floor.
inline ParsedMotion parsed_turned(const ParsedMotion& parsed, float angle_rad, const Eigen::Vector3f& shift_m) {
  ParsedMotion out = parsed;
  const Eigen::Quaternionf turn(Eigen::AngleAxisf(angle_rad, Eigen::Vector3f::UnitY()));
  Motion& motion = out.motion;
  for (int f = 0; f < motion.frame_count; ++f) {
    motion.root_position(f) = turn * motion.root_position(f) + shift_m;
    motion.local_rotation(f, 0) = (turn * motion.local_rotation(f, 0)).normalized();
  }
  return out;
}

inline ParsedMotion parsed_resampled(const ParsedMotion& parsed, double frame_rate) {
  ParsedMotion out = parsed;
  auto resampled = resample(parsed.motion, frame_rate);
  EXPECT_TRUE(resampled.ok());
  if (resampled.ok()) out.motion = std::move(*resampled);
  return out;
}

// The library seen by the index: the workflow's view, which the command line uses too.
inline PoseLibraryView library_view(const Library& library) {
  auto view = workflow::pose_library_view(library);
  EXPECT_TRUE(view.ok()) << (view.ok() ? "" : view.error().message);
  return view.ok() ? std::move(*view) : PoseLibraryView{};
}

// Pose indexes over real takes, for the index and its file tests.
// Takes 1..n from sample files, with the frame rates of the files.
inline PoseFeatureMatrix sample_matrix(const std::vector<std::string>& files) {
  PoseFeatureMatrix matrix;
  matrix.feature_count = pose_feature_count({});
  int64_t id = 1;
  for (const std::string& file : files) {
    const ParsedMotion parsed = read_data_motion(file);
    auto features = pose_features_compute(parsed.skeleton, parsed.motion, {});
    EXPECT_TRUE(features.ok());
    EXPECT_TRUE(pose_feature_matrix_append(matrix, id++, file, parsed.motion.frame_rate, *features).ok());
  }
  return matrix;
}

inline const std::vector<std::string> kSampleFiles = {"bvh/cmu05/005_02.bvh", "bvh/cmu05/005_06.bvh",
                                                      "bvh/cmu131/131_03.bvh", "amc/hdm05/HDM_bk_walk.amc"};

inline PoseIndex sample_index(PoseIndexParams params = {}, PoseIndexSource source = {}) {
  auto index = PoseIndex::build(sample_matrix(kSampleFiles), std::move(source), {}, params);
  EXPECT_TRUE(index.ok()) << (index.ok() ? "" : index.error().message);
  return std::move(*index);
}

inline std::span<const float> row_of(const PoseIndex& index, int row) {
  return {index.features().row(row), static_cast<size_t>(index.features().feature_count)};
}

}  // namespace mw::testing
