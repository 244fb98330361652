#include "compose/recipe.h"

#include <nlohmann/json.hpp>

#include "motion/text_scan.h"

namespace mw {
namespace {

using Json = nlohmann::ordered_json;

Error field_error(std::string_view file_name, const std::string& field, const std::string& what) {
  return Error{std::string(file_name) + ": " + field + ": " + what};
}

Result<JoinSettings> read_join(const Json& node, std::string_view file_name, const std::string& field, int version) {
  JoinSettings join;
  if (version == 1) {
    // Version 1 recipes (saved before the blends existed) replay as they were made: the paper's linear blend,
    // feet free, the root held.
    join.blend = TransitionBlend::Linear;
    join.feet = FeetPolicy::Free;
    join.root_motion = RootMotion::Hold;
  }
  if (!node.is_object()) return field_error(file_name, field, "must be an object");
  for (const auto& [key, value] : node.items()) {
    const std::string at = field + "." + key;
    if (key == "policy") {
      if (!value.is_string()) return field_error(file_name, at, "must be add, front or back");
      const auto policy = parse_policy(value.get<std::string>());
      if (!policy) return field_error(file_name, at, "unknown policy '" + value.get<std::string>() + "'");
      join.policy = *policy;
    } else if (key == "frames") {
      if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > kMaxCompositionFrames) {
        return field_error(file_name, at,
                           "must be a whole number of frames from 0 to " + std::to_string(kMaxCompositionFrames));
      }
      join.transition_frames = value.get<int>();
    } else if (key == "join") {
      if (!value.is_string()) return field_error(file_name, at, "must be best, end or fixed");
      const auto mode = parse_join_mode(value.get<std::string>());
      if (!mode) return field_error(file_name, at, "unknown join '" + value.get<std::string>() + "'");
      join.join = *mode;
    } else if (key == "search_window_s") {
      if (!value.is_number() || !(value.get<double>() > 0)) return field_error(file_name, at, "must be > 0");
      join.search_window_s = value.get<double>();
    } else if (key == "root_motion") {
      if (!value.is_string()) return field_error(file_name, at, "must be hold, carry or auto");
      const auto root_motion = parse_root_motion(value.get<std::string>());
      if (!root_motion) return field_error(file_name, at, "unknown root motion '" + value.get<std::string>() + "'");
      join.root_motion = *root_motion;
    } else if (key == "feet") {
      if (!value.is_string()) return field_error(file_name, at, "must be keep or free");
      const auto feet = parse_feet_policy(value.get<std::string>());
      if (!feet) return field_error(file_name, at, "unknown feet policy '" + value.get<std::string>() + "'");
      join.feet = *feet;
    } else if (key == "blend") {
      if (!value.is_string()) return field_error(file_name, at, "must be linear, hermite or inertial");
      const auto blend = parse_blend(value.get<std::string>());
      if (!blend) return field_error(file_name, at, "unknown blend '" + value.get<std::string>() + "'");
      join.blend = *blend;
    } else if (key == "a_frame" || key == "b_frame") {
      if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > (int64_t(1) << 30)) {
        return field_error(file_name, at, "must be a frame number >= 0");
      }
      (key == "a_frame" ? join.fixed_join.a_frame : join.fixed_join.b_frame) = value.get<int>();
    } else {
      return field_error(file_name, at, "unknown field");
    }
  }
  const bool has_frames = node.contains("a_frame") && node.contains("b_frame");
  if (join.join == JoinMode::Fixed && !has_frames) {
    return field_error(file_name, field, "a fixed join needs a_frame and b_frame");
  }
  if (join.join != JoinMode::Fixed && (node.contains("a_frame") || node.contains("b_frame"))) {
    return field_error(file_name, field, "a_frame and b_frame belong to a fixed join (\"join\": \"fixed\")");
  }
  return join;
}

Json write_join(const JoinSettings& join) {
  Json node;
  node["policy"] = policy_name(join.policy);
  if (join.transition_frames >= 0) node["frames"] = join.transition_frames;
  node["join"] = join_mode_name(join.join);
  if (join.join == JoinMode::Best) node["search_window_s"] = join.search_window_s;
  node["root_motion"] = root_motion_name(join.root_motion);
  node["blend"] = blend_name(join.blend);
  node["feet"] = feet_policy_name(join.feet);
  if (join.join == JoinMode::Fixed) {
    node["a_frame"] = join.fixed_join.a_frame;
    node["b_frame"] = join.fixed_join.b_frame;
  }
  return node;
}

}  // namespace

Result<Recipe> read_recipe(std::string_view text, std::string_view file_name) {
  if (Status shallow = check_json_depth(text, file_name); !shallow) return shallow.error();
  Json document;
  try {
    document = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e309
    return Error{std::string(file_name) + ": not JSON: " + e.what()};
  }
  if (!document.is_object()) return Error{std::string(file_name) + ": a recipe is a JSON object"};
  if (!document.contains("format") || !document["format"].is_string() ||
      document["format"].get<std::string>() != kRecipeFormat) {
    return field_error(file_name, "format", "must be \"" + std::string(kRecipeFormat) + "\"");
  }
  if (!document.contains("version") || !document["version"].is_number_integer() ||
      document["version"].get<int64_t>() < 1 || document["version"].get<int64_t>() > kRecipeVersion) {
    return field_error(file_name, "version", "must be 1 to " + std::to_string(kRecipeVersion));
  }
  const int version = document["version"].get<int>();
  Recipe recipe;
  if (document.contains("title")) {
    if (!document["title"].is_string()) return field_error(file_name, "title", "must be text");
    recipe.title = document["title"].get<std::string>();
  }
  for (const auto& [key, value] : document.items()) {
    if (key != "format" && key != "version" && key != "title" && key != "clips") {
      return field_error(file_name, key, "unknown field");
    }
  }
  if (!document.contains("clips") || !document["clips"].is_array() || document["clips"].empty()) {
    return field_error(file_name, "clips", "must be a non-empty array");
  }
  const Json& clips = document["clips"];
  for (size_t k = 0; k < clips.size(); ++k) {
    const std::string field = "clips[" + std::to_string(k) + "]";
    const Json& node = clips[k];
    if (!node.is_object()) return field_error(file_name, field, "must be an object");
    RecipeStep step;
    for (const auto& [key, value] : node.items()) {
      if (key == "ref") {
        if (!value.is_string() || value.get<std::string>().empty()) {
          return field_error(file_name, field + ".ref", "must be clip:ID, take:ID, take:ID:BEGIN-END or a path");
        }
        step.ref = value.get<std::string>();
      } else if (key == "score") {
        if (!value.is_string()) return field_error(file_name, field + ".score", "must be a file path");
        step.score = value.get<std::string>();
      } else if (key == "join") {
        if (k == 0) return field_error(file_name, field + ".join", "the first clip joins nothing");
        auto join = read_join(value, file_name, field + ".join", version);
        if (!join) return join.error();
        step.join = std::move(*join);
      } else {
        return field_error(file_name, field + "." + key, "unknown field");
      }
    }
    if (step.ref.empty()) return field_error(file_name, field + ".ref", "is missing");
    recipe.steps.push_back(std::move(step));
  }
  return recipe;
}

std::string write_recipe(const Recipe& recipe) {
  Json document;
  document["format"] = kRecipeFormat;
  document["version"] = kRecipeVersion;
  if (!recipe.title.empty()) document["title"] = recipe.title;
  Json clips = Json::array();
  for (size_t k = 0; k < recipe.steps.size(); ++k) {
    Json node;
    node["ref"] = recipe.steps[k].ref;
    if (!recipe.steps[k].score.empty()) node["score"] = recipe.steps[k].score;
    if (k > 0) node["join"] = write_join(recipe.steps[k].join);
    clips.push_back(std::move(node));
  }
  document["clips"] = std::move(clips);
  return document.dump(2) + "\n";
}

Recipe pin_recipe(const Recipe& recipe, const Composition& composition) {
  Recipe pinned = recipe;
  for (size_t k = 1; k < pinned.steps.size() && k - 1 < composition.joins.size(); ++k) {
    const JoinReport& report = composition.joins[k - 1];
    JoinSettings& join = pinned.steps[k].join;
    join.join = JoinMode::Fixed;
    join.fixed_join = report.join;
    join.transition_frames = report.layout.transition_frames;
  }
  return pinned;
}

}  // namespace mw
