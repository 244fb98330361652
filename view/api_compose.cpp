// The viewer's compositions: composing two clips of the library (POST /api/compose, kept in memory as a result
// until saved) and replaying stored compositions, both through the workflow library that `motionwave compose`
// and `motionwave export composition` use.
#include <nlohmann/json.hpp>

#include "view/api.h"
#include "workflow/clip_source.h"
#include "workflow/composition.h"

namespace mw::view {
namespace {

// The parts of a composed motion in output time: each source clip, and each transition between two.
nlohmann::ordered_json composition_marks(const workflow::ComposedRecipe& composed) {
  const Composition& composition = composed.composition;
  const double fps = composition.motion.frame_rate;
  nlohmann::ordered_json marks = nlohmann::ordered_json::array();
  int begin = 0;
  for (size_t k = 0; k < composed.clips.size(); ++k) {
    const bool last = k + 1 == composed.clips.size();
    const int end = last ? composition.motion.frame_count : composition.joins[k].layout.transition_begin_frame;
    const std::string letter(1, static_cast<char>('A' + std::min<size_t>(k, 25)));
    marks.push_back({{"kind", k == 0 ? "a" : "b"},
                     {"label", letter + " " + composed.clips[k].name},
                     {"from_s", begin / fps},
                     {"to_s", end / fps}});
    if (last) break;
    const TransitionLayout& layout = composition.joins[k].layout;
    marks.push_back(
        {{"kind", "transition"},
         {"label",
          "transition " + std::to_string(layout.transition_end_frame - layout.transition_begin_frame) + " frames"},
         {"from_s", layout.transition_begin_frame / fps},
         {"to_s", layout.transition_end_frame / fps}});
    begin = layout.transition_end_frame;
  }
  return marks;
}

ComposedMotion composed_motion(workflow::ComposedRecipe composed, const std::string& name) {
  ComposedMotion out;
  out.marks = composition_marks(composed);
  out.name = name;
  for (const JoinReport& join : composed.composition.joins) {
    out.joins.push_back({{"b", join.b_name},
                         {"policy", std::string(policy_name(join.layout.policy))},
                         {"a_frame", join.join.a_frame},
                         {"b_frame", join.join.b_frame},
                         {"transition_frames", join.layout.transition_frames}});
  }
  out.warnings = composed.composition.warnings;
  out.retarget_note = composed.retarget_note;
  out.skeleton = std::move(composed.composition.skeleton);
  out.motion = std::move(composed.composition.motion);
  out.score = std::move(composed.composition.score);
  return out;
}

Result<std::string> text_field(const nlohmann::json& request, const char* name, const std::string& fallback) {
  if (!request.contains(name)) return fallback;
  if (!request[name].is_string()) return Error{std::string(name) + " must be a string"};
  return request[name].get<std::string>();
}

}  // namespace

nlohmann::ordered_json ComposedMotion::info(const std::string& kind, int64_t id) const {
  return {{"kind", kind},
          {"id", id},
          {"name", name},
          {"frames", motion.frame_count},
          {"frame_rate", motion.frame_rate},
          {"duration_s", motion.duration_s()},
          {"has_score", score.has_value()},
          {"marks", marks},
          {"joins", joins},
          {"warnings", warnings},
          {"retargeted", retarget_note}};
}

Result<const ComposedMotion*> LibraryApi::composition_motion(int64_t id) {
  if (auto found = compositions_.find(id); found != compositions_.end()) return &found->second;
  MW_ASSIGN_OR_RETURN(const workflow::StoredRecipe stored, workflow::load_composition_recipe(library_, id));
  for (const RecipeStep& step : stored.recipe.steps) {
    if (!workflow::is_library_ref(step.ref) || !step.score.empty()) {
      return Error{stored.label + " reads a file (" + step.ref + "); the viewer serves only the library"};
    }
  }
  MW_ASSIGN_OR_RETURN(workflow::ComposedRecipe composed, workflow::replay_composition(library_, stored));
  return &compositions_.emplace(id, composed_motion(std::move(composed), stored.label)).first->second;
}

Reply LibraryApi::compose(const std::string& body) {
  const nlohmann::json request = nlohmann::json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return error_reply(400, "compose takes a JSON object: {\"a\": \"clip:3\", \"b\": \"clip:7\", ...}");
  }
  auto a = text_field(request, "a", "");
  auto b = text_field(request, "b", "");
  auto policy = text_field(request, "policy", "front");
  auto join = text_field(request, "join", "best");
  auto save = text_field(request, "save", "");
  for (const auto* field : {&a, &b, &policy, &join, &save}) {
    if (!*field) return error_reply(400, field->error().message);
  }
  for (const std::string& ref : {*a, *b}) {
    if (!workflow::is_library_ref(ref)) {
      return error_reply(400, "'" + ref + "' is not a library reference (clip:ID, take:ID or take:ID:BEGIN-END)");
    }
  }
  JoinSettings settings;
  const auto parsed_policy = parse_policy(*policy);
  if (!parsed_policy) return error_reply(400, "policy must be add, front or back");
  settings.policy = *parsed_policy;
  const auto parsed_join = parse_join_mode(*join);
  if (!parsed_join || *parsed_join == JoinMode::Fixed) return error_reply(400, "join must be best or end");
  settings.join = *parsed_join;
  if (request.contains("frames")) {
    if (!request["frames"].is_number_integer() || request["frames"].get<int>() < 1 ||
        request["frames"].get<int>() > 10000) {
      return error_reply(400, "frames must be a whole number 1-10000");
    }
    settings.transition_frames = request["frames"].get<int>();
  }
  std::lock_guard lock(mutex_);
  const Recipe recipe = workflow::recipe_of_pair(*a, *b, settings);
  auto composed = workflow::compose_recipe(recipe, [this]() -> const Library* { return &library_; });
  if (!composed)
    return error_reply(composed.error().message.rfind("no ", 0) == 0 ? 404 : 400, composed.error().message);
  std::optional<int64_t> saved;
  if (!save->empty()) {
    auto id = workflow::save_composed_recipe(library_, *save, recipe, composed->composition);
    if (!id) return error_reply(400, id.error().message);
    saved = *id;
  }
  const int64_t result_id = ++last_result_id_;
  if (results_.size() >= 16) {
    // The oldest result goes, and what the motion cache made of it.
    const std::string key = "result/" + std::to_string(results_.begin()->first);
    standard_motions_.erase(key);
    replies_.erase_prefix(key + "/");
    results_.erase(results_.begin());
  }
  const ComposedMotion& result =
      results_.emplace(result_id, composed_motion(std::move(*composed), *a + " then " + *b)).first->second;
  nlohmann::ordered_json document = result.info("result", result_id);
  document["saved_composition"] = saved ? nlohmann::ordered_json(*saved) : nlohmann::ordered_json(nullptr);
  if (saved) {
    // A composition saved under an id the server has seen before (one since deleted) is made anew.
    compositions_.erase(*saved);
    const std::string key = "composition/" + std::to_string(*saved);
    standard_motions_.erase(key);
    replies_.erase_prefix(key + "/");
  }
  return json_reply(document);
}

}  // namespace mw::view
