// The pairs of the seam table (issue 15), one list for tests/compose/seam_targets_test.cpp and
// bench/compose_bench.cpp: five pairs from data/, and Bandai Namco pairs read from ../shared/data (never copied into
// the project; absent there, they are left out and the tests that need them skip).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compose/composition.h"
#include "motion/motion_file.h"
#include "motion/motion_ops.h"

namespace mw::seam_pairs {

enum class PairSet : unsigned char { Data, Bandai };

struct ClipSpec {
  const char* path;  // under data/ (Data) or ../shared/data/bvh/bandai-dataset1/dataset-1_ (Bandai, + ".bvh")
  int begin = 0;     // frames [begin, end); end -1: to the end
  int end = -1;
};

struct PairSpec {
  PairSet set;
  ClipSpec a, b;
};

// Data: dances, a salsa session, a hop and a walk joined with their own continuations. Bandai: every content of the
// shared part of the dataset once or more, in sequences a choreographer would make (walks into turns and runs,
// gestures into gestures).
inline const std::vector<PairSpec>& pair_specs() {
  static const std::vector<PairSpec> specs = {
      {PairSet::Data, {"bvh/cmu05/005_02.bvh"}, {"bvh/cmu05/005_06.bvh"}},
      {PairSet::Data, {"bvh/cmu05/005_06.bvh"}, {"bvh/cmu05/005_11.bvh"}},
      {PairSet::Data, {"amc/cmu86/86_01.amc", 0, 1500}, {"amc/cmu86/86_01.amc", 3000, 4579}},
      {PairSet::Data, {"bvh/cmu131/131_03.bvh", 0, 550}, {"bvh/cmu131/131_03.bvh", 550, 1102}},
      {PairSet::Data, {"bvh/wspr/walk.bvh", 0, 172}, {"bvh/wspr/walk.bvh", 172, 344}},
      {PairSet::Bandai, {"walk_normal_001"}, {"walk_normal_002"}},
      {PairSet::Bandai, {"walk_normal_002"}, {"walk-left_normal_001"}},
      {PairSet::Bandai, {"walk-right_normal_001"}, {"run_normal_001"}},
      {PairSet::Bandai, {"walk_normal_001"}, {"walk-right_normal_001"}},
      {PairSet::Bandai, {"walk-left_normal_001"}, {"walk_normal_001"}},
      {PairSet::Bandai, {"walk-right_normal_001"}, {"walk-back_normal_001"}},
      {PairSet::Bandai, {"dash_normal_001"}, {"walk_normal_001"}},
      {PairSet::Bandai, {"bow_normal_001"}, {"bye_normal_001"}},
      {PairSet::Bandai, {"byebye_normal_001"}, {"call_normal_001"}},
      {PairSet::Bandai, {"call_normal_002"}, {"guide_normal_001"}},
      {PairSet::Bandai, {"guide_normal_001"}, {"respond_normal_001"}},
      {PairSet::Bandai, {"respond_normal_001"}, {"punch_normal_001"}},
      {PairSet::Bandai, {"punch_normal_002"}, {"kick_normal_001"}},
      {PairSet::Bandai, {"kick_normal_001"}, {"slash_normal_001"}},
      {PairSet::Bandai, {"slash_normal_002"}, {"dance-short_normal_001"}},
      {PairSet::Bandai, {"bow_happy_001"}, {"bow_tired_001"}},
  };
  return specs;
}

inline std::filesystem::path bandai_folder(const std::filesystem::path& data_dir) {
  return data_dir.parent_path().parent_path() / "shared/data/bvh/bandai-dataset1";
}

struct Pair {
  PairSet set;
  SourceClip a, b;
};

// The clip of a spec, named "<file>[begin,end)" or "bandai/<name>"; nullopt when a Bandai file is absent.
inline Result<std::optional<SourceClip>> load_clip(const std::filesystem::path& data_dir, PairSet set,
                                                   const ClipSpec& spec) {
  const std::filesystem::path path = set == PairSet::Data
                                         ? data_dir / spec.path
                                         : bandai_folder(data_dir) / ("dataset-1_" + std::string(spec.path) + ".bvh");
  if (set == PairSet::Bandai && !std::filesystem::exists(path)) return std::optional<SourceClip>();
  MW_ASSIGN_OR_RETURN(ParsedMotion parsed, read_skeleton_motion(path));
  std::string name = set == PairSet::Data ? std::string(spec.path) : "bandai/" + std::string(spec.path);
  if (spec.begin != 0 || spec.end >= 0) {
    const int end = spec.end >= 0 ? spec.end : parsed.motion.frame_count;
    MW_ASSIGN_OR_RETURN(parsed.motion, extract_frames(parsed.motion, spec.begin, end));
    name += "[" + std::to_string(spec.begin) + "," + std::to_string(end) + ")";
  }
  return std::optional<SourceClip>(SourceClip{name, parsed.skeleton, parsed.motion, std::nullopt});
}

// Every pair whose files are there, in the order of pair_specs(). `data_dir` is the project's data/ folder.
inline Result<std::vector<Pair>> load_pairs(const std::filesystem::path& data_dir) {
  std::vector<Pair> pairs;
  for (const PairSpec& spec : pair_specs()) {
    MW_ASSIGN_OR_RETURN(std::optional<SourceClip> a, load_clip(data_dir, spec.set, spec.a));
    MW_ASSIGN_OR_RETURN(std::optional<SourceClip> b, load_clip(data_dir, spec.set, spec.b));
    if (a && b) pairs.push_back({spec.set, std::move(*a), std::move(*b)});
  }
  return pairs;
}

}  // namespace mw::seam_pairs
