// `motionwave compose REF REF ...`, `motionwave compose --recipe FILE`, `motionwave compose next REF`.
// The algorithms are in compose/; this file resolves references, calls them and prints.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "compose/composition.h"
#include "compose/recipe.h"
#include "compose/seam_quality.h"
#include "compose/seam_report.h"
#include "laban/native_json.h"
#include "laban/score_file.h"
#include "laban/splice.h"
#include "workflow/composition.h"
#include "workflow/json_records.h"
#include "workflow/motion_credit.h"
#include "workflow/motion_encoding.h"
#include "workflow/next_clips.h"

namespace mw::cli {
namespace {

struct ComposeOptions {
  std::vector<std::string> refs;
  // The defaults are JoinSettings' own, as in recipes and the viewer.
  std::string policy{policy_name(JoinSettings{}.policy)};
  int frames = JoinSettings{}.transition_frames;
  std::string join{join_mode_name(JoinSettings{}.join)};
  double search_window_s = JoinSettings{}.search_window_s;
  std::string root_motion{root_motion_name(JoinSettings{}.root_motion)};
  std::string blend{blend_name(JoinSettings{}.blend)};
  std::string feet{feet_policy_name(JoinSettings{}.feet)};
  std::filesystem::path out;
  std::filesystem::path score_out;
  std::string save;
  std::filesystem::path recipe;
  std::optional<workflow::StoredRecipe> stored;  // a composition's recipe from the library (export composition)
  bool report = false;
  bool force = false;  // --force: replace existing --out and --score-out files
  workflow::MotionEncoding
      encoding;  // how --out is written (export composition may ask for GLB or the standard skeleton)
};

struct NextOptions {
  std::string ref;
  int k = 5;
};

// Opens the library the first time a reference needs it.
class LibrarySource {
 public:
  explicit LibrarySource(const Context& context) : context_(context) {}

  Library* get() {
    if (!library_) {
      library_ = context_.open_library(OpenMode::ReadOnly);
      if (!library_) return nullptr;
    }
    return &*library_;
  }
  workflow::LibraryAccess access() {
    return [this]() -> const Library* { return get(); };
  }

 private:
  const Context& context_;
  std::optional<Library> library_;
};

Result<JoinSettings> join_settings(const ComposeOptions& options) {
  JoinSettings settings;
  MW_ASSIGN_OR_RETURN(settings.policy, parse_policy(options.policy));
  settings.transition_frames = options.frames;
  MW_ASSIGN_OR_RETURN(settings.join, parse_join_mode(options.join));
  settings.search_window_s = options.search_window_s;
  MW_ASSIGN_OR_RETURN(settings.root_motion, parse_root_motion(options.root_motion));
  MW_ASSIGN_OR_RETURN(settings.blend, parse_blend(options.blend));
  MW_ASSIGN_OR_RETURN(settings.feet, parse_feet_policy(options.feet));
  MW_TRY(check_join_settings(settings));
  return settings;
}

// The join modes a command line may ask for: "fixed" belongs to recipes, which give its frames.
std::vector<std::string> command_join_names() {
  std::vector<std::string> names = join_mode_names();
  names.erase(std::remove(names.begin(), names.end(), join_mode_name(JoinMode::Fixed)), names.end());
  return names;
}

// The recipe the command line asks for: a stored composition's, a recipe file, or REF REF ... with the join
// options (each reference joined to the one before with the same settings). Prints the error and sets `status` on
// failure.
std::optional<Recipe> requested_recipe(const Context& context, const ComposeOptions& options, int& status) {
  status = kExitUsage;
  if (options.stored) return options.stored->recipe;
  if (!options.recipe.empty()) {
    if (!options.refs.empty()) {
      context.error("compose: give either REF REF ... or --recipe FILE, not both");
      return std::nullopt;
    }
    status = kExitFailure;
    auto text = read_file_bytes(options.recipe, kMaxTextFileBytes);
    auto read = text ? read_recipe(*text, options.recipe.string()) : Result<Recipe>(text.error());
    if (!read) {
      context.error(read.error().message);
      return std::nullopt;
    }
    return std::move(*read);
  }
  if (options.refs.size() < 2) {
    context.error(
        "compose: needs two or more references, REF REF ... (or --recipe FILE); see 'motionwave help "
        "compose'");
    return std::nullopt;
  }
  auto settings = join_settings(options);
  if (!settings) {
    context.error("compose: " + settings.error().message);
    return std::nullopt;
  }
  return workflow::recipe_of_refs(options.refs, *settings);
}

// --out and --score-out, opened and written but not yet published (cli/output_file.h). Prints the error and
// returns nullopt on failure.
std::optional<std::vector<OutputFile>> prepare_outputs(const Context& context, const ComposeOptions& options,
                                                       const Composition& composition,
                                                       const std::vector<int64_t>& credit_takes,
                                                       std::string& body_credit) {
  std::vector<OutputFile> outputs;
  auto prepare = [&](const std::filesystem::path& path, const std::string& bytes) -> bool {
    auto output = OutputFile::open(context, path, options.force);
    Status written = output ? output->write(bytes) : Status(output.error());
    if (!written) {
      context.error(written.error().message);
      return false;
    }
    outputs.push_back(std::move(*output));
    return true;
  };
  if (!options.out.empty()) {
    std::optional<Library> body_library;
    if (options.encoding.format == "glb") {
      body_library = context.open_library(OpenMode::ReadOnly);
      if (!body_library) return std::nullopt;
    }
    workflow::MotionEncoding encoding = options.encoding;
    if (body_library) encoding.credit_takes = credit_takes;
    auto encoded =
        workflow::encode_motion(body_library ? &*body_library : nullptr, composition.skeleton, composition.motion,
                                encoding, options.stored ? options.stored->label : "composition");
    if (!encoded) {
      context.error(encoded.error().message);
      return std::nullopt;
    }
    if (!prepare(options.out, encoded->bytes)) return std::nullopt;
    body_credit = encoded->body_credit;
  }
  if (!options.score_out.empty() && !prepare(options.score_out, write_native_json(*composition.score))) {
    return std::nullopt;
  }
  return outputs;
}

// Stores the recipe with --save. Prints the error and sets `status` on failure; nullopt without --save.
std::optional<int64_t> save_recipe(const Context& context, const ComposeOptions& options, const Recipe& recipe,
                                   const Composition& composition, int& status) {
  status = kExitOk;
  if (options.save.empty()) return std::nullopt;
  // Only library references can be reproduced later: a file may change or vanish.
  for (const RecipeStep& step : recipe.steps) {
    if (!workflow::is_library_ref(step.ref)) {
      context.error("compose --save: '" + step.ref + "' is a file; import it and refer to it as take:ID");
      status = kExitUsage;
      return std::nullopt;
    }
  }
  status = kExitFailure;
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return std::nullopt;
  auto id = workflow::save_composed_recipe(*library, options.save, recipe, composition);
  if (!id) {
    context.error(id.error().message);
    return std::nullopt;
  }
  status = kExitOk;
  return *id;
}

void print_compose_json(const Context& context, const ComposeOptions& options, const Recipe& recipe,
                        const workflow::ComposedRecipe& composed, const std::vector<SeamQuality>& seams,
                        std::optional<int64_t> saved) {
  const Composition& composition = composed.composition;
  nlohmann::ordered_json document;
  if (options.recipe.empty() && !options.stored && options.refs.size() == 2) {
    document = to_json(composition.joins.front());
    document.erase("clip");
    document.erase("pairs_evaluated");
    document["output_frames"] = composition.motion.frame_count;
    auto transition = document["transition"];
    document.erase("transition");
    document["transition"] = transition;
    if (options.report) document["seam"] = to_json(seams.front());
  } else {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (size_t k = 0; k < composition.joins.size(); ++k) {
      nlohmann::ordered_json join = to_json(composition.joins[k]);
      if (options.report) join["seam"] = to_json(seams[k]);
      list.push_back(std::move(join));
    }
    document["clips"] = composed.clips.size();
    document["joins"] = std::move(list);
    document["output_frames"] = composition.motion.frame_count;
    document["pinned_recipe"] = nlohmann::ordered_json::parse(write_recipe(pin_recipe(recipe, composition)));
  }
  document["frame_rate"] = composition.motion.frame_rate;
  if (composition.score) document["score_symbols"] = composition.score->symbols.size();
  if (!options.out.empty()) document["out"] = options.out.string();
  if (!options.score_out.empty()) document["score_out"] = options.score_out.string();
  if (!composed.retarget_note.empty()) document["retargeted"] = composed.retarget_note;
  document["warnings"] = composition.warnings;
  if (saved) document["composition"] = *saved;
  context.print_json(document);
}

void print_compose_text(const Context& context, const ComposeOptions& options, const Composition& composition,
                        const std::vector<SeamQuality>& seams, std::optional<int64_t> saved) {
  const bool data_on_stdout = options.out == "-" || options.score_out == "-";
  std::ostream& out = data_on_stdout ? *context.err : *context.out;
  for (size_t k = 0; k < composition.joins.size(); ++k) {
    const JoinReport& join = composition.joins[k];
    char line[512];
    std::snprintf(line, sizeof line,
                  "join %zu: %s policy, %d frames: A frame %d -> %s frame %d; yaw %.4f rad, dx %.3f m, dz %.3f m; "
                  "cost %.6g closed form, %.6g refined\n",
                  k + 1, std::string(policy_name(join.layout.policy)).c_str(), join.layout.transition_frames,
                  join.join.a_frame, join.b_name.c_str(), join.join.b_frame, join.b_alignment.yaw_rad,
                  join.b_alignment.dx_m, join.b_alignment.dz_m, join.window_alignment.cost_closed_form,
                  join.window_alignment.cost_refined);
    out << line;
    if (options.report) {
      const SeamQuality& s = seams[k];
      std::snprintf(line, sizeof line,
                    "  seam: velocity jump %.3f m/s (sources p95 %.3f, ratio %.2f), foot sliding %.4f m "
                    "(sources %.4f m), root spin %.2g rad, joint acceleration peak %.1f rad/s^2 (sources p95 %.1f)\n",
                    s.velocity_jump_m_s, s.source_velocity_jump_m_s, s.velocity_jump_ratio, s.foot_sliding_m,
                    s.source_foot_sliding_m, s.root_spin_rad, s.joint_acceleration_peak_rad_s2,
                    s.source_joint_acceleration_rad_s2);
      out << line;
      const std::vector<std::string> misses = seam_target_misses(s);
      if (!misses.empty()) {
        std::string joined;
        for (const std::string& miss : misses) joined += (joined.empty() ? "" : ", ") + miss;
        out << "  over the seam targets (docs/composition.md): " << joined << '\n';
      }
    }
  }
  out << composition.motion.frame_count << " frames at " << composition.motion.frame_rate << " fps";
  if (!options.out.empty()) out << ", written to " << options.out.string();
  if (!options.score_out.empty()) out << ", score to " << options.score_out.string();
  if (saved) out << "; saved as composition " << *saved << " (" << options.save << ")";
  out << '\n';
  for (const std::string& warning : composition.warnings) *context.err << "motionwave: warning: " << warning << '\n';
}

// The takes the composition's motion comes from (its pins when stored, else its library references), with a
// warning for each pair of licences that cannot both hold for it (workflow/motion_credit.h).
std::vector<int64_t> credit_takes_of(const Context& context, const ComposeOptions& options, const Recipe& recipe,
                                     LibrarySource& source) {
  std::vector<int64_t> takes;
  if (options.stored) {
    for (const CompositionSource& pin : options.stored->pins) takes.push_back(pin.take_id);
  }
  const bool uses_library = std::any_of(recipe.steps.begin(), recipe.steps.end(), [](const RecipeStep& step) {
    return step.ref.starts_with("clip:") || step.ref.starts_with("take:");
  });
  const Library* library = uses_library || !takes.empty() ? source.get() : nullptr;
  if (!library) return takes;
  if (takes.empty()) {
    auto ids = workflow::recipe_take_ids(*library, recipe);
    if (!ids) return takes;
    takes = std::move(*ids);
  }
  if (auto credit = workflow::credit_of_takes(*library, takes)) {
    for (const std::string& conflict : workflow::licence_conflicts(*credit)) {
      *context.err << "motionwave: warning: licences: " << conflict << '\n';
    }
  }
  return takes;
}

int run_compose(const Context& context, const ComposeOptions& options) {
  int status = kExitOk;
  std::optional<Recipe> recipe = requested_recipe(context, options, status);
  if (!recipe) return status;
  // Saved under a name, the score is titled with it now, as `export composition` titles it later.
  if (recipe->title.empty() && !options.save.empty()) recipe->title = options.save;
  LibrarySource source(context);
  // A stored composition is made again from its pins (what it read), or refused by name.
  const Library* stored_library = options.stored ? source.get() : nullptr;
  if (options.stored && !stored_library) return kExitFailure;
  auto composed = options.stored ? workflow::replay_composition(*stored_library, *options.stored)
                                 : workflow::compose_recipe(*recipe, source.access());
  if (!composed) {
    context.error(composed.error().message);
    return kExitFailure;
  }
  // Sources of different rigs were retargeted onto the standard skeleton first; the user is told.
  if (!composed->retarget_note.empty()) *context.err << "motionwave: note: " << composed->retarget_note << '\n';
  const Composition& composition = composed->composition;
  // Outputs are opened and written before the library changes, and published after: a refused path or a
  // missing folder fails with the library as it was (cli/output_file.h).
  if (!options.score_out.empty() && !composition.score) {
    context.error("compose: no score could be made (see the warnings); --score-out not written");
    return kExitFailure;
  }
  if (options.out == "-" && options.score_out == "-") {
    context.error("compose: --out - and --score-out - cannot both be standard output");
    return kExitUsage;
  }
  std::string body_credit;
  const std::vector<int64_t> credit_takes = credit_takes_of(context, options, *recipe, source);
  auto outputs = prepare_outputs(context, options, composition, credit_takes, body_credit);
  if (!outputs) return kExitFailure;
  const std::optional<int64_t> saved = save_recipe(context, options, *recipe, composition, status);
  if (status != kExitOk) return status;
  for (OutputFile& output : *outputs) {
    if (Status committed = output.commit(); !committed) {
      context.error((saved ? "saved as composition " + std::to_string(*saved) + ", but " : std::string()) +
                    committed.error().message);
      return kExitFailure;
    }
  }
  if (!body_credit.empty()) *context.err << "motionwave: credit: " << body_credit << '\n';
  const std::vector<SeamQuality> seams =
      options.report ? workflow::measure_composition_seams(*composed) : std::vector<SeamQuality>();
  if (context.json) {
    print_compose_json(context, options, *recipe, *composed, seams, saved);
  } else {
    print_compose_text(context, options, composition, seams, saved);
  }
  return kExitOk;
}

void print_next(const Context& context, const std::string& ref, const workflow::NextClips& next) {
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const workflow::RankedClip& r : next.ranked) {
      list.push_back({{"ref", r.ref},
                      {"take", r.take_id},
                      {"label", r.label},
                      {"retargeted", r.retargeted},
                      {"join", {{"a_frame", r.candidate.join.a_frame}, {"b_frame", r.candidate.join.b_frame}}},
                      {"distance_m2", r.candidate.end_poses.distance_m2},
                      {"yaw_rad", r.candidate.end_poses.alignment.yaw_rad}});
    }
    context.print_json({{"ref", ref}, {"next", list}, {"skipped", next.skipped}});
    return;
  }
  std::ostream& out = *context.out;
  out << "  rank  ref              take  a_frame  b_frame  distance (m^2)  label\n";
  int retargeted = 0;
  for (size_t k = 0; k < next.ranked.size(); ++k) {
    const workflow::RankedClip& r = next.ranked[k];
    char line[256];
    std::snprintf(line, sizeof line, "  %4zu  %-16.16s %4lld  %7d  %7d  %-14.6g  ", k + 1, r.ref.c_str(),
                  static_cast<long long>(r.take_id), r.candidate.join.a_frame, r.candidate.join.b_frame,
                  r.candidate.end_poses.distance_m2);
    out << line << r.label << (r.retargeted ? " (retargeted)" : "") << '\n';
    retargeted += r.retargeted ? 1 : 0;
  }
  out << next.ranked.size() << " candidate" << (next.ranked.size() == 1 ? "" : "s");
  if (retargeted > 0) out << ", " << retargeted << " of another skeleton (compared on the standard skeleton)";
  if (next.skipped > 0) out << " (" << next.skipped << " too short left out)";
  out << '\n';
}

int run_next(const Context& context, const NextOptions& options, const ComposeOptions& compose_options) {
  if (options.k < 1) {
    context.error("compose next: -k must be >= 1");
    return kExitUsage;
  }
  LibrarySource source(context);
  auto a = workflow::resolve_clip_source(options.ref, source.access());
  if (!a) {
    context.error(a.error().message);
    return kExitFailure;
  }
  const Library* library = source.get();
  if (!library) return kExitFailure;
  auto next = workflow::rank_next_clips(*a, options.ref, *library, *join_settings(compose_options), options.k);
  if (!next) {
    context.error(next.error().message);
    return kExitFailure;
  }
  print_next(context, options.ref, *next);
  return kExitOk;
}

}  // namespace

int export_composition(const Context& context, int64_t composition_id, const std::filesystem::path& out,
                       const std::filesystem::path& score_out, bool force, const workflow::MotionEncoding& encoding) {
  ComposeOptions options;
  {
    auto library = context.open_library(OpenMode::ReadOnly);
    if (!library) return kExitFailure;
    auto stored = workflow::load_composition_recipe(*library, composition_id);
    if (!stored) {
      context.error(stored.error().message);
      return kExitFailure;
    }
    options.stored = std::move(*stored);
  }
  options.out = out;
  options.score_out = score_out;
  options.force = force;
  options.encoding = encoding;
  return run_compose(context, options);
}

void add_compose_commands(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ComposeOptions>();
  auto next_options = std::make_shared<NextOptions>();
  CLI::App* composer =
      app.add_subcommand("compose", "Join two or more clips (or a recipe of clips) into one dance, in order");
  composer->add_option("refs", options->refs, "REF REF ...: clip:ID, take:ID, take:ID:BEGIN-END or a motion file")
      ->expected(0, -1);
  composer->add_option("--policy", options->policy, "Interpolation policy: add, front or back (paper, section 6.4)")
      ->check(CLI::IsMember(policy_names()))
      ->capture_default_str();
  composer->add_option("--frames", options->frames, "Interpolation frames H (default: a quarter of a second)")
      ->check(CLI::Range(0, kMaxTransitionFrames));
  composer->add_option("--join", options->join, "best (search the transition) or end (A's end to B's start)")
      ->check(CLI::IsMember(command_join_names()))
      ->capture_default_str();
  composer
      ->add_option("--search-window", options->search_window_s,
                   "Seconds at A's end and B's start searched for the transition")
      ->capture_default_str();
  composer
      ->add_option("--root-motion", options->root_motion,
                   "hold (the paper), carry the root's travel, or auto (hold with --blend linear, else carry)")
      ->check(CLI::IsMember(root_motion_names()))
      ->capture_default_str();
  composer
      ->add_option("--blend", options->blend,
                   "Transition curve: linear (the paper), hermite (velocity-continuous) or inertial (Bollo 2018)")
      ->check(CLI::IsMember(blend_names()))
      ->capture_default_str();
  composer->add_option("--feet", options->feet, "keep feet planted at both end poses in place (two-bone IK), or free")
      ->check(CLI::IsMember(feet_policy_names()))
      ->capture_default_str();
  composer->add_option("--out,-o", options->out, "Write the composed motion as BVH (- for standard output)")
      ->type_name("FILE.bvh");
  add_force_flag(composer, options->force);
  composer->add_option("--score-out", options->score_out, "Write the spliced score (native JSON)")
      ->type_name("FILE.json");
  composer
      ->add_option("--save", options->save, "Store the recipe, with its joins pinned, as a composition in the library")
      ->type_name("NAME");
  composer->add_option("--recipe", options->recipe, "Compose a recipe of clips (docs/composition.md)")
      ->type_name("FILE.json");
  composer->add_flag("--report", options->report, "Measure seam quality: velocity jump, foot sliding, root spin");
  composer->footer(
      "Examples:\n"
      "  motionwave compose clip:3 clip:7 --out dance.bvh --score-out dance.json\n"
      "  motionwave compose clip:3 clip:7 clip:12 clip:4 --policy front --save \"four parts\"\n"
      "  motionwave compose data/bvh/cmu05/005_02.bvh data/bvh/cmu05/005_06.bvh --policy back --frames 20 --json\n"
      "  motionwave compose take:1:0-240 take:2 --join end --root-motion carry --report\n"
      "  motionwave compose a.bvh b.bvh --blend linear --feet free --report --json\n"
      "  motionwave compose --recipe phrase.json --out phrase.bvh\n"
      "  motionwave compose next clip:3 -k 5");

  CLI::App* next = composer->add_subcommand("next", "The best clips in the library to follow REF, with their costs");
  next->add_option("ref", next_options->ref, "clip:ID, take:ID, take:ID:BEGIN-END or a motion file")->required();
  next->add_option("-k", next_options->k, "How many to list")->capture_default_str();
  next->footer(
      "Examples:\n"
      "  motionwave compose next clip:3\n"
      "  motionwave compose next take:1:0-240 -k 10 --json");
  commands.push_back({next, [&context, next_options, options] { return run_next(context, *next_options, *options); }});
  commands.push_back({composer, [&context, options] { return run_compose(context, *options); }});
}

}  // namespace mw::cli
