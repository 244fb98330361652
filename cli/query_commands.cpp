// `motionwave query pose|clip|laban`: moments and phrases like a given one, or holding Laban symbols, across the
// library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/examples.h"
#include "cli/progress.h"
#include "index/clip_search.h"
#include "index/pose_index_store.h"
#include "laban/query.h"
#include "motion/motion_file.h"
#include "workflow/json_records.h"
#include "workflow/laban_search.h"
#include "workflow/pose_library_view.h"
#include "workflow/pose_query.h"

namespace mw::cli {

namespace {

struct QueryCommandOptions {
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

std::optional<Searchable> open_searchable(const Context& context, const QueryCommandOptions& options) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return std::nullopt;
  // A marker take is never in the index (it has no motion until solved): say so before building anything.
  if (const std::optional<int64_t> take_id = options.take.empty() ? std::nullopt : parse_id(options.take)) {
    if (auto take = library->get_take(*take_id); take && take->kind == TakeKind::Marker) {
      context.error(marker_take_refusal(take->id, take->marker_source_kind, take->marker_count));
      return std::nullopt;
    }
  }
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
    // Under --no-rebuild the only failure is an index that is not current (pose_index_open's contract).
    context.error(index.error().message +
                  (options.no_rebuild ? "; run 'motionwave index build' (refused under --no-rebuild)" : ""));
    return std::nullopt;
  }
  return Searchable{std::move(*library), std::move(*index)};
}

// Checks the options both queries share; prints the problem and returns kExitUsage, else kExitOk.
int check_source(const Context& context, const QueryCommandOptions& options, const std::string& command) {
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

workflow::QuerySubject subject_of(const QueryCommandOptions& options) {
  return options.take.empty() ? workflow::QuerySubject{std::nullopt, options.file}
                              : workflow::QuerySubject{parse_id(options.take), {}};
}

std::optional<int64_t> excluded_take(const QueryCommandOptions& options) {
  return options.exclude_take.empty() ? std::nullopt : parse_id(options.exclude_take);
}

void print_pose_matches(const Context& context, const PoseIndex& index, const std::vector<PoseMatch>& matches) {
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const PoseMatch& match : matches) list.push_back(to_json(match));
    context.print_json(list);
    return;
  }
  *context.out << "  take   clip   frame   time_s  distance  name\n";
  for (const PoseMatch& match : matches) {
    const PoseTakeRows* take = index.features().find_take(match.take_id);
    char line[512];
    std::snprintf(line, sizeof line, "%6lld %6s %7d %8.2f %9.3f  %s\n", static_cast<long long>(match.take_id),
                  match.clip_id ? std::to_string(*match.clip_id).c_str() : "-", match.frame, match.time_s,
                  match.distance, take ? take->name.c_str() : "");
    *context.out << line;
  }
  *context.out << matches.size() << " match" << (matches.size() == 1 ? "" : "es") << '\n';
}

int run_query_pose(const Context& context, const QueryCommandOptions& options) {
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
  query.exclude_take_id = excluded_take(options);
  query.grouping = options.group == "take"   ? PoseGrouping::Take
                   : options.group == "clip" ? PoseGrouping::Clip
                                             : PoseGrouping::None;
  query.exact = options.exact;
  auto searchable = open_searchable(context, options);
  if (!searchable) return kExitFailure;
  auto subject = workflow::load_query_features(searchable->index, subject_of(options));
  auto pose = subject ? workflow::query_pose_at(*subject, options.frame) : Result<std::vector<float>>(subject.error());
  auto matches = pose ? searchable->index.query(*pose, query) : Result<std::vector<PoseMatch>>(pose.error());
  if (!matches) {
    context.error("query pose: " + matches.error().message);
    return kExitFailure;
  }
  print_pose_matches(context, searchable->index, *matches);
  return kExitOk;
}

void print_clip_matches(const Context& context, const PoseIndex& index, const std::vector<ClipMatch>& matches) {
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ClipMatch& match : matches) {
      list.push_back({{"take", match.take_id},
                      {"begin_frame", match.begin_frame},
                      {"end_frame", match.end_frame},
                      {"distance", match.distance}});
    }
    context.print_json(list);
    return;
  }
  *context.out << "  take   frames           seconds        distance  name\n";
  for (const ClipMatch& match : matches) {
    const PoseTakeRows* take = index.features().find_take(match.take_id);
    const double rate = take ? take->frame_rate : 1.0;
    char line[512];
    std::snprintf(line, sizeof line, "%6lld  %6d:%-6d  %6.2f-%-6.2f  %9.3f  %s\n",
                  static_cast<long long>(match.take_id), match.begin_frame, match.end_frame, match.begin_frame / rate,
                  match.end_frame / rate, match.distance, take ? take->name.c_str() : "");
    *context.out << line;
  }
  *context.out << matches.size() << " match" << (matches.size() == 1 ? "" : "es") << '\n';
}

int run_query_clip(const Context& context, const QueryCommandOptions& options) {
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
  query.exclude_take_id = excluded_take(options);
  query.max_speed_ratio = options.max_speed_ratio;
  auto searchable = open_searchable(context, options);
  if (!searchable) return kExitFailure;
  auto phrase = workflow::load_query_features(searchable->index, subject_of(options));
  if (!phrase) {
    context.error("query clip: " + phrase.error().message);
    return kExitFailure;
  }
  if (!options.range.empty()) {
    const auto range = parse_frame_range(options.range, phrase->frame_count);
    auto cut = range ? workflow::cut_query_phrase(*phrase, FrameRange{range->first, range->second}, 2)
                     : Result<workflow::QueryFeatures>(Error{"not BEGIN:END in frames"});
    if (!cut) {
      context.error("query clip: --range '" + options.range + "': " + cut.error().message);
      return kExitUsage;
    }
    phrase = std::move(*cut);
  }
  auto matches = pose_index_query_clip(searchable->index, phrase->features, phrase->frame_rate, query);
  if (!matches) {
    context.error("query clip: " + matches.error().message);
    return kExitFailure;
  }
  print_clip_matches(context, searchable->index, *matches);
  return kExitOk;
}

struct QueryLabanCommand {
  std::string expression;
  double within_s = 1.0;
  int limit = 50;
};

// "4.58..6.83 s": a hyphen between the two would read as a minus sign of the second.
std::string seconds_span(double begin_s, double end_s) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f..%.2f s", begin_s, end_s);
  return text;
}

nlohmann::ordered_json moment_json(const workflow::LabanMoment& moment) {
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (const workflow::LabanMomentClip& clip : moment.clips) {
    clips.push_back({{"id", clip.clip_id}, {"begin_s", clip.begin_s}, {"end_s", clip.end_s}});
  }
  return {{"take", moment.take_id},
          {"clip", moment.clip_id ? nlohmann::ordered_json(*moment.clip_id) : nlohmann::ordered_json(nullptr)},
          {"time_base", "take"},
          {"begin_s", moment.begin_s},
          {"end_s", moment.end_s},
          {"gap_s", moment.gap_s},
          {"clips", clips},
          {"scores", moment.score_ids}};
}

void print_laban_moments(const Context& context, const workflow::LabanSearch& search) {
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workflow::LabanMoment& moment : search.moments) list.push_back(moment_json(moment));
    context.print_json(list);
    return;
  }
  for (const workflow::LabanMoment& moment : search.moments) {
    std::string clips;
    for (const workflow::LabanMomentClip& clip : moment.clips) {
      clips += (clips.empty() ? "  clip " : ", clip ") + std::to_string(clip.clip_id) + " at " +
               seconds_span(clip.begin_s, clip.end_s);
    }
    *context.out << "take " << moment.take_id << "  " << seconds_span(moment.begin_s, moment.end_s) << clips << '\n';
  }
  const size_t n = search.moments.size();
  *context.out << n << " moment" << (n == 1 ? "" : "s") << " in " << search.score_count << " score"
               << (search.score_count == 1 ? "" : "s") << " (times from the take's first frame; a clip's from its own)"
               << '\n';
}

int run_query_laban(const Context& context, const QueryLabanCommand& command) {
  auto query = parse_query(command.expression);
  if (!query) {
    context.error(query.error().message);
    return kExitUsage;
  }
  if (command.limit < 1 || !(command.within_s >= 0.0)) {
    context.error("query laban: -k must be at least 1 and --within a number of seconds >= 0");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  LabanQueryOptions options;
  options.within_s = command.within_s;
  auto search = workflow::find_laban_moments(*library, *query, options, command.limit);
  if (!search) {
    context.error(search.error().message);
    return kExitFailure;
  }
  print_laban_moments(context, *search);
  return kExitOk;
}

void add_common_options(CLI::App* command, QueryCommandOptions& options) {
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
  set_examples(query,
               {"motionwave query pose --take 3 --frame 120", "motionwave query clip --take 3 --range 120:240 -k 5",
                "motionwave query laban \"arm.right:forward:high\""});

  auto pose_options = std::make_shared<QueryCommandOptions>();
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
  set_examples(pose, {"motionwave query pose --take 3 --frame 120",
                      "motionwave query pose --take 3 --frame 120 -k 5 --exclude-take 3 --json",
                      "motionwave query pose --file pose.bvh --frame 0 --group take"});
  commands.push_back({pose, [&context, pose_options] { return run_query_pose(context, *pose_options); }});

  auto clip_options = std::make_shared<QueryCommandOptions>();
  CLI::App* clip = query->add_subcommand("clip", "The time spans most like a short phrase, at any speed, best first");
  add_common_options(clip, *clip_options);
  clip->add_option("--range", clip_options->range, "Frames BEGIN:END of the take or file, half-open")
      ->type_name("BEGIN:END");
  clip->add_option("--max-speed-ratio", clip_options->max_speed_ratio,
                   "A match may last from 1/R to R times the phrase")
      ->capture_default_str();
  set_examples(clip,
               {"motionwave query clip --take 3 --range 120:240", "motionwave query clip --file phrase.bvh -k 5 --json",
                "motionwave query clip --file session.bvh --range 600:720 --exclude-take 2"});
  commands.push_back({clip, [&context, clip_options] { return run_query_clip(context, *clip_options); }});

  auto laban_options = std::make_shared<QueryLabanCommand>();
  CLI::App* laban =
      query->add_subcommand("laban", "Where stored scores hold Laban symbols, each moment once (docs/laban_query.md)");
  laban->add_option("expression", laban_options->expression, "e.g. \"arm.right:forward:high & support.left:place\"")
      ->required();
  laban
      ->add_option("--within", laban_options->within_s,
                   "Longest gap between the steps of a 'then' sequence, in seconds")
      ->capture_default_str();
  laban->add_option("-k,--limit", laban_options->limit, "At most this many moments")->capture_default_str();
  set_examples(laban,
               {"motionwave query laban \"arm.right:forward:high\"",
                "motionwave query laban \"arm.left:left:middle & arm.right:right:middle\" --json",
                "motionwave query laban \"support.left:place then support.right:forward\" --within 0.5"},
               "Times are seconds from the take's first frame; each clip that overlaps a moment is listed with the\n"
               "moment in its own time. A clip's score and its take's score at the same time are one moment.");
  commands.push_back({laban, [&context, laban_options] { return run_query_laban(context, *laban_options); }});
}

}  // namespace mw::cli
