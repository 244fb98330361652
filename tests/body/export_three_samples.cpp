// Test helper for the three.js check (tools/node/gltf_three_check.mjs): retargets real takes of several rigs,
// exports each onto every shipped body, and writes beside each GLB a JSON of what our side computes at sampled
// frames: the world position of every standard joint (forward kinematics of the retargeted motion) and the
// source's heading (its hip line turned a quarter about +Y, from the source rig's own forward kinematics).
// Usage: export_three_samples OUT_DIR
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "body/body_model.h"
#include "body/glb_export.h"
#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "db/shipped_bodies.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3f;

namespace {

constexpr int kFrames = 240;  // frames kept of each take
constexpr int kSamples = 12;  // sampled frames per take

std::vector<fs::path> takes() {
  const fs::path data = MW_DATA_DIR;
  std::vector<fs::path> out = {data / "bvh/cmu131/131_03.bvh", data / "amc/cmu86/86_01.amc",
                               data / "bvh/cmu05/005_02.bvh", data / "bvh/wspr/walk.bvh"};
  const fs::path shared = data.parent_path().parent_path() / "shared/data/bvh";
  for (const char* relative : {"bandai-dataset1/dataset-1_walk_normal_001.bvh", "dialects/test_freebvh.bvh"}) {
    if (fs::exists(shared / relative)) out.push_back(shared / relative);
  }
  return out;
}

// The horizontal facing of a hip line (left minus right), as [x, z].
nlohmann::json heading(const Vec3& left, const Vec3& right) {
  Vec3 forward = (left - right).cross(Vec3::UnitY());
  forward.y() = 0.0f;
  forward.normalize();
  return {forward.x(), forward.z()};
}

nlohmann::json reference(const mw::ParsedMotion& source, const mw::Motion& cut, const mw::Motion& standard) {
  const mw::JointRoleMap roles = mw::map_joint_roles(source.skeleton);
  const auto source_positions = mw::global_positions(source.skeleton, cut);
  const auto positions = mw::global_positions(mw::standard_skeleton(), standard);
  const int sj = source.skeleton.joint_count();
  auto source_point = [&](int f, mw::JointRole role) {
    return Vec3(&source_positions[3 * (size_t(f) * sj + roles[role])]);
  };
  nlohmann::json samples = nlohmann::json::array();
  for (int s = 0; s < kSamples; ++s) {
    const int f = s * (standard.frame_count - 1) / (kSamples - 1);
    nlohmann::json joints = nlohmann::json::object();
    for (int j = 0; j < mw::kStandardJointCount; ++j) {
      const float* p = &positions[3 * (size_t(f) * mw::kStandardJointCount + j)];
      joints[std::string(mw::standard_joint_names()[j])] = {p[0], p[1], p[2]};
    }
    samples.push_back({{"frame", f},
                       {"time", f / standard.frame_rate},
                       {"joints", joints},
                       {"source_heading",
                        heading(source_point(f, mw::JointRole::LeftHip), source_point(f, mw::JointRole::RightHip))}});
  }
  return {{"fps", standard.frame_rate}, {"frames", standard.frame_count}, {"samples", samples}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: export_three_samples OUT_DIR\n";
    return 2;
  }
  const fs::path out_dir = argv[1];
  fs::create_directories(out_dir);
  const auto shipped = mw::read_shipped_bodies(fs::path(MW_DATA_DIR) / "bodies");
  if (!shipped.ok() || shipped->empty()) {
    std::cerr << (shipped.ok() ? "no shipped bodies in data/bodies" : shipped.error().message) << "\n";
    return 1;
  }
  const std::vector<mw::ShippedBody>& bodies = *shipped;
  for (const fs::path& take : takes()) {
    auto parsed = mw::read_skeleton_motion(take);
    if (!parsed.ok()) {
      std::cerr << parsed.error().message << "\n";
      return 1;
    }
    auto cut = mw::extract_frames(parsed->motion, 0, std::min(parsed->motion.frame_count, kFrames));
    if (!cut.ok()) {
      std::cerr << cut.error().message << "\n";
      return 1;
    }
    auto retargeted = mw::retarget_to_standard(parsed->skeleton, *cut, {}, take.filename().string());
    if (!retargeted.ok()) {
      std::cerr << retargeted.error().message << "\n";
      return 1;
    }
    nlohmann::json expected = reference(*parsed, *cut, retargeted->motion);
    for (const mw::ShippedBody& body : bodies) {
      auto bytes = mw::read_file_bytes(fs::path(MW_DATA_DIR) / "bodies" / body.file);
      if (!bytes.ok()) {
        std::cerr << bytes.error().message << "\n";
        return 1;
      }
      auto glb = mw::export_glb(*bytes, body.file, retargeted->motion);
      if (!glb.ok()) {
        std::cerr << glb.error().message << "\n";
        return 1;
      }
      const std::string stem = take.stem().string() + "." + body.name;
      std::ofstream(out_dir / (stem + ".glb"), std::ios::binary) << *glb;
      expected["glb"] = stem + ".glb";
      expected["body"] = body.name;
      expected["take"] = take.filename().string();
      std::ofstream(out_dir / (stem + ".json")) << expected.dump() << "\n";
    }
    std::cout << take.filename().string() << ": " << retargeted->report.summary() << "\n";
  }
  return 0;
}
