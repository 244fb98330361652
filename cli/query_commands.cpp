// `motionwave query pose` and `motionwave query clip`: moments and phrases like a given one, across the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/progress.h"
#include "index/clip_search.h"
#include "index/pose_index_store.h"
#include "motion/motion_file.h"
#include "workflow/json_records.h"
#include "workflow/pose_library_view.h"

namespace mw::cli {

namespace {

struct LabanQueryOptions {
  std::string take;
  std::filesystem::path file;
  int frame = -1;
  std::string range;
  int k = 10;
  std::string exclude_take;
  double window_s = 0.5;
  std::string group = "none";
  double max_speed_ratio = ClipQueryOptions{}.max_speed_ratio;
  bool no_rebuild = false;
  bool exact = false;
};

// What a query runs against: the library, open, and its current pose index.
struct Searchable {
  Library library;
  PoseIndex index;
};

std::optional<Searchable> open_searchable(const Context& context, const LabanQueryOptions& options) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return std::nullopt;
  auto view = workflow::pose_library_view(*library);
  if (!view) {
    context.error(view.error().message);
    return std::nullopt;
  }
  PoseIndexOpenOptions open;
  open.rebuild = !options.no_rebuild;
  open.notice = [&context](const std::string& message) { context.error(message); };
  Progress progress("Indexing", view->takes.size());
  open.build.progress = [&progress](size_t done, size_t, const std::string& name) { progress.update(done, name); };
  auto index = pose_index_open(*view, open);
  progress.finish();
  if (!index) {
    context.error(index.error().message);
    return std::nullopt;
  }
  return Searchable{std::move(*library), std::move(*index)};
}

// The reason a take of the library is not in the index, or a message that it does not exist.
std::string absent_take_message(const PoseIndex& index, int64_t take_id) {
  for (const PoseSkippedTake& take : index.info().source.skipped_takes) {
    if (take.take_id == take_id) {
      return "take " + std::to_string(take_id) + " (" + take.name + ") is not in the pose index: " + take.reason;
    }
  }
  return "no take " + std::to_string(take_id) + " in the library";
}

struct Phrase {
  std::vector<float> features;  // normalised, [frames x features]
  double frame_rate = 0.0;
  int frame_count = 0;
};

// The normalised features of a motion file, whole or frames [begin, end) of it. They are computed over the whole
// file and then cut, so that the velocities at the range's ends are those the indexed take would have.
Result<Phrase> file_features(const PoseIndex& index, const std::filesystem::path& path, const std::string& range) {
  auto parsed = read_motion_file(path);
  if (!parsed) return parsed.error();
  const Motion& motion = parsed->motion;
  auto raw = pose_features_compute(parsed->skeleton, motion, index.info().features);
  if (!raw) return Error{path.string() + ": cannot compute pose features: " + raw.error().message};
  auto normalised = index.normalise(*raw);
  if (!normalised) return normalised.error();
  Phrase phrase{std::move(*normalised), motion.frame_rate, motion.frame_count};
  if (range.empty()) return phrase;
  const auto frames = parse_frame_range(range, motion.frame_count);
  if (!frames || frames->first < 0 || frames->second > motion.frame_count || frames->second - frames->first < 1) {
    return Error{"--range '" + range + "' is not BEGIN:END in frames within 0:" + std::to_string(motion.frame_count)};
  }
  const size_t columns = static_cast<size_t>(index.features().feature_count);
  phrase.features = std::vector<float>(phrase.features.begin() + frames->first * columns,
                                       phrase.features.begin() + frames->second * columns);
  phrase.frame_count = frames->second - frames->first;
  return phrase;
}

std::optional<int64_t> parse_optional_id(const Context& context, const std::string& text, const std::string& option) {
  if (text.empty()) return std::nullopt;
  auto id = parse_id(text);
  if (!id) context.error(option + ": '" + text + "' is not a take id (a positive whole number)");
  return id;
}

int check_source(const Context& context, const LabanQueryOptions& options, const std::string& command) {
  if (options.take.empty() == options.file.empty()) {
    context.error(command + ": give either --take ID or --file PATH");
    return kExitUsage;
  }
  if (!options.take.empty() && !parse_id(options.take)) {
    context.error(command + ": --take '" + options.take + "' is not a take id (a positive whole number)");
    return kExitUsage;
  }
  if (!options.exclude_take.empty() && !parse_id(options.exclude_take)) {
    context.error(command + ": --exclude-take '" + options.exclude_take + "' is not a take id");
    return kExitUsage;
  }
  if (options.k < 1) {
    context.error(command + ": -k must be at least 1");
    return kExitUsage;
  }
  return kExitOk;
}

int run_query_pose(const Context& context, const LabanQueryOptions& options) {
  if (const int status = check_source(context, options, "query pose"); status != kExitOk) return status;
  if (options.frame < 0) {
    context.error("query pose: --frame N is required (a frame number, from 0)");
    return kExitUsage;
  }
  if (!(options.window_s >= 0.0)) {
    context.error("query pose: --window must be a number of seconds >= 0");
    return kExitUsage;
  }
  PoseQueryOptions query;
  query.k = options.k;
  query.suppression_window_s = options.window_s;
  query.exclude_take_id = parse_optional_id(context, options.exclude_take, "--exclude-take");
  query.grouping = options.group == "take"   ? PoseGrouping::Take
                   : options.group == "clip" ? PoseGrouping::Clip
                                             : PoseGrouping::None;
  query.exact = options.exact;
  auto searchable = open_searchable(context, options);
  if (!searchable) return kExitFailure;
  const PoseIndex& index = searchable->index;
  std::vector<float> pose;
  if (!options.take.empty()) {
    const int64_t take_id = *parse_id(options.take);
    const PoseTakeRows* take = index.features().find_take(take_id);
    if (!take) {
      context.error("query pose: " + absent_take_message(index, take_id));
      return kExitFailure;
    }
    if (options.frame >= take->frame_count) {
      context.error("query pose: take " + options.take + " has frames 0 to " + std::to_string(take->frame_count - 1) +
                    "; there is no frame " + std::to_string(options.frame));
      return kExitFailure;
    }
    const float* row = index.features().row(take->first_row + options.frame);
    pose.assign(row, row + index.features().feature_count);
  } else {
    auto phrase = file_features(index, options.file, "");
    if (!phrase) {
      context.error("query pose: " + phrase.error().message);
      return kExitFailure;
    }
    if (options.frame >= phrase->frame_count) {
      context.error("query pose: " + options.file.string() + " has frames 0 to " +
                    std::to_string(phrase->frame_count - 1) + "; there is no frame " + std::to_string(options.frame));
      return kExitFailure;
    }
    const size_t columns = static_cast<size_t>(index.features().feature_count);
    pose.assign(phrase->features.begin() + options.frame * columns,
                phrase->features.begin() + (options.frame + 1) * columns);
  }
  auto matches = index.query(pose, query);
  if (!matches) {
    context.error("query pose: " + matches.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const PoseMatch& match : *matches) {
      list.push_back(to_json(match));
    }
    context.print_json(list);
    return kExitOk;
  }
  *context.out << "  take   clip   frame   time_s  distance  name\n";
  for (const PoseMatch& match : *matches) {
    const PoseTakeRows* take = index.features().find_take(match.take_id);
    char line[512];
    std::snprintf(line, sizeof line, "%6lld %6s %7d %8.2f %9.3f  %s\n", static_cast<long long>(match.take_id),
                  match.clip_id ? std::to_string(*match.clip_id).c_str() : "-", match.frame, match.time_s,
                  match.distance, take ? take->name.c_str() : "");
    *context.out << line;
  }
  *context.out << matches->size() << " match" << (matches->size() == 1 ? "" : "es") << '\n';
  return kExitOk;
}

int run_query_clip(const Context& context, const LabanQueryOptions& options) {
  if (const int status = check_source(context, options, "query clip"); status != kExitOk) return status;
  if (!options.take.empty() && options.range.empty()) {
    context.error("query clip: --take needs --range BEGIN:END (frames of the take)");
    return kExitUsage;
  }
  if (!(options.max_speed_ratio >= 1.0)) {
    context.error("query clip: --max-speed-ratio must be at least 1");
    return kExitUsage;
  }
  ClipQueryOptions query;
  query.k = options.k;
  query.exclude_take_id = parse_optional_id(context, options.exclude_take, "--exclude-take");
  query.max_speed_ratio = options.max_speed_ratio;
  auto searchable = open_searchable(context, options);
  if (!searchable) return kExitFailure;
  const PoseIndex& index = searchable->index;
  Phrase phrase;
  if (!options.take.empty()) {
    const int64_t take_id = *parse_id(options.take);
    const PoseTakeRows* take = index.features().find_take(take_id);
    if (!take) {
      context.error("query clip: " + absent_take_message(index, take_id));
      return kExitFailure;
    }
    const auto range = parse_frame_range(options.range, take->frame_count);
    if (!range || range->first < 0 || range->second > take->frame_count || range->second - range->first < 2) {
      context.error("query clip: --range '" + options.range +
                    "' is not BEGIN:END with at least 2 frames within 0:" + std::to_string(take->frame_count));
      return kExitUsage;
    }
    const size_t columns = static_cast<size_t>(index.features().feature_count);
    const float* first = index.features().row(take->first_row + range->first);
    phrase.features.assign(first, first + (range->second - range->first) * columns);
    phrase.frame_rate = take->frame_rate;
    phrase.frame_count = range->second - range->first;
  } else {
    auto from_file = file_features(index, options.file, options.range);
    if (!from_file) {
      context.error("query clip: " + from_file.error().message);
      return kExitFailure;
    }
    phrase = std::move(*from_file);
  }
  auto matches = pose_index_query_clip(index, phrase.features, phrase.frame_rate, query);
  if (!matches) {
    context.error("query clip: " + matches.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ClipMatch& match : *matches) {
      list.push_back({{"take", match.take_id},
                      {"begin_frame", match.begin_frame},
                      {"end_frame", match.end_frame},
                      {"distance", match.distance}});
    }
    context.print_json(list);
    return kExitOk;
  }
  *context.out << "  take   frames           seconds        distance  name\n";
  for (const ClipMatch& match : *matches) {
    const PoseTakeRows* take = index.features().find_take(match.take_id);
    const double rate = take ? take->frame_rate : 1.0;
    char line[512];
    std::snprintf(line, sizeof line, "%6lld  %6d:%-6d  %6.2f-%-6.2f  %9.3f  %s\n",
                  static_cast<long long>(match.take_id), match.begin_frame, match.end_frame, match.begin_frame / rate,
                  match.end_frame / rate, match.distance, take ? take->name.c_str() : "");
    *context.out << line;
  }
  *context.out << matches->size() << " match" << (matches->size() == 1 ? "" : "es") << '\n';
  return kExitOk;
}

void add_common_options(CLI::App* command, LabanQueryOptions& options) {
  command->add_option("--take", options.take, "A take of the library (see 'motionwave list takes')")->type_name("ID");
  command->add_option("--file", options.file, "A BVH or AMC file, not imported")->type_name("PATH");
  command->add_option("-k", options.k, "How many results")->capture_default_str();
  command->add_option("--exclude-take", options.exclude_take, "Leave this take out of the results")->type_name("ID");
  command->add_flag("--no-rebuild", options.no_rebuild,
                    "Refuse (exit 1) instead of rebuilding a stale or missing pose index");
}

}  // namespace

void add_query_commands(CLI::App& app, Context& context, Commands& commands) {
  CLI::App* query = app.add_subcommand("query", "Query the library by pose, by example clip or by Laban symbol");
  query->require_subcommand(1);
  query->footer(
      "Examples:\n"
      "  motionwave query pose --take 3 --frame 120\n"
      "  motionwave query clip --take 3 --range 120:240 -k 5");

  auto pose_options = std::make_shared<LabanQueryOptions>();
  CLI::App* pose = query->add_subcommand("pose", "The moments most like one frame, best first, one per moment");
  add_common_options(pose, *pose_options);
  pose->add_option("--frame", pose_options->frame, "The frame (from 0) of the take or file")->required();
  pose->add_option("--window", pose_options->window_s,
                   "Seconds: results of one take closer than this to a better one are the same moment")
      ->capture_default_str();
  pose->add_option("--group", pose_options->group, "none, or at most one result per take or per clip")
      ->check(CLI::IsMember({"none", "take", "clip"}))
      ->capture_default_str();
  pose->add_flag("--exact", pose_options->exact, "Scan every frame instead of using the FLANN index");
  pose->footer(
      "Examples:\n"
      "  motionwave query pose --take 3 --frame 120\n"
      "  motionwave query pose --take 3 --frame 120 -k 5 --exclude-take 3 --json\n"
      "  motionwave query pose --file pose.bvh --frame 0 --group take");
  commands.push_back({pose, [&context, pose_options] { return run_query_pose(context, *pose_options); }});

  auto clip_options = std::make_shared<LabanQueryOptions>();
  CLI::App* clip = query->add_subcommand("clip", "The time spans most like a short phrase, at any speed, best first");
  add_common_options(clip, *clip_options);
  clip->add_option("--range", clip_options->range, "Frames BEGIN:END of the take or file, half-open")
      ->type_name("BEGIN:END");
  clip->add_option("--max-speed-ratio", clip_options->max_speed_ratio,
                   "A match may last from 1/R to R times the phrase")
      ->capture_default_str();
  clip->footer(
      "Examples:\n"
      "  motionwave query clip --take 3 --range 120:240\n"
      "  motionwave query clip --file phrase.bvh -k 5 --json\n"
      "  motionwave query clip --file session.bvh --range 600:720 --exclude-take 2");
  commands.push_back({clip, [&context, clip_options] { return run_query_clip(context, *clip_options); }});
}

}  // namespace mw::cli
