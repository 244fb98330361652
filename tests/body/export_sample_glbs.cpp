// Test helper: retargets real takes of every rig and exports each onto all four shipped bodies, for the
// glTF-Validator test (tests/body/validate_glbs.sh). Usage: export_sample_glbs OUT_DIR
// Takes: every BVH and AMC in data/, and one or more of each rig in ../shared/data/bvh/ when present. Each take is
// cut to its first 600 frames: the validator checks structure, which does not depend on length.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "body/body_model.h"
#include "body/glb_export.h"
#include "body/retarget.h"
#include "db/shipped_bodies.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> takes() {
  const fs::path data = MW_DATA_DIR;
  std::vector<fs::path> out;
  for (const auto& entry : fs::recursive_directory_iterator(data)) {
    const auto ext = entry.path().extension();
    if (ext == ".bvh" || ext == ".amc") out.push_back(entry.path());
  }
  const fs::path shared = data.parent_path().parent_path() / "shared/data/bvh";
  for (const char* relative :
       {"bandai-dataset1/dataset-1_walk_normal_001.bvh", "bandai-dataset1/dataset-1_dance-short_normal_001.bvh",
        "dialects/test_freebvh.bvh", "dialects/test_mocapbank.bvh", "dialects/AV_8Walk_Meredith_HVHA_Rep1.bvh",
        "wspr/louise.bvh", "wspr/milad.bvh", "cmu131/131_01.bvh", "cmu05-dance/005_01.bvh"}) {
    if (fs::exists(shared / relative)) out.push_back(shared / relative);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: export_sample_glbs OUT_DIR\n";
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
  int failures = 0;
  for (const fs::path& take : takes()) {
    auto parsed = mw::read_skeleton_motion(take);
    if (!parsed.ok()) {
      std::cerr << parsed.error().message << "\n";
      ++failures;
      continue;
    }
    auto cut = mw::extract_frames(parsed->motion, 0, std::min(parsed->motion.frame_count, 600));
    auto retargeted = mw::retarget_to_standard(parsed->skeleton, *cut, {}, take.filename().string());
    if (!retargeted.ok()) {
      std::cerr << retargeted.error().message << "\n";
      ++failures;
      continue;
    }
    std::cout << take.filename().string() << ": " << retargeted->report.summary() << "\n";
    for (const mw::ShippedBody& body : bodies) {
      auto bytes = mw::read_file_bytes(fs::path(MW_DATA_DIR) / "bodies" / body.file);
      if (!bytes.ok()) {
        std::cerr << bytes.error().message << "\n";
        return 1;
      }
      auto glb = mw::export_glb(*bytes, body.file, retargeted->motion);
      if (!glb.ok()) {
        std::cerr << glb.error().message << "\n";
        ++failures;
        continue;
      }
      std::ofstream(out_dir / (take.stem().string() + "." + body.name + ".glb"), std::ios::binary) << *glb;
    }
  }
  return failures == 0 ? 0 : 1;
}
