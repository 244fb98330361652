#include "workflow/json_records.h"

#include <algorithm>

#include "compose/seam_report.h"

namespace mw {

nlohmann::ordered_json last_fixity_json(const TakeRecord& take, const std::vector<FixityEvent>& events) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t position = 0; position <= take.companion_files.size(); ++position) {
    const auto last = std::find_if(events.rbegin(), events.rend(),
                                   [&](const FixityEvent& e) { return e.position == static_cast<int>(position); });
    const bool never = last == events.rend();
    list.push_back({{"file", position == 0 ? take.source_name : take.companion_files[position - 1]},
                    {"checked_at", never ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(last->checked_at)},
                    {"outcome", never          ? "never verified"
                                : last->passed ? "pass"
                                               : "fail"}});
  }
  return list;
}

// [{"name": "music_title", "value": "Bolero", "local": false}, ...]: in order, repeats kept.
nlohmann::ordered_json fields_json(const std::vector<RecordField>& fields, bool of_dance) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const RecordField& field : fields) {
    list.push_back({{"name", field.name}, {"value", field.value}, {"local", !is_archive_field(of_dance, field.name)}});
  }
  return list;
}

nlohmann::ordered_json to_json(const TakeRecord& take) {
  return {
      {"id", take.id},
      {"name", take.source_name},
      {"dance", take.dance_title.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(take.dance_title)},
      {"dance_id", take.dance_id ? nlohmann::ordered_json(*take.dance_id) : nlohmann::ordered_json(nullptr)},
      {"performers", take.performers},
      {"date", take.date},
      {"place", take.place},
      {"capture_system", take.capture_system},
      {"licence", take.licence},
      {"notes", take.notes},
      {"tags", take.tags},
      {"fields", fields_json(take.fields, false)},
      {"source_path", take.source_path},
      {"frames", take.frame_count},
      {"frame_rate", take.frame_rate},
      {"duration_s", take.duration_s()},
      {"kind", take.kind == TakeKind::Marker ? "marker" : "skeleton"},
      {"joints", take.joint_count},
      {"markers", take.marker_count},
      {"marker_format", take.marker_source_kind.empty() ? nlohmann::ordered_json(nullptr)
                                                        : nlohmann::ordered_json(take.marker_source_kind)},
      {"height_m", take.height_m},
      {"format", take.source_format},
      {"original_bytes", take.original_size},
      {"sha256", take.sha256},
      {"unit_scale", take.unit_scale},
      {"unit_source", take.unit_source},
      {"clips", take.clip_count},
      {"created_at", take.created_at},
  };
}

nlohmann::ordered_json to_json(const DanceRecord& dance) {
  return {
      {"id", dance.id},
      {"title", dance.info.title},
      {"genre", dance.info.genre},
      {"choreographer", dance.info.choreographer},
      {"tradition", dance.info.tradition},
      {"notes", dance.info.notes},
      {"tags", dance.info.tags},
      {"fields", fields_json(dance.info.fields, true)},
      {"takes", dance.take_count},
  };
}

nlohmann::ordered_json to_json(const ClipRecord& clip, double frame_rate) {
  nlohmann::ordered_json parameters = nlohmann::ordered_json::parse(clip.parameters_json, nullptr, false);
  if (parameters.is_discarded()) parameters = clip.parameters_json;
  return {
      {"id", clip.id},
      {"take", clip.take_id},
      {"begin_frame", clip.begin_frame},
      {"end_frame", clip.end_frame},
      {"begin_s", frame_rate > 0 ? clip.begin_frame / frame_rate : 0.0},
      {"end_s", frame_rate > 0 ? clip.end_frame / frame_rate : 0.0},
      {"label", clip.label},
      {"method", clip.method},
      {"parameters", parameters},
      {"notes", clip.notes},
      {"tags", clip.tags},
      {"created_at", clip.created_at},
  };
}

nlohmann::ordered_json to_json(const SearchHit& hit) {
  return {{"kind", hit.kind == SearchHit::Kind::Dance ? "dance" : "take"},
          {"id", hit.id},
          {"title", hit.title},
          {"name", hit.source_name},
          {"snippet", hit.snippet},
          {"rank", hit.rank}};
}

nlohmann::ordered_json to_json(const PoseMatch& match) {
  return {{"take", match.take_id},
          {"clip", match.clip_id ? nlohmann::ordered_json(*match.clip_id) : nlohmann::ordered_json()},
          {"frame", match.frame},
          {"time_s", match.time_s},
          {"distance", match.distance}};
}

namespace {

nlohmann::ordered_json alignment_json(const RootAlignment& alignment) {
  return {{"yaw_rad", alignment.yaw_rad}, {"dx_m", alignment.dx_m}, {"dz_m", alignment.dz_m}, {"dy_m", alignment.dy_m}};
}

}  // namespace

nlohmann::ordered_json to_json(const JoinReport& join) {
  nlohmann::ordered_json alignment = {{"yaw_rad", join.b_alignment.yaw_rad},
                                      {"dx_m", join.b_alignment.dx_m},
                                      {"dz_m", join.b_alignment.dz_m},
                                      {"cost_closed_form", join.window_alignment.cost_closed_form},
                                      {"cost_refined", join.window_alignment.cost_refined},
                                      {"window_distance_m2", join.window_distance_m2},
                                      {"closed_form", alignment_json(join.window_alignment.closed_form)},
                                      {"refined", alignment_json(join.window_alignment.refined)}};
  return {{"clip", join.b_name},
          {"policy", policy_name(join.layout.policy)},
          {"blend", blend_name(join.blend)},
          {"feet",
           {{"policy", feet_policy_name(join.feet_policy)},
            {"kept", join.feet.feet_kept},
            {"root_drop_m", join.feet.root_drop_m}}},
          {"frames", join.layout.transition_frames},
          {"join", {{"a_frame", join.join.a_frame}, {"b_frame", join.join.b_frame}}},
          {"alignment", alignment},
          {"pairs_evaluated", join.pairs_evaluated},
          {"transition",
           {{"begin_frame", join.layout.transition_begin_frame}, {"end_frame", join.layout.transition_end_frame}}}};
}

nlohmann::ordered_json to_json(const SeamQuality& seam) {
  nlohmann::ordered_json out;
  for (const SeamField& field : seam_report_fields(seam)) out[std::string(field.name)] = field.value;
  out["over_targets"] = seam_target_misses(seam);
  return out;
}

}  // namespace mw
