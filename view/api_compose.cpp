// The viewer's compositions: composing clips of the library (two or more) (POST /api/compose, kept in memory as a
// result until saved) and replaying stored compositions, both through the workflow library that `motionwave compose`
// and `motionwave export composition` use.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <span>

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
    // Parts A to Z, then numbered; their kinds alternate (the page's colours).
    const std::string letter = k < 26 ? std::string(1, static_cast<char>('A' + k)) : std::to_string(k + 1);
    marks.push_back({{"kind", k % 2 == 0 ? "a" : "b"},
                     {"part", k},
                     {"label", letter + " " + composed.clips[k].name},
                     {"from_s", begin / fps},
                     {"to_s", end / fps}});
    if (last) break;
    const TransitionLayout& layout = composition.joins[k].layout;
    marks.push_back(
        {{"kind", "transition"},
         {"join", k},
         {"label",
          "transition " + std::to_string(layout.transition_end_frame - layout.transition_begin_frame) + " frames"},
         {"from_s", layout.transition_begin_frame / fps},
         {"to_s", layout.transition_end_frame / fps}});
    begin = layout.transition_end_frame;
  }
  return marks;
}

// Each join's report with its seam's quality and the seam targets it misses (compose/seam_report.h).
ComposedMotion composed_motion(workflow::ComposedRecipe composed, const std::string& name) {
  ComposedMotion out;
  out.marks = composition_marks(composed);
  out.name = name;
  out.joins = nlohmann::ordered_json::array();
  const std::vector<SeamQuality> seams = workflow::measure_composition_seams(composed);
  for (size_t k = 0; k < composed.composition.joins.size(); ++k) {
    nlohmann::ordered_json join = to_json(composed.composition.joins[k]);
    join["seam"] = to_json(seams[k]);
    out.joins.push_back(std::move(join));
  }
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

namespace {

// The most parts one request may compose.
constexpr size_t kMaxComposeParts = 64;

// The join settings of a request's top level (the defaults of every join), the fields `skipped` left out.
Result<nlohmann::ordered_json> top_level_join(const nlohmann::ordered_json& request,
                                              std::span<const std::string_view> skipped) {
  nlohmann::ordered_json join = nlohmann::ordered_json::object();
  for (const auto& [key, value] : request.items()) {
    if (std::find(skipped.begin(), skipped.end(), key) == skipped.end()) join[key] = value;
  }
  MW_TRY(read_join_settings(join, "", kRecipeVersion));
  return join;
}

// The recipe a request asks for: {"clips": [{"ref": REF, "join": {...}}, ...]} (two or more, each join's fields
// over the top level's), or {"a": REF, "b": REF}; the top level's join fields apply to every join.
Result<Recipe> requested_recipe(const nlohmann::ordered_json& request) {
  static constexpr std::string_view kRequestFields[] = {"a", "b", "clips", "save", "title"};
  MW_ASSIGN_OR_RETURN(const nlohmann::ordered_json defaults, top_level_join(request, kRequestFields));
  std::vector<std::pair<std::string, nlohmann::ordered_json>> parts;  // each ref and its join's fields
  if (request.contains("clips")) {
    if (request.contains("a") || request.contains("b")) return Error{"give either clips or a and b, not both"};
    const nlohmann::ordered_json& clips = request["clips"];
    if (!clips.is_array() || clips.size() < 2 || clips.size() > kMaxComposeParts) {
      return Error{"clips must be an array of 2 to " + std::to_string(kMaxComposeParts) + " parts"};
    }
    for (size_t k = 0; k < clips.size(); ++k) {
      const std::string field = "clips[" + std::to_string(k) + "]";
      const nlohmann::ordered_json& clip = clips[k];
      if (!clip.is_object() || !clip.contains("ref") || !clip["ref"].is_string()) {
        return Error{field + " must be {\"ref\": REF} with an optional \"join\""};
      }
      for (const auto& [key, value] : clip.items()) {
        if (key != "ref" && key != "join") return Error{field + "." + key + ": unknown field"};
      }
      nlohmann::ordered_json join = defaults;
      if (clip.contains("join")) {
        if (!clip["join"].is_object()) return Error{field + ".join: must be an object"};
        for (const auto& [key, value] : clip["join"].items()) join[key] = value;
      }
      parts.emplace_back(clip["ref"].get<std::string>(), std::move(join));
    }
  } else {
    MW_ASSIGN_OR_RETURN(const std::string a, text_field(request, "a", ""));
    MW_ASSIGN_OR_RETURN(const std::string b, text_field(request, "b", ""));
    parts = {{a, defaults}, {b, defaults}};
  }
  Recipe recipe;
  MW_ASSIGN_OR_RETURN(recipe.title, text_field(request, "title", ""));
  for (size_t k = 0; k < parts.size(); ++k) {
    const std::string& ref = parts[k].first;
    if (!workflow::is_library_ref(ref)) {
      return Error{"'" + ref + "' is not a library reference (clip:ID, take:ID or take:ID:BEGIN-END)"};
    }
    const std::string prefix = request.contains("clips") ? "clips[" + std::to_string(k) + "].join" : "";
    MW_ASSIGN_OR_RETURN(JoinSettings settings, read_join_settings(parts[k].second, prefix, kRecipeVersion));
    if (settings.join == JoinMode::Fixed) {
      return Error{(prefix.empty() ? "" : prefix + ".") + "join: must be best or end (fixed is for recipes)"};
    }
    recipe.steps.push_back({ref, "", settings});
  }
  return recipe;
}

// What a result is called: its title, else its parts joined by "then".
std::string result_name(const Recipe& recipe) {
  if (!recipe.title.empty()) return recipe.title;
  std::string name;
  for (const RecipeStep& step : recipe.steps) name += (name.empty() ? "" : " then ") + step.ref;
  return name;
}

}  // namespace

Reply LibraryApi::compose(const std::string& body) {
  const nlohmann::ordered_json request = nlohmann::ordered_json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return error_reply(400,
                       "compose takes a JSON object: {\"clips\": [{\"ref\": \"clip:3\"}, {\"ref\": \"clip:7\"}], ...}");
  }
  auto save = text_field(request, "save", "");
  if (!save) return error_reply(400, save.error().message);
  auto recipe = requested_recipe(request);
  if (!recipe) return error_reply(400, recipe.error().message);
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
  auto composed = workflow::compose_recipe(*recipe, [&source]() -> const Library* { return &source; });
  if (!composed) return error_reply(http_status(composed.error().kind, 400), composed.error().message);
  std::optional<int64_t> saved;
  if (writable) {
    auto id = workflow::save_composed_recipe(*writable, *save, *recipe, composed->composition);
    writable.reset();
    if (!id) return error_reply(http_status(id.error().kind, 400), id.error().message);
    saved = *id;
  }
  const int64_t result_id = ++last_result_id_;
  ComposedMotion result = composed_motion(std::move(*composed), result_name(*recipe));
  nlohmann::ordered_json document = result.info("result", result_id);
  document["saved_composition"] = saved ? nlohmann::ordered_json(*saved) : nlohmann::ordered_json(nullptr);
  keep_result(result_id, std::move(result));
  // A composition saved under an id the server has seen before (one since deleted) is made anew.
  if (saved) drop_composed("composition/" + std::to_string(*saved));
  return json_reply(document);
}

// The join settings' defaults and choices, as the command and recipes have them: what the page's compose panel
// starts from.
Reply compose_defaults() {
  const JoinSettings defaults;
  return json_reply(nlohmann::ordered_json{{"policy", policy_name(defaults.policy)},
                                           {"frames", nullptr},
                                           {"frames_default", "a quarter of a second at the motion's frame rate"},
                                           {"join", join_mode_name(defaults.join)},
                                           {"search_window_s", defaults.search_window_s},
                                           {"root_motion", root_motion_name(defaults.root_motion)},
                                           {"blend", blend_name(defaults.blend)},
                                           {"feet", feet_policy_name(defaults.feet)},
                                           {"choices",
                                            {{"policy", policy_names()},
                                             {"join", {"best", "end"}},
                                             {"root_motion", root_motion_names()},
                                             {"blend", blend_names()},
                                             {"feet", feet_policy_names()}}},
                                           {"max_parts", kMaxComposeParts}});
}

// POST /api/compose, GET /api/compose/defaults.
std::vector<Route> compose_routes() {
  return {{"POST", "/api/compose", "/api/compose",
           [](const RouteContext& c, const httplib::Request& req) { return c.api.compose(req.body); }},
          {"GET", "/api/compose/defaults", "/api/compose/defaults",
           [](const RouteContext&, const httplib::Request&) { return compose_defaults(); }}};
}

}  // namespace mw::view
