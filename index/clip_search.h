// Query by example clip: the time spans of the library that best match a short phrase, at whatever speed they were
// danced. Seeds come from the pose index (where do the phrase's key frames occur?); each seed is verified with a
// banded dynamic-time-warping distance over the whole phrase. See docs/pose-index.md.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "index/pose_index.h"
#include "motion/result.h"

namespace mw {

// The defaults were chosen by bench/clip_retrieval_bench.cpp on labelled takes of one action in many styles
// (docs/pose-index.md, "Retrieval across styles").
struct ClipQueryOptions {
  int k = 10;
  // A match may last from 1 / max_speed_ratio to max_speed_ratio times the phrase's duration.
  double max_speed_ratio = 3.0;
  // Slack of the warping band: the path may stray this far (as a share of the phrase) from the nearest speed
  // within the ratio, and a seed's start this far from where the seed puts it.
  double band_fraction = 0.1;
  int anchor_count = 5;            // phrase frames, evenly spread, that are looked up in the pose index
  int seeds_per_anchor = 16;       // distinct moments per anchor
  int seed_takes_per_anchor = 24;  // and the best moment of this many distinct takes per anchor
  double seed_window_s = 0.25;     // their suppression window
  std::optional<int64_t> exclude_take_id;
  int max_dtw_frames = 240;  // a longer phrase is compared at a coarser step (every n-th frame)
  // Matches of one take overlapping a better one by more than this share of the shorter are the same match.
  double max_overlap = 0.5;
  bool one_per_take = false;  // at most one match per take (its best)
  // The phrase's still ends are left out of the comparison: the frames before its body points have covered this
  // share of their whole path, and after they have covered 1 minus it. 0 keeps every frame.
  double still_end_fraction = 0.05;
  // Each body point weighs in the distance by (its spread over the phrase / the mean spread) ^ this exponent, so
  // that the limbs the action moves count most; 0 weighs every point alike.
  double active_limb_exponent = 3.0;
  bool mirrored = false;  // also search for the mirrored phrase (left and right exchanged); the nearer counts
};

struct ClipMatch {
  int64_t take_id = 0;
  int begin_frame = 0;  // [begin_frame, end_frame) in the take
  int end_frame = 0;
  float distance = 0.0f;  // mean per-frame Euclidean distance along the warping path, normalised feature units
  bool mirrored = false;  // found by the mirrored phrase
};

// Dynamic time warping between two sequences of `columns`-wide rows at the same frame rate: steps (1,1) weigh
// 2, (1,0) and (0,1) weigh 1 (so every path weighs a_frames + b_frames, by which the sum is divided), restricted
// to a band of `band_frames` around the diagonal drawn between the two ends. Infinity when the band admits no
// path.
float window_distance_dtw(std::span<const float> a, std::span<const float> b, int columns, int band_frames);

// The k best spans for a phrase of normalised features [frames x features] at `frame_rate`, best first.
Result<std::vector<ClipMatch>> pose_index_query_clip(const PoseIndex& index, std::span<const float> phrase,
                                                     double frame_rate, const ClipQueryOptions& options);

}  // namespace mw
