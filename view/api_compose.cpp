// The viewer's compositions: composing two clips of the library (POST /api/compose, kept in memory as a result
// until saved) and replaying stored compositions, both through the workflow library that `motionwave compose`
// and `motionwave export composition` use.
#include <nlohmann/json.hpp>

#include "compose/recipe.h"
#include "view/api.h"
#include "view/impl/route.h"
#include "workflow/clip_source.h"
#include "workflow/composition.h"
#include "workflow/json_records.h"

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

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
  out.joins = nlohmann::ordered_json::array();
  for (const JoinReport& join : composed.composition.joins) out.joins.push_back(to_json(join));
  out.warnings = composed.composition.warnings;
  out.retarget_note = composed.retarget_note;
  out.skeleton = std::move(composed.composition.skeleton);
  out.motion = std::move(composed.composition.motion);
  out.score = std::move(composed.composition.score);
  return out;
}

Result<std::string> text_field(const nlohmann::ordered_json& request, const char* name, const std::string& fallback) {
  if (!request.contains(name)) return fallback;
  if (!request[name].is_string()) return Error{std::string(name) + " must be a string"};
  return request[name].get<std::string>();
}

}  // namespace

size_t ComposedMotion::bytes() const {
  // The motion's tracks, and a rough allowance for the score, marks and names.
  return motion_bytes(motion) + (score ? score->symbols.size() * 128 : 0) + 4096;
}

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

Result<std::shared_ptr<const ComposedMotion>> LibraryApi::composition_motion(int64_t id) {
  // Deleting a composition does not change the library's generation (no motion or clip changes), so the kept
  // replay is served only while its row is still the one it was made from.
  MW_ASSIGN_OR_RETURN(const CompositionRecord record, library_.get_composition(id));
  const std::string key = "composition/" + std::to_string(id);
  if (auto kept = composed_.find(key); kept && kept->source == record.created_at + "\n" + record.recipe_json) {
    return kept;
  }
  MW_ASSIGN_OR_RETURN(const workflow::StoredRecipe stored, workflow::load_composition_recipe(library_, id));
  for (const RecipeStep& step : stored.recipe.steps) {
    if (!workflow::is_library_ref(step.ref) || !step.score.empty()) {
      return Error{stored.label + " reads a file (" + step.ref + "); the viewer serves only the library"};
    }
  }
  MW_ASSIGN_OR_RETURN(workflow::ComposedRecipe composed, workflow::replay_composition(library_, stored));
  ComposedMotion replayed = composed_motion(std::move(composed), stored.label);
  replayed.source = record.created_at + "\n" + record.recipe_json;
  auto motion = std::make_shared<const ComposedMotion>(std::move(replayed));
  drop_composed(key);  // and what the motion cache made of an older one under this id
  composed_.insert(key, motion, motion->bytes());
  return motion;
}

// Everything kept of a composed motion: itself and what the motion cache made of it.
void LibraryApi::drop_composed(const std::string& key) {
  composed_.erase(key);
  standard_motions_.erase(key);
  replies_.erase_prefix(key + "/");
}

void LibraryApi::keep_result(int64_t id, ComposedMotion result) {
  while (result_ids_.size() >= kResultsKept) {
    drop_composed("result/" + std::to_string(result_ids_.front()));
    result_ids_.pop_front();
  }
  auto motion = std::make_shared<const ComposedMotion>(std::move(result));
  composed_.insert("result/" + std::to_string(id), motion, motion->bytes());
  result_ids_.push_back(id);
}

Reply LibraryApi::compose(const std::string& body) {
  const nlohmann::ordered_json request = nlohmann::ordered_json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return error_reply(400, "compose takes a JSON object: {\"a\": \"clip:3\", \"b\": \"clip:7\", ...}");
  }
  auto a = text_field(request, "a", "");
  auto b = text_field(request, "b", "");
  auto save = text_field(request, "save", "");
  for (const auto* field : {&a, &b, &save}) {
    if (!*field) return error_reply(400, field->error().message);
  }
  for (const std::string& ref : {*a, *b}) {
    if (!workflow::is_library_ref(ref)) {
      return error_reply(400, "'" + ref + "' is not a library reference (clip:ID, take:ID or take:ID:BEGIN-END)");
    }
  }
  // The join's settings as a recipe's join holds them, with the same names and defaults (compose/recipe.h).
  static constexpr std::string_view kRequestFields[] = {"a", "b", "save"};
  auto settings = read_join_settings(request, "", kRecipeVersion, kRequestFields);
  if (!settings) return error_reply(400, settings.error().message);
  if (settings->join == JoinMode::Fixed) return error_reply(400, "join: must be best or end (fixed is for recipes)");
  std::lock_guard lock(mutex_);
  // The viewer reads through a read-only connection; a save opens the file for writing for this request alone
  // (composing from it too, so that what is pinned is what was composed) and closes it after.
  std::optional<Library> writable;
  if (!save->empty()) {
    auto opened = open_for_saving();
    if (!opened) return error_reply(http_status(opened.error().kind, 503), opened.error().message);
    writable.emplace(std::move(*opened));
  }
  const Library& source = writable ? *writable : library_;
  const Recipe recipe = workflow::recipe_of_pair(*a, *b, *settings);
  auto composed = workflow::compose_recipe(recipe, [&source]() -> const Library* { return &source; });
  if (!composed) return error_reply(http_status(composed.error().kind, 400), composed.error().message);
  std::optional<int64_t> saved;
  if (writable) {
    auto id = workflow::save_composed_recipe(*writable, *save, recipe, composed->composition);
    writable.reset();
    if (!id) return error_reply(http_status(id.error().kind, 400), id.error().message);
    saved = *id;
  }
  const int64_t result_id = ++last_result_id_;
  ComposedMotion result = composed_motion(std::move(*composed), *a + " then " + *b);
  nlohmann::ordered_json document = result.info("result", result_id);
  document["saved_composition"] = saved ? nlohmann::ordered_json(*saved) : nlohmann::ordered_json(nullptr);
  keep_result(result_id, std::move(result));
  // A composition saved under an id the server has seen before (one since deleted) is made anew.
  if (saved) drop_composed("composition/" + std::to_string(*saved));
  return json_reply(document);
}

// POST /api/compose.
std::vector<Route> compose_routes() {
  return {{"POST", "/api/compose", "/api/compose",
           [](const RouteContext& c, const httplib::Request& req) { return c.api.compose(req.body); }}};
}

}  // namespace mw::view
