#include "compose/recipe.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "motion/text_scan.h"

namespace mw {
namespace {

using Json = nlohmann::ordered_json;

Error field_error(std::string_view file_name, const std::string& field, const std::string& what) {
  return Error{std::string(file_name) + ": " + field + ": " + what, ErrorKind::Invalid};
}

// "PREFIX.FIELD: what", or "FIELD: what" without a prefix; Invalid.
Error join_error(std::string_view prefix, std::string_view key, const std::string& what) {
  const std::string at = prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
  return Error{at + ": " + what, ErrorKind::Invalid};
}

// The named value of a string field, through its enum's table (the error lists the accepted names).
template <class E>
Result<E> read_named(const Json& value, std::string_view prefix, std::string_view key,
                     Result<E> (*parse)(std::string_view), const std::vector<std::string>& names) {
  if (!value.is_string()) {
    std::string list;
    for (size_t k = 0; k < names.size(); ++k) list += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
    return join_error(prefix, key, "must be " + list);
  }
  auto parsed = parse(value.get<std::string>());
  if (!parsed) return join_error(prefix, key, parsed.error().message);
  return parsed;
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

Result<JoinSettings> read_join_settings(const nlohmann::ordered_json& node, std::string_view prefix, int version,
                                        std::span<const std::string_view> other_fields) {
  JoinSettings join;
  if (version == 1) {
    // Version 1 recipes (saved before the blends existed) replay as they were made: the paper's linear blend,
    // feet free, the root held.
    join.blend = TransitionBlend::Linear;
    join.feet = FeetPolicy::Free;
    join.root_motion = RootMotion::Hold;
  }
  if (!node.is_object()) return Error{std::string(prefix) + ": must be an object", ErrorKind::Invalid};
  for (const auto& [key, value] : node.items()) {
    if (std::find(other_fields.begin(), other_fields.end(), key) != other_fields.end()) continue;
    if (key == "policy") {
      MW_ASSIGN_OR_RETURN(join.policy, read_named(value, prefix, key, parse_policy, policy_names()));
    } else if (key == "frames") {
      if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > kMaxTransitionFrames) {
        return join_error(prefix, key, "must be a whole number of frames 0-" + std::to_string(kMaxTransitionFrames));
      }
      join.transition_frames = value.get<int>();
    } else if (key == "join") {
      MW_ASSIGN_OR_RETURN(join.join, read_named(value, prefix, key, parse_join_mode, join_mode_names()));
    } else if (key == "search_window_s") {
      if (!value.is_number() || !(value.get<double>() > 0) || value.get<double>() > 60) {
        return join_error(prefix, key, "must be more than 0 and at most 60 seconds");
      }
      join.search_window_s = value.get<double>();
    } else if (key == "root_motion") {
      MW_ASSIGN_OR_RETURN(join.root_motion, read_named(value, prefix, key, parse_root_motion, root_motion_names()));
    } else if (key == "feet") {
      MW_ASSIGN_OR_RETURN(join.feet, read_named(value, prefix, key, parse_feet_policy, feet_policy_names()));
    } else if (key == "blend") {
      MW_ASSIGN_OR_RETURN(join.blend, read_named(value, prefix, key, parse_blend, blend_names()));
    } else if (key == "a_frame" || key == "b_frame") {
      if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > (int64_t(1) << 30)) {
        return join_error(prefix, key, "must be a frame number >= 0");
      }
      (key == "a_frame" ? join.fixed_join.a_frame : join.fixed_join.b_frame) = value.get<int>();
    } else {
      return join_error(prefix, key, "unknown field");
    }
  }
  const std::string whole = prefix.empty() ? std::string("the join") : std::string(prefix);
  const bool has_frames = node.contains("a_frame") && node.contains("b_frame");
  if (join.join == JoinMode::Fixed && !has_frames) {
    return Error{whole + ": a fixed join needs a_frame and b_frame", ErrorKind::Invalid};
  }
  if (join.join != JoinMode::Fixed && (node.contains("a_frame") || node.contains("b_frame"))) {
    return Error{whole + ": a_frame and b_frame belong to a fixed join (\"join\": \"fixed\")", ErrorKind::Invalid};
  }
  if (Status checked = check_join_settings(join); !checked) return with_context(whole + ": ", checked.error());
  return join;
}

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
        auto join = read_join_settings(value, std::string(file_name) + ": " + field + ".join", version);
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
