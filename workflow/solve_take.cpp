#include "workflow/solve_take.h"

#include <nlohmann/json.hpp>

#include "markers/marker_set.h"

namespace mw::workflow {
namespace {

nlohmann::ordered_json parameters(const MarkerSet& set, const MarkerSolveOptions& options, int threads) {
  return {{"marker_set", set.name},
          {"marker_set_definition", nlohmann::json::parse(marker_set_json(set))},
          {"calibration_frames", options.calibration_frames},
          {"max_iterations", options.max_iterations},
          {"robust_scale_m", options.robust_scale_m},
          {"smoothness", options.smoothness},
          {"joint_limit_weight", options.joint_limit_weight},
          {"filter_hz", options.filter_hz},
          {"threads", threads}};
}

}  // namespace

std::string solve_report_json(const MarkerSolveReport& report, bool per_frame) {
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  for (const MarkerResidualStats& marker : report.markers) {
    markers.push_back(
        {{"marker", marker.marker}, {"frames", marker.frames}, {"rms_mm", marker.rms_mm}, {"max_mm", marker.max_mm}});
  }
  nlohmann::ordered_json bones = nlohmann::ordered_json::array();
  for (const BoneLength& bone : report.bone_lengths)
    bones.push_back({{"joint", bone.joint}, {"length_m", bone.length_m}});
  nlohmann::ordered_json out = {{"marker_set", report.marker_set},
                                {"rms_mm", report.rms_mm},
                                {"markers", markers},
                                {"unconverged_frames", report.unconverged_frames},
                                {"calibration_frames", report.calibration_frames},
                                {"bone_lengths", bones},
                                {"threads", report.threads},
                                {"seconds", report.seconds}};
  if (per_frame) {
    nlohmann::ordered_json worst = nlohmann::ordered_json::array();
    for (size_t frame = 0; frame < report.worst_marker.size(); ++frame) {
      const int marker = report.worst_marker[frame];
      worst.push_back({{"frame", frame},
                       {"marker", marker >= 0 ? report.markers[marker].marker : ""},
                       {"mm", report.worst_mm[frame]}});
    }
    out["worst_per_frame"] = worst;
  }
  return out.dump();
}

Result<SolveTakeResult> solve_marker_take(Library& library, int64_t take_id, const SolveTakeOptions& options,
                                          const SolveProgress& progress) {
  MW_ASSIGN_OR_RETURN(const StoredMarkers stored, library.load_markers(take_id));
  const MarkerCapture& capture = stored.capture;
  Result<MarkerSet> set =
      options.marker_set.empty() ? detect_marker_set(capture.marker_names) : load_marker_set(options.marker_set);
  if (!set) return with_context("take " + std::to_string(take_id) + ": ", set.error());
  const MarkerSetMatch match = match_marker_set(*set, capture.marker_names);
  auto solved = solve_markers(capture, match, options.solve, progress);
  if (!solved) return with_context("take " + std::to_string(take_id) + ": ", solved.error());
  SolveTakeResult result;
  result.marker_take_id = take_id;
  result.marker_set = set->name;
  result.marker_count = capture.marker_count();
  result.matched = match.matched;
  result.frame_rate = capture.frame_rate;
  result.frame_count = capture.frame_count;
  result.parameters_json = parameters(*set, options.solve, solved->report.threads).dump();
  result.report_json = solve_report_json(solved->report, false);
  ParsedMotion derived;
  derived.skeleton = std::move(solved->skeleton);
  derived.motion = std::move(solved->motion);
  derived.unit_source = "solved from markers (" + set->name + ")";
  MW_ASSIGN_OR_RETURN(const ImportResult stored_take,
                      library.add_derived_take(take_id, derived, result.parameters_json, result.report_json));
  result.solved_take_id = stored_take.take_id;
  result.already_there = stored_take.outcome == ImportOutcome::Skipped;
  result.report = std::move(solved->report);
  return result;
}

}  // namespace mw::workflow
