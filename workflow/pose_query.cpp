#include "workflow/pose_query.h"

#include <string>

#include "index/pose_features.h"
#include "motion/motion_file.h"

namespace mw::workflow {
namespace {

// The reason a take of the library is not in the index, or that it does not exist.
// A take the index skipped (it is in the library, the index says why), or one the library does not hold.
Error absent_take_error(const PoseIndex& index, int64_t take_id) {
  for (const PoseSkippedTake& take : index.info().source.skipped_takes) {
    if (take.take_id == take_id) {
      return Error{"take " + std::to_string(take_id) + " (" + take.name + ") is not in the pose index: " + take.reason};
    }
  }
  return Error{"no take " + std::to_string(take_id) + " in the library", ErrorKind::NotFound};
}

}  // namespace

Result<QueryFeatures> load_query_features(const PoseIndex& index, const QuerySubject& subject) {
  QueryFeatures out;
  out.feature_count = index.features().feature_count;
  const size_t columns = static_cast<size_t>(out.feature_count);
  if (subject.take_id) {
    const PoseTakeRows* take = index.features().find_take(*subject.take_id);
    if (!take) return absent_take_error(index, *subject.take_id);
    const float* first = index.features().row(take->first_row);
    out.features.assign(first, first + static_cast<size_t>(take->frame_count) * columns);
    out.frame_count = take->frame_count;
    out.frame_rate = take->frame_rate;
    out.name = "take " + std::to_string(*subject.take_id);
    return out;
  }
  MW_ASSIGN_OR_RETURN(const ParsedMotion parsed, read_skeleton_motion(subject.file));
  auto raw = pose_features_compute(parsed.skeleton, parsed.motion, index.info().features);
  if (!raw) return Error{subject.file.string() + ": cannot compute pose features: " + raw.error().message};
  MW_ASSIGN_OR_RETURN(out.features, index.normalise(*raw));
  out.frame_count = parsed.motion.frame_count;
  out.frame_rate = parsed.motion.frame_rate;
  out.name = subject.file.string();
  return out;
}

Result<std::vector<float>> query_pose_at(const QueryFeatures& subject, int frame) {
  if (frame < 0 || frame >= subject.frame_count) {
    return Error{subject.name + " has frames 0 to " + std::to_string(subject.frame_count - 1) + "; there is no frame " +
                 std::to_string(frame)};
  }
  const size_t columns = static_cast<size_t>(subject.feature_count);
  const auto first = subject.features.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(frame) * columns);
  return std::vector<float>(first, first + static_cast<std::ptrdiff_t>(columns));
}

Result<QueryFeatures> cut_query_phrase(const QueryFeatures& subject, const FrameRange& range, int min_frames) {
  if (range.begin < 0 || range.end > subject.frame_count || range.frame_count() < min_frames) {
    return Error{"frames " + std::to_string(range.begin) + ":" + std::to_string(range.end) + " are not a range of " +
                 std::to_string(min_frames) + " or more frames within " + subject.name +
                 "'s 0:" + std::to_string(subject.frame_count)};
  }
  QueryFeatures out = subject;
  const size_t columns = static_cast<size_t>(subject.feature_count);
  out.features.assign(subject.features.begin() + static_cast<std::ptrdiff_t>(range.begin * columns),
                      subject.features.begin() + static_cast<std::ptrdiff_t>(range.end * columns));
  out.frame_count = range.frame_count();
  return out;
}

}  // namespace mw::workflow
