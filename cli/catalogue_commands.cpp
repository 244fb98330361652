// `motionwave list`, `motionwave show` and `motionwave search`.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "workflow/json_records.h"

namespace mw::cli {
namespace {

struct ListOptions {
  std::string genre;
  std::string performer;
  std::string dance;
  std::string take;
  std::string method;
};

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::optional<std::string> optional_text(const std::string& s) { return s.empty() ? std::nullopt : std::optional(s); }

int list_takes(const Context& context, const ListOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  TakeFilter filter{optional_text(options.genre), optional_text(options.performer), optional_text(options.dance)};
  auto takes = library->list_takes(filter);
  if (!takes) {
    context.error(takes.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const TakeRecord& take : *takes) list.push_back(to_json(take));
    context.print_json(list);
    return kExitOk;
  }
  std::ostream& out = *context.out;
  out << "  id  name                      frames    fps  duration  joints  height  dance\n";
  for (const TakeRecord& t : *takes) {
    char line[512];
    std::snprintf(line, sizeof line, "%4lld  %-24.24s %7d %6.1f %8.1fs %7d %6.2fm  %s\n", static_cast<long long>(t.id),
                  t.source_name.c_str(), t.frame_count, t.frame_rate, t.duration_s(), t.joint_count, t.height_m,
                  t.dance_title.c_str());
    out << line;
  }
  out << takes->size() << " take" << (takes->size() == 1 ? "" : "s") << '\n';
  return kExitOk;
}

int list_dances(const Context& context, const ListOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto dances = library->list_dances();
  if (!dances) {
    context.error(dances.error().message);
    return kExitFailure;
  }
  std::vector<DanceRecord> shown;
  for (const DanceRecord& dance : *dances) {
    if (!options.genre.empty() && dance.info.genre != options.genre) continue;
    if (!options.dance.empty() && dance.info.title != options.dance) continue;
    shown.push_back(dance);
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const DanceRecord& dance : shown) list.push_back(to_json(dance));
    context.print_json(list);
    return kExitOk;
  }
  for (const DanceRecord& d : shown) {
    *context.out << d.id << "  " << d.info.title << (d.info.genre.empty() ? "" : "  [" + d.info.genre + "]") << "  "
                 << d.take_count << " take" << (d.take_count == 1 ? "" : "s")
                 << (d.info.tags.empty() ? "" : "  tags: " + join(d.info.tags, ", ")) << '\n';
  }
  *context.out << shown.size() << " dance" << (shown.size() == 1 ? "" : "s") << '\n';
  return kExitOk;
}

int list_clips(const Context& context, const ListOptions& options) {
  ClipFilter filter;
  if (!options.take.empty()) {
    filter.take_id = parse_id(options.take);
    if (!filter.take_id) {
      context.error("list clips --take: '" + options.take + "' is not a take id");
      return kExitUsage;
    }
  }
  filter.method = optional_text(options.method);
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto clips = library->list_clips(filter);
  if (!clips) {
    context.error(clips.error().message);
    return kExitFailure;
  }
  // Takes' frame rates, for times in seconds; and the take filters by genre, performer or dance.
  auto takes = library->list_takes(
      TakeFilter{optional_text(options.genre), optional_text(options.performer), optional_text(options.dance)});
  if (!takes) {
    context.error(takes.error().message);
    return kExitFailure;
  }
  std::map<int64_t, const TakeRecord*> take_by_id;
  for (const TakeRecord& take : *takes) take_by_id[take.id] = &take;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  size_t count = 0;
  for (const ClipRecord& clip : *clips) {
    const auto take = take_by_id.find(clip.take_id);
    if (take == take_by_id.end()) continue;
    ++count;
    const double rate = take->second->frame_rate;
    if (context.json) {
      list.push_back(to_json(clip, rate));
    } else {
      *context.out << clip.id << "  take " << clip.take_id << "  frames " << clip.begin_frame << ":" << clip.end_frame
                   << "  (" << fixed(clip.begin_frame / rate, 2) << "-" << fixed(clip.end_frame / rate, 2) << " s)  "
                   << clip.label << "  [" << clip.method << "]\n";
    }
  }
  if (context.json) {
    context.print_json(list);
  } else {
    *context.out << count << " clip" << (count == 1 ? "" : "s") << '\n';
  }
  return kExitOk;
}

int show(const Context& context, const std::string& kind, const std::string& id_text) {
  const auto id = parse_id(id_text);
  if (!id) {
    context.error("show " + kind + ": '" + id_text + "' is not an id (a positive whole number)");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  nlohmann::ordered_json document;
  if (kind == "take") {
    auto take = library->get_take(*id);
    if (!take) {
      context.error(take.error().message);
      return kExitFailure;
    }
    document = to_json(*take);
    auto clips = library->list_clips(ClipFilter{*id, std::nullopt, std::nullopt});
    if (clips) {
      document["clip_list"] = nlohmann::ordered_json::array();
      for (const ClipRecord& clip : *clips) document["clip_list"].push_back(to_json(clip, take->frame_rate));
    }
  } else if (kind == "dance") {
    auto dance = library->get_dance(*id);
    if (!dance) {
      context.error(dance.error().message);
      return kExitFailure;
    }
    document = to_json(*dance);
    auto takes = library->list_takes(TakeFilter{std::nullopt, std::nullopt, dance->info.title});
    if (takes) {
      document["take_list"] = nlohmann::ordered_json::array();
      for (const TakeRecord& take : *takes)
        document["take_list"].push_back({{"id", take.id}, {"name", take.source_name}});
    }
  } else {
    auto clip = library->get_clip(*id);
    if (!clip) {
      context.error(clip.error().message);
      return kExitFailure;
    }
    auto take = library->get_take(clip->take_id);
    document = to_json(*clip, take ? take->frame_rate : 0.0);
  }
  if (context.json) {
    context.print_json(document);
    return kExitOk;
  }
  for (const auto& [key, value] : document.items()) {
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      *context.out << key << ":\n";
      for (const auto& row : value) {
        std::string line;
        for (const auto& [k, v] : row.items())
          line += (line.empty() ? "" : ", ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
        *context.out << "  " << line << '\n';
      }
      continue;
    }
    *context.out << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << '\n';
  }
  return kExitOk;
}

int search(const Context& context, const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto hits = library->search(text);
  if (!hits) {
    context.error(hits.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const SearchHit& hit : *hits) {
      list.push_back(to_json(hit));
    }
    context.print_json(list);
    return kExitOk;
  }
  for (const SearchHit& hit : *hits) {
    *context.out << (hit.kind == SearchHit::Kind::Dance ? "dance " : "take  ") << hit.id << "  "
                 << (hit.kind == SearchHit::Kind::Take ? hit.source_name + "  " : "") << hit.title << "\n      "
                 << hit.snippet << '\n';
  }
  *context.out << hits->size() << " match" << (hits->size() == 1 ? "" : "es") << '\n';
  return kExitOk;
}

}  // namespace

void add_catalogue_commands(CLI::App& app, Context& context, Commands& commands) {
  auto list_options = std::make_shared<ListOptions>();
  CLI::App* list = app.add_subcommand("list", "List takes, dances or clips");
  list->require_subcommand(1);
  list->footer(
      "Examples:\n"
      "  motionwave list takes\n"
      "  motionwave list takes --genre ballet --json\n"
      "  motionwave list dances\n"
      "  motionwave list clips --take 3");
  auto add_filters = [&](CLI::App* sub) {
    sub->add_option("--genre", list_options->genre, "Only this genre");
    sub->add_option("--performer", list_options->performer, "Only takes with this performer");
    sub->add_option("--dance", list_options->dance, "Only this dance (title)");
  };
  CLI::App* takes = list->add_subcommand("takes", "List takes");
  add_filters(takes);
  takes->footer("Examples:\n  motionwave list takes --performer \"CMU subject 5\"\n  motionwave list takes --json");
  CLI::App* dances = list->add_subcommand("dances", "List dances");
  dances->add_option("--genre", list_options->genre, "Only this genre");
  dances->add_option("--dance", list_options->dance, "Only this title");
  dances->footer("Examples:\n  motionwave list dances --genre modern");
  CLI::App* clips = list->add_subcommand("clips", "List clips (unit motions)");
  add_filters(clips);
  clips->add_option("--take", list_options->take, "Only this take's clips");
  clips->add_option("--method", list_options->method, "Only clips made by this method (manual, energy, ppca)");
  clips->footer("Examples:\n  motionwave list clips --take 3 --json");
  commands.push_back({takes, [&context, list_options] { return list_takes(context, *list_options); }});
  commands.push_back({dances, [&context, list_options] { return list_dances(context, *list_options); }});
  commands.push_back({clips, [&context, list_options] { return list_clips(context, *list_options); }});

  auto show_kind = std::make_shared<std::string>();
  auto show_id = std::make_shared<std::string>();
  CLI::App* shower = app.add_subcommand("show", "Show one take, dance or clip in full");
  shower->add_option("kind", *show_kind, "take, dance or clip")
      ->required()
      ->check(CLI::IsMember({"take", "dance", "clip"}));
  shower->add_option("id", *show_id, "Its id")->required();
  shower->footer("Examples:\n  motionwave show take 1\n  motionwave show dance 2 --json\n  motionwave show clip 5");
  commands.push_back({shower, [&context, show_kind, show_id] { return show(context, *show_kind, *show_id); }});

  auto words = std::make_shared<std::vector<std::string>>();
  CLI::App* searcher = app.add_subcommand("search", "Full-text search over dances and takes");
  searcher->add_option("text", *words, "Words that must all occur; a trailing * matches a prefix")->required();
  searcher->footer(
      "Searches titles, genres, choreographers, traditions, notes, tags, performers, places, file names and\n"
      "licences.\nExamples:\n  motionwave search pirouette\n  motionwave search \"CMU subject\" modern\n"
      "  motionwave search pirou* --json");
  commands.push_back({searcher, [&context, words] { return search(context, *words); }});
}

}  // namespace mw::cli
