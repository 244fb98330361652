// `motionwave list`, `motionwave show` and `motionwave search`.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/examples.h"
#include "motion/text_scan.h"
#include "workflow/catalogue.h"
#include "workflow/composition.h"
#include "workflow/json_records.h"
#include "workflow/marker_import.h"
#include "workflow/motion_credit.h"

namespace mw::cli {
namespace {

struct ListOptions {
  std::string genre;
  std::string performer;
  std::string dance;
  std::string take;
  std::string method;
};

std::optional<std::string> optional_text(const std::string& s) { return s.empty() ? std::nullopt : std::optional(s); }

TakeFilter take_filter(const ListOptions& options) {
  return TakeFilter{optional_text(options.genre), optional_text(options.performer), optional_text(options.dance)};
}

// Prints the error of a failed result and says whether it failed.
template <class T>
bool failed(const Context& context, const Result<T>& result) {
  if (!result) context.error(result.error().message);
  return !result;
}

std::string plural(size_t n, const std::string& word, const std::string& plural_suffix = "s") {
  return std::to_string(n) + " " + word + (n == 1 ? "" : plural_suffix);
}

int list_takes(const Context& context, const ListOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto takes = library->list_takes(take_filter(options));
  if (failed(context, takes)) return kExitFailure;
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
    if (t.kind == TakeKind::Marker) {
      // No skeleton: no joints, no height; the row says what it holds instead.
      std::snprintf(line, sizeof line, "%4lld  %-24.24s %7d %6.1f %8.1fs %7s %7s  %s", static_cast<long long>(t.id),
                    t.source_name.c_str(), t.frame_count, t.frame_rate, t.duration_s(), "-", "-",
                    t.dance_title.c_str());
      out << line << "  [marker take: " << t.marker_source_kind << ", " << plural(t.marker_count, "marker") << "]";
    } else {
      std::snprintf(line, sizeof line, "%4lld  %-24.24s %7d %6.1f %8.1fs %7d %6.2fm  %s", static_cast<long long>(t.id),
                    t.source_name.c_str(), t.frame_count, t.frame_rate, t.duration_s(), t.joint_count, t.height_m,
                    t.dance_title.c_str());
      out << line;
    }
    out << (t.tags.empty() ? "" : "  tags: " + join_text(t.tags, ", ")) << '\n';
  }
  out << plural(takes->size(), "take") << '\n';
  return kExitOk;
}

int list_dances(const Context& context, const ListOptions& options) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto dances = workflow::list_dances_matching(*library, options.genre, options.dance);
  if (failed(context, dances)) return kExitFailure;
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const DanceRecord& dance : *dances) list.push_back(to_json(dance));
    context.print_json(list);
    return kExitOk;
  }
  for (const DanceRecord& d : *dances) {
    *context.out << d.id << "  " << d.info.title << (d.info.genre.empty() ? "" : "  [" + d.info.genre + "]") << "  "
                 << plural(d.take_count, "take")
                 << (d.info.tags.empty() ? "" : "  tags: " + join_text(d.info.tags, ", ")) << '\n';
  }
  *context.out << plural(dances->size(), "dance") << '\n';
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
  auto clips = workflow::list_clips_of_takes(*library, filter, take_filter(options));
  if (failed(context, clips)) return kExitFailure;
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workflow::ClipListing& listed : *clips) list.push_back(to_json(listed.clip, listed.frame_rate));
    context.print_json(list);
    return kExitOk;
  }
  for (const auto& [clip, rate] : *clips) {
    *context.out << clip.id << "  take " << clip.take_id << "  frames " << clip.begin_frame << ":" << clip.end_frame
                 << "  (" << format_fixed(clip.begin_frame / rate, 2) << "-" << format_fixed(clip.end_frame / rate, 2)
                 << " s)  " << clip.label << "  [" << clip.method << "]"
                 << (clip.tags.empty() ? "" : "  tags: " + join_text(clip.tags, ", ")) << '\n';
  }
  *context.out << plural(clips->size(), "clip") << '\n';
  return kExitOk;
}

nlohmann::ordered_json composition_json(const workflow::CompositionSummary& summary) {
  nlohmann::ordered_json document = {{"id", summary.record.id},
                                     {"name", summary.record.name},
                                     {"title", summary.title},
                                     {"refs", summary.refs},
                                     {"created_at", summary.record.created_at}};
  if (!summary.problem.empty()) document["problem"] = summary.problem;
  return document;
}

int list_compositions(const Context& context) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto compositions = workflow::list_composition_summaries(*library);
  if (failed(context, compositions)) return kExitFailure;
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workflow::CompositionSummary& summary : *compositions) list.push_back(composition_json(summary));
    context.print_json(list);
    return kExitOk;
  }
  for (const workflow::CompositionSummary& c : *compositions) {
    *context.out << c.record.id << "  " << c.record.name << "  "
                 << (c.problem.empty() ? join_text(c.refs, " + ") : "unreadable recipe: " + c.problem) << "  ("
                 << c.record.created_at << ")\n";
  }
  *context.out << plural(compositions->size(), "composition") << '\n';
  return kExitOk;
}

// A record as text: one "key: value" line a field, an array of objects as one indented line a row.
void print_document(const Context& context, const nlohmann::ordered_json& document) {
  const auto text = [](const nlohmann::ordered_json& v) {
    return v.is_string() ? v.get<std::string>()
                         : v.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  };
  for (const auto& [key, value] : document.items()) {
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      *context.out << key << ":\n";
      for (const auto& row : value) {
        std::string line;
        for (const auto& [k, v] : row.items()) line += (line.empty() ? "" : ", ") + k + "=" + text(v);
        *context.out << "  " << line << '\n';
      }
      continue;
    }
    *context.out << key << ": " << text(value) << '\n';
  }
}

// "solved from marker take 7", "solved as take 9": a derivation as a line, from the side of `take_id`.
std::string derivation_line(const Library& library, const TakeDerivation& link, int64_t take_id) {
  const bool solved = link.method == kMarkerSolveMethod;
  if (link.take_id == take_id) {
    auto source = library.get_take(link.source_take_id);
    const bool from_markers = source && source->kind == TakeKind::Marker;
    return (solved ? "solved from " : "derived (" + link.method + ") from ") +
           std::string(from_markers ? "marker take " : "take ") + std::to_string(link.source_take_id);
  }
  return (solved ? "solved as take " : "derived (" + link.method + ") as take ") + std::to_string(link.take_id);
}

nlohmann::ordered_json derivation_json(const Library& library, const TakeDerivation& link, int64_t take_id) {
  return {{"take", link.take_id == take_id ? link.source_take_id : link.take_id},
          {"method", link.method},
          {"created_at", link.created_at},
          {"line", derivation_line(library, link, take_id)},
          {"parameters", nlohmann::ordered_json::parse(link.parameters_json, nullptr, false)},
          {"report", nlohmann::ordered_json::parse(link.report_json, nullptr, false)}};
}

// A marker take's tracks as show gives them: their format, events, how they were gap-filled, and each marker's gaps.
Status add_marker_tracks(const Library& library, int64_t id, nlohmann::ordered_json& document) {
  MW_ASSIGN_OR_RETURN(const StoredMarkers stored, library.load_markers(id));
  document["gap_fill"] = nlohmann::ordered_json::parse(stored.gap_fill_json, nullptr, false);
  document["events"] = nlohmann::ordered_json::array();
  for (const MarkerEvent& event : stored.capture.events) {
    document["events"].push_back({{"label", event.label}, {"context", event.context}, {"time_s", event.time_s}});
  }
  document["marker_list"] = nlohmann::ordered_json::array();
  for (const workflow::MarkerGapSummary& marker : workflow::summarise_marker_gaps(stored.capture)) {
    document["marker_list"].push_back({{"name", marker.name},
                                       {"description", marker.description},
                                       {"gaps", marker.gaps},
                                       {"missing_frames", marker.missing_frames},
                                       {"filled_frames", marker.filled_frames}});
  }
  return {};
}

Result<nlohmann::ordered_json> take_document(const Library& library, int64_t id) {
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(id));
  MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> clips, library.list_clips(ClipFilter{id, {}, {}}));
  MW_ASSIGN_OR_RETURN(const std::vector<FixityEvent> checks, library.fixity_events(id));
  MW_ASSIGN_OR_RETURN(const std::optional<TakeDerivation> from, library.derived_from(id));
  MW_ASSIGN_OR_RETURN(const std::vector<TakeDerivation> derived, library.derivations_of(id));
  nlohmann::ordered_json document = to_json(take);
  document["fixity"] = last_fixity_json(take, checks);  // each original's last motionwave verify
  document["derived_from"] = from ? derivation_json(library, *from, id) : nlohmann::ordered_json(nullptr);
  document["derived_takes"] = nlohmann::ordered_json::array();
  for (const TakeDerivation& link : derived) document["derived_takes"].push_back(derivation_json(library, link, id));
  if (take.kind == TakeKind::Marker) MW_TRY(add_marker_tracks(library, id, document));
  document["clip_list"] = nlohmann::ordered_json::array();
  for (const ClipRecord& clip : clips) document["clip_list"].push_back(to_json(clip, take.frame_rate));
  return document;
}

// A take as text: its record, with the links to the takes it was derived from or into as one line each.
void print_take_document(const Context& context, nlohmann::ordered_json document) {
  std::vector<std::string> links;
  if (!document["derived_from"].is_null()) links.push_back(document["derived_from"]["line"].get<std::string>());
  for (const auto& link : document["derived_takes"]) links.push_back(link["line"].get<std::string>());
  document.erase("derived_from");
  document.erase("derived_takes");
  print_document(context, document);
  for (const std::string& line : links) *context.out << line << '\n';
}

Result<nlohmann::ordered_json> dance_document(const Library& library, int64_t id) {
  MW_ASSIGN_OR_RETURN(const DanceRecord dance, library.get_dance(id));
  MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes(TakeFilter{{}, {}, dance.info.title}));
  nlohmann::ordered_json document = to_json(dance);
  document["take_list"] = nlohmann::ordered_json::array();
  for (const TakeRecord& take : takes) document["take_list"].push_back({{"id", take.id}, {"name", take.source_name}});
  return document;
}

Result<nlohmann::ordered_json> clip_document(const Library& library, int64_t id) {
  MW_ASSIGN_OR_RETURN(const ClipRecord clip, library.get_clip(id));
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(clip.take_id));
  return to_json(clip, take.frame_rate);
}

// A composition: its summary, then the stored recipe as it is (its steps, their joins and pins).
Result<nlohmann::ordered_json> composition_document(const Library& library, int64_t id) {
  MW_ASSIGN_OR_RETURN(const workflow::CompositionSummary summary, workflow::find_composition_summary(library, id));
  nlohmann::ordered_json document = composition_json(summary);
  const auto recipe = nlohmann::ordered_json::parse(summary.record.recipe_json, nullptr, false);
  if (!recipe.is_discarded() && recipe.is_object() && recipe.contains("clips")) document["clips"] = recipe["clips"];
  // Whose motion it is made of, under what licences: its pins' takes (or its references' when unpinned).
  MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> pins, library.composition_sources(id));
  std::vector<int64_t> takes;
  for (const CompositionSource& pin : pins) takes.push_back(pin.take_id);
  if (takes.empty()) {
    if (auto stored = workflow::load_composition_recipe(library, id)) {
      if (auto ids = workflow::recipe_take_ids(library, stored->recipe)) takes = std::move(*ids);
    }
  }
  MW_ASSIGN_OR_RETURN(const workflow::MotionCredit credit, workflow::credit_of_takes(library, takes));
  document["sources"] = credit.json();
  document["licence_conflicts"] = workflow::licence_conflicts(credit);
  return document;
}

int show(const Context& context, const std::string& kind, const std::string& id_text) {
  const auto id = parse_id(id_text);
  if (!id) {
    context.error("show " + kind + ": '" + id_text + "' is not an id (a positive whole number)");
    return kExitUsage;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  const auto document = kind == "take"          ? take_document(*library, *id)
                        : kind == "dance"       ? dance_document(*library, *id)
                        : kind == "composition" ? composition_document(*library, *id)
                                                : clip_document(*library, *id);
  if (failed(context, document)) return kExitFailure;
  if (context.json) {
    context.print_json(*document);
  } else if (kind == "take") {
    print_take_document(context, *document);
  } else {
    print_document(context, *document);
  }
  return kExitOk;
}

int search(const Context& context, const std::vector<std::string>& words) {
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  auto hits = library->search(join_text(words, " "));
  if (failed(context, hits)) return kExitFailure;
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const SearchHit& hit : *hits) list.push_back(to_json(hit));
    context.print_json(list);
    return kExitOk;
  }
  for (const SearchHit& hit : *hits) {
    *context.out << (hit.kind == SearchHit::Kind::Dance ? "dance " : "take  ") << hit.id << "  "
                 << (hit.kind == SearchHit::Kind::Take ? hit.source_name + "  " : "") << hit.title << "\n      "
                 << hit.snippet << '\n';
  }
  *context.out << plural(hits->size(), "match", "es") << '\n';
  return kExitOk;
}

// `list takes|dances|clips|compositions`, each with the filters that apply to it.
void add_list_commands(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ListOptions>();
  CLI::App* list = app.add_subcommand("list", "List takes, dances, clips or compositions");
  list->require_subcommand(1);
  set_examples(list, {"motionwave list takes", "motionwave list takes --genre ballet --json", "motionwave list dances",
                      "motionwave list clips --take 3", "motionwave list compositions"});
  enum Filter { Genre = 1, Performer = 2, Dance = 4, Take = 8, Method = 16 };
  struct Kind {
    const char* name;
    const char* description;
    int filters;
    std::initializer_list<std::string_view> examples;
    std::function<int()> run;
  };
  const Kind kinds[] = {
      {"takes",
       "List takes",
       Genre | Performer | Dance,
       {"motionwave list takes --performer \"CMU subject 5\"", "motionwave list takes --json"},
       [&context, options] { return list_takes(context, *options); }},
      {"dances",
       "List dances",
       Genre | Dance,
       {"motionwave list dances --genre modern"},
       [&context, options] { return list_dances(context, *options); }},
      {"clips",
       "List clips (unit motions)",
       Genre | Performer | Dance | Take | Method,
       {"motionwave list clips --take 3 --json"},
       [&context, options] { return list_clips(context, *options); }},
      {"compositions",
       "List stored compositions and the references they join",
       0,
       {"motionwave list compositions", "motionwave list compositions --json"},
       [&context] { return list_compositions(context); }},
  };
  for (const Kind& kind : kinds) {
    CLI::App* sub = list->add_subcommand(kind.name, kind.description);
    if (kind.filters & Genre) sub->add_option("--genre", options->genre, "Only this genre");
    if (kind.filters & Performer) sub->add_option("--performer", options->performer, "Only takes with this performer");
    if (kind.filters & Dance) sub->add_option("--dance", options->dance, "Only this dance (title)");
    if (kind.filters & Take) sub->add_option("--take", options->take, "Only this take's clips");
    if (kind.filters & Method) {
      sub->add_option("--method", options->method, "Only clips made by this method (manual, energy, ppca, partition)");
    }
    sub->footer(examples_footer(kind.examples));
    commands.push_back({sub, kind.run});
  }
}

}  // namespace

void add_catalogue_commands(CLI::App& app, Context& context, Commands& commands) {
  add_list_commands(app, context, commands);

  auto show_kind = std::make_shared<std::string>();
  auto show_id = std::make_shared<std::string>();
  CLI::App* shower = app.add_subcommand("show", "Show one take, dance, clip or composition in full");
  shower->add_option("kind", *show_kind, "take, dance, clip or composition")
      ->required()
      ->check(CLI::IsMember({"take", "dance", "clip", "composition"}));
  shower->add_option("id", *show_id, "Its id")->required();
  set_examples(shower, {"motionwave show take 1", "motionwave show dance 2 --json", "motionwave show clip 5",
                        "motionwave show composition 1"});
  commands.push_back({shower, [&context, show_kind, show_id] { return show(context, *show_kind, *show_id); }});

  auto words = std::make_shared<std::vector<std::string>>();
  CLI::App* searcher = app.add_subcommand("search", "Full-text search over dances and takes");
  searcher->add_option("text", *words, "Words that must all occur; a trailing * matches a prefix")->required();
  set_examples(
      searcher,
      {"motionwave search pirouette", "motionwave search \"CMU subject\" modern", "motionwave search pirou* --json"},
      "Searches titles, genres, choreographers, traditions, notes, tags, performers, places, file names and\n"
      "licences. Takes whose own text holds the words come first, then dances, then the takes that have them\n"
      "from their dance.");
  commands.push_back({searcher, [&context, words] { return search(context, *words); }});
}

}  // namespace mw::cli
