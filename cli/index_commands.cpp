// `motionwave index build` and `motionwave index status`: the pose index beside the library file.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/context.h"
#include "cli/progress.h"
#include "index/pose_index_store.h"
#include "workflow/pose_library_view.h"

namespace mw::cli {

namespace {

struct BuildOptions {
  std::string algorithm = std::string(pose_index_algorithm_name(PoseIndexParams{}.algorithm));
  int trees = PoseIndexParams{}.kdtree_trees;
  int branching = PoseIndexParams{}.kmeans_branching;
  int checks = PoseIndexParams{}.checks;
};

std::string megabytes(uintmax_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}

std::string parameters_text(const PoseIndexInfo& info) {
  const PoseIndexParams& p = info.params;
  switch (p.algorithm) {
    case PoseIndexAlgorithm::Kdtree:
      return "kdtree, " + std::to_string(p.kdtree_trees) + " trees, " + std::to_string(p.checks) + " checks";
    case PoseIndexAlgorithm::Kmeans:
      return "kmeans, branching " + std::to_string(p.kmeans_branching) + ", " + std::to_string(p.checks) + " checks";
    case PoseIndexAlgorithm::Autotuned:
      return "autotuned: " + info.tuned;
    case PoseIndexAlgorithm::Linear:
      return "linear scan";
  }
  return "";
}

nlohmann::ordered_json parameters_json(const PoseIndexInfo& info) {
  const PoseIndexParams& p = info.params;
  nlohmann::ordered_json parameters = {{"checks", p.checks}};
  if (p.algorithm == PoseIndexAlgorithm::Kdtree) parameters["trees"] = p.kdtree_trees;
  if (p.algorithm == PoseIndexAlgorithm::Kmeans) {
    parameters["branching"] = p.kmeans_branching;
    parameters["iterations"] = p.kmeans_iterations;
  }
  if (p.algorithm == PoseIndexAlgorithm::Autotuned) {
    parameters["target_precision"] = p.autotuned_target_precision;
    parameters["tuned"] = info.tuned;
  }
  return parameters;
}

nlohmann::ordered_json skipped_json(const PoseIndexInfo& info) {
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  for (const PoseSkippedTake& take : info.source.skipped_takes) {
    skipped.push_back({{"take", take.take_id}, {"name", take.name}, {"reason", take.reason}});
  }
  return skipped;
}

void print_skipped(const Context& context, const PoseIndexInfo& info) {
  for (const PoseSkippedTake& take : info.source.skipped_takes) {
    *context.err << "motionwave: left out take " << take.take_id << " (" << take.name << "): " << take.reason << '\n';
  }
}

// The library's view for the pose index, opened read-only; nullopt (and said why) when it cannot be read.
// The library, opened read-only, with its pose view; the view reads motions from `library`, which must outlive it.
std::optional<PoseLibraryView> open_pose_view(const Context& context, std::optional<Library>& library) {
  library = context.open_library(OpenMode::ReadOnly);
  if (!library) return std::nullopt;
  auto view = workflow::pose_library_view(*library);
  if (!view) {
    context.error(view.error().message);
    return std::nullopt;
  }
  return std::move(*view);
}

void print_built(const Context& context, const PoseIndexInfo& info, const std::filesystem::path& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  print_skipped(context, info);
  if (context.json) {
    context.print_json({{"path", path.string()},
                        {"library", info.source.library_path},
                        {"generation", info.source.library_generation},
                        {"frames", info.row_count},
                        {"takes", info.takes.size()},
                        {"features", info.feature_count},
                        {"algorithm", pose_index_algorithm_name(info.params.algorithm)},
                        {"parameters", parameters_json(info)},
                        {"build_s", info.build_s},
                        {"size_bytes", size},
                        {"skipped", skipped_json(info)}});
    return;
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f s", info.build_s);
  *context.out << "Built the pose index: " << info.row_count << " frames of " << info.takes.size() << " take"
               << (info.takes.size() == 1 ? "" : "s") << ", " << info.feature_count << " features ("
               << parameters_text(info) << ") in " << seconds << '\n'
               << "Saved " << path.string() << " (" << megabytes(size) << ") for library generation "
               << info.source.library_generation << '\n';
  if (!info.source.skipped_takes.empty()) {
    *context.out << info.source.skipped_takes.size() << " take" << (info.source.skipped_takes.size() == 1 ? "" : "s")
                 << " left out (see above)\n";
  }
}

int run_build(const Context& context, const BuildOptions& options) {
  auto algorithm = parse_pose_index_algorithm(options.algorithm);
  if (!algorithm) {
    context.error("index build: " + algorithm.error().message);
    return kExitUsage;
  }
  PoseIndexBuildOptions build;
  build.params.algorithm = *algorithm;
  build.params.kdtree_trees = options.trees;
  build.params.kmeans_branching = options.branching;
  build.params.checks = options.checks;
  if (auto valid = check_pose_index_params(build.params); !valid) {
    context.error("index build: " + valid.error().message);
    return kExitUsage;
  }
  std::optional<Library> library;
  const std::optional<PoseLibraryView> view = open_pose_view(context, library);
  if (!view) return kExitFailure;
  Progress progress("Indexing", view->takes.size());
  build.progress = [&progress](size_t done, size_t, const std::string& name) { progress.update(done, name); };
  auto index = pose_index_build(*view, build);
  progress.finish();
  if (!index) {
    context.error("index build: " + index.error().message);
    return kExitFailure;
  }
  const std::filesystem::path path = pose_index_path_for(view->library_path);
  if (auto saved = index->save(path); !saved) {
    context.error(saved.error().message);
    return kExitFailure;
  }
  print_built(context, index->info(), path);
  return kExitOk;
}

int run_status(const Context& context) {
  std::optional<Library> library;
  const std::optional<PoseLibraryView> view = open_pose_view(context, library);
  if (!view) return kExitFailure;
  const PoseIndexStatus status = pose_index_status(*view);
  const bool current = status.state == PoseIndexState::Current;
  if (context.json) {
    nlohmann::ordered_json document = {{"path", status.path.string()},
                                       {"exists", status.state != PoseIndexState::Missing},
                                       {"state", pose_index_state_name(status.state)},
                                       {"stale", !current},
                                       {"reason", status.reason}};
    document["library_generation"] = view->generation;
    if (status.info) {
      const PoseIndexInfo& info = *status.info;
      document["built_for_generation"] = info.source.library_generation;
      document["frames"] = info.row_count;
      document["takes"] = info.takes.size();
      document["features"] = info.feature_count;
      document["algorithm"] = pose_index_algorithm_name(info.params.algorithm);
      document["parameters"] = parameters_json(info);
      document["built_at"] = info.built_at;
      document["skipped"] = skipped_json(info);
    } else {
      document["built_for_generation"] = nullptr;
      document["frames"] = 0;
      document["takes"] = 0;
      document["features"] = 0;
    }
    document["size_bytes"] = status.size_bytes;
    context.print_json(document);
    return kExitOk;
  }
  std::ostream& out = *context.out;
  out << "Pose index: " << status.path.string();
  if (status.state == PoseIndexState::Missing) {
    out << " (none yet: 'motionwave index build' makes it, or the first query)\n";
    return kExitOk;
  }
  out << " (" << megabytes(status.size_bytes) << ")\n";
  if (status.info) {
    const PoseIndexInfo& info = *status.info;
    out << "frames: " << info.row_count << ", takes: " << info.takes.size() << ", features: " << info.feature_count
        << ", " << parameters_text(info) << '\n';
    for (const PoseSkippedTake& take : info.source.skipped_takes) {
      out << "left out: take " << take.take_id << " (" << take.name << "): " << take.reason << '\n';
    }
    out << "built for generation " << info.source.library_generation << " at " << info.built_at
        << "; the library is at generation " << view->generation << '\n';
  }
  out << "state: " << pose_index_state_name(status.state) << (current ? "" : " (" + status.reason + ")") << '\n';
  return kExitOk;
}

}  // namespace

void add_index_commands(CLI::App& app, Context& context, Commands& commands) {
  CLI::App* index = app.add_subcommand("index", "Build the pose index beside the library, or show its state");
  index->require_subcommand(1);
  index->footer(
      "Examples:\n"
      "  motionwave index build\n"
      "  motionwave index status --json");

  auto options = std::make_shared<BuildOptions>();
  CLI::App* build = index->add_subcommand("build", "Compute every take's pose features and build the FLANN index");
  build->add_option("--algorithm", options->algorithm, "kdtree, kmeans, autotuned or linear")
      ->check(CLI::IsMember({"kdtree", "kmeans", "autotuned", "linear"}))
      ->capture_default_str();
  build->add_option("--trees", options->trees, "kdtree: randomised trees")->capture_default_str();
  build->add_option("--branching", options->branching, "kmeans: children per node")->capture_default_str();
  build->add_option("--checks", options->checks, "Points FLANN examines per query (more: slower, nearer exact)")
      ->capture_default_str();
  build->footer(
      "Examples:\n"
      "  motionwave index build\n"
      "  motionwave index build --algorithm kmeans --branching 32 --checks 128\n"
      "  motionwave index build --json");
  commands.push_back({build, [&context, options] { return run_build(context, *options); }});

  CLI::App* status = index->add_subcommand("status", "Frames, takes, features, generation, staleness, size on disk");
  status->footer(
      "Examples:\n"
      "  motionwave index status\n"
      "  motionwave index status --json");
  commands.push_back({status, [&context] { return run_status(context); }});
}

}  // namespace mw::cli
