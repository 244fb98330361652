// Sessions with known boundaries for evaluating segmentation (issue 13): real single-action clips of different
// content (Bandai Namco Research Motiondataset 1, and CMU and wspr takes) spliced by MotionWave's composer, root
// aligned with short transitions, in an order and with lengths drawn from fixed seeds. Each boundary is the
// midpoint of a transition. The clips are read from the shared data folder and never copied into the project;
// only the labels (data/segment/spliced_sessions.segments.csv) are kept. docs/segmentation.md, "The spliced set".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"
#include "segment/evaluate.h"

namespace mw::sessions {

struct SpliceSettings {
  int sessions = 24;
  uint32_t seed = 13;  // session i draws from std::mt19937(seed + i)
  int min_parts = 4;   // clips per session
  int max_parts = 6;
  double min_part_s = 2.5;   // a clip shorter than this is not used
  double max_part_s = 8.0;   // a longer clip is cut to a stretch of 4 s up to this, at a drawn start
  double tolerance_s = 0.4;  // the band either side of each boundary
  int mixed_every = 4;       // every n-th session (n-1, 2n-1, ...) also takes CMU and wspr clips, retargeted
};

struct SessionPart {
  std::string source;   // the file, relative to the shared data folder
  std::string content;  // "bow", "walk-left", "dance", ...
  int begin_frame = 0;  // the stretch of the source used, in its own frames (half-open)
  int end_frame = 0;
};

struct SplicedSession {
  std::string name;  // "spliced_01"
  Skeleton skeleton;
  Motion motion;
  std::vector<SessionPart> parts;
  BoundaryLabels labels;  // trial = name; one boundary per join, at its transition's midpoint
};

// Builds the sessions from `shared_data` (the folder holding bvh/bandai-dataset1/). Fails when a clip is missing.
Result<std::vector<SplicedSession>> splice_sessions(const std::filesystem::path& shared_data,
                                                    const SpliceSettings& settings = {});

// The labels of every session as one CSV of several trials (segment/evaluate.h), with the bands.
std::string write_session_labels(const std::vector<SplicedSession>& sessions);

// The shared data folder beside a checkout: <source>/../shared/data.
std::filesystem::path shared_data_beside(const std::filesystem::path& source_dir);

}  // namespace mw::sessions
