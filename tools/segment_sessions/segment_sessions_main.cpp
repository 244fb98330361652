// segment_sessions: the spliced segmentation set (issue 13) and the methods measured on it.
//
//   segment_sessions write --out DIR [--shared DIR] [--seed N]
//       the sessions as DIR/spliced_NN.bvh and their labels as DIR/spliced_sessions.segments.csv; --seed N draws
//       another set (session i from std::mt19937(N + i); the stored set is seed 13)
//   segment_sessions accuracy [--shared DIR | --sessions DIR] [--seed N] [--method M]... [--set NAME=VALUE]...
//   [--per-trial] [--sensitivity]
//       precision, recall and F1 per method (all three by default) over the spliced set and CMU 86_01, with the
//       method's defaults (and the settings given), the sessions composed again or read from what `write` made in DIR
//       (BVH, so a little less precise); with --sensitivity, F1 when each parameter moves by -20% and +20%
//
// Used by bench/segment_accuracy.sh; docs/segmentation.md has the figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/motion_file.h"
#include "tools/segment_sessions/accuracy.h"
#include "tools/segment_sessions/spliced_sessions.h"

namespace fs = std::filesystem;
using namespace mw;

namespace {

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "segment_sessions: %s\n", message.c_str());
  std::exit(1);
}

// The sessions as `write` left them in `dir` (BVH files and their labels), read rather than composed again.
std::vector<sessions::LabelledTake> written_takes(const fs::path& dir) {
  auto trials = read_trial_labels(dir / "spliced_sessions.segments.csv");
  if (!trials) fail(trials.error().message);
  std::vector<sessions::LabelledTake> takes;
  for (BoundaryLabels& labels : *trials) {
    auto parsed = read_skeleton_motion(dir / (labels.trial + ".bvh"));
    if (!parsed) fail(parsed.error().message);
    auto signals = body_signals(parsed->skeleton, parsed->motion);
    if (!signals) fail(labels.trial + ": " + signals.error().message);
    takes.push_back({labels.trial, std::move(*signals), std::move(labels)});
  }
  return takes;
}

std::vector<sessions::LabelledTake> spliced_takes(const fs::path& shared, const fs::path& written,
                                                  const sessions::SpliceSettings& settings) {
  if (!written.empty()) return written_takes(written);
  auto spliced = sessions::splice_sessions(shared, settings);
  if (!spliced) fail(spliced.error().message);
  std::vector<sessions::LabelledTake> takes;
  for (sessions::SplicedSession& session : *spliced) {
    auto signals = body_signals(session.skeleton, session.motion);
    if (!signals) fail(session.name + ": " + signals.error().message);
    takes.push_back({session.name, std::move(*signals), std::move(session.labels)});
  }
  return takes;
}

std::vector<sessions::LabelledTake> cmu86_takes() {
  const fs::path data = fs::path(MW_SOURCE_DIR) / "data/amc/cmu86";
  auto parsed = read_skeleton_motion(data / "86_01.amc");
  if (!parsed) fail(parsed.error().message);
  auto labels = read_boundary_labels(data / "86_01.segments.csv");
  if (!labels) fail(labels.error().message);
  auto signals = body_signals(parsed->skeleton, parsed->motion);
  if (!signals) fail(signals.error().message);
  return {{"86_01", std::move(*signals), std::move(*labels)}};
}

int write_sessions(const fs::path& shared, const fs::path& out, const sessions::SpliceSettings& settings) {
  auto spliced = sessions::splice_sessions(shared, settings);
  if (!spliced) fail(spliced.error().message);
  fs::create_directories(out);
  for (const sessions::SplicedSession& session : *spliced) {
    std::ofstream file(out / (session.name + ".bvh"), std::ios::binary);
    file << write_bvh(session.skeleton, session.motion);
    if (!file) fail("cannot write " + (out / (session.name + ".bvh")).string());
  }
  std::ofstream labels(out / "spliced_sessions.segments.csv", std::ios::binary);
  labels << sessions::write_session_labels(*spliced);
  if (!labels) fail("cannot write the labels in " + out.string());
  std::printf("%zu sessions and spliced_sessions.segments.csv in %s\n", spliced->size(), out.c_str());
  return 0;
}

double f1_of(const std::vector<sessions::LabelledTake>& takes, const SegmentOptions& options) {
  auto totals = sessions::evaluate_takes(takes, options);
  if (!totals) fail(totals.error().message);
  return totals->f1;
}

void print_totals(const char* set, SegmentMethod method, const EvaluationTotals& t) {
  std::printf("%-8s %-14s %3d trials %4d labelled %4d detected %4d hits  P %.3f  R %.3f  F1 %.3f\n",
              std::string(segment_method_name(method)).c_str(), set, t.trials, t.labelled, t.detected, t.hits,
              t.precision, t.recall, t.f1);
}

void sensitivity(const SegmentOptions& defaults, const std::vector<sessions::LabelledTake>& spliced,
                 const std::vector<sessions::LabelledTake>& cmu86) {
  const SegmentMethod method = defaults.method;
  const double base_spliced = f1_of(spliced, defaults);
  const double base_86 = f1_of(cmu86, defaults);
  std::printf("\nsensitivity of %s (F1 spliced / 86_01; defaults %.3f / %.3f)\n",
              std::string(segment_method_name(method)).c_str(), base_spliced, base_86);
  std::printf(
      "| parameter | default | -20%% | F1 spliced | F1 86_01 | +20%% | F1 spliced | F1 86_01 | largest change |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const sessions::SegmentParameter& parameter : sessions::method_parameters(method)) {
    const double value = parameter.get(defaults);
    std::printf("| %s | %.4g", parameter.name.c_str(), value);
    double largest = 0.0;
    for (double factor : {0.8, 1.2}) {
      SegmentOptions options = defaults;
      parameter.set(options, value * factor);
      if (!check_segment_options(options)) {
        std::printf(" | %.4g | (out of range) |", value * factor);
        continue;
      }
      const double a = f1_of(spliced, options);
      const double b = f1_of(cmu86, options);
      largest = std::max({largest, std::abs(a - base_spliced), std::abs(b - base_86)});
      std::printf(" | %.4g | %.3f | %.3f", value * factor, a, b);
    }
    std::printf(" | %.3f |\n", largest);
  }
}

// The method's defaults with "name=value" settings applied.
SegmentOptions options_with(SegmentMethod method, const std::vector<std::string>& settings) {
  SegmentOptions options = default_segment_options(method);
  for (const std::string& setting : settings) {
    const size_t equals = setting.find('=');
    bool found = false;
    for (const sessions::SegmentParameter& parameter : sessions::method_parameters(method)) {
      if (equals != std::string::npos && setting.substr(0, equals) == parameter.name) {
        parameter.set(options, std::atof(setting.c_str() + equals + 1));
        found = true;
      }
    }
    if (!found) fail("--set " + setting + ": not a parameter of " + std::string(segment_method_name(method)));
  }
  return options;
}

int accuracy(const fs::path& shared, const fs::path& written, const sessions::SpliceSettings& splice, bool per_trial,
             bool with_sensitivity, const std::vector<SegmentMethod>& methods,
             const std::vector<std::string>& settings) {
  const auto spliced = spliced_takes(shared, written, splice);
  const auto cmu86 = cmu86_takes();
  for (SegmentMethod method : methods) {
    for (const auto* set : {&spliced, &cmu86}) {
      std::vector<BoundaryEvaluation> trials;
      auto totals = sessions::evaluate_takes(*set, options_with(method, settings), &trials);
      if (!totals) fail(totals.error().message);
      print_totals(set == &spliced ? "spliced" : "86_01", method, *totals);
      if (!per_trial) continue;
      for (size_t i = 0; i < trials.size(); ++i) {
        std::printf("    %-12s %2d labelled %2d detected %2d hits  F1 %.3f  missed", (*set)[i].name.c_str(),
                    trials[i].labelled, trials[i].detected, trials[i].hits, trials[i].f1);
        for (const BoundaryMatch& m : trials[i].matches) {
          if (!m.detected_frame) std::printf(" %d", m.label_frame);
        }
        std::printf("  false");
        for (int f : trials[i].false_positives) std::printf(" %d", f);
        std::printf("\n");
      }
    }
  }
  if (with_sensitivity) {
    for (SegmentMethod method : methods) sensitivity(options_with(method, settings), spliced, cmu86);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || (std::strcmp(argv[1], "write") != 0 && std::strcmp(argv[1], "accuracy") != 0)) {
    std::printf(
        "usage: segment_sessions write --out DIR [--shared DIR] [--seed N]\n"
        "       segment_sessions accuracy [--shared DIR | --sessions DIR] [--seed N] [--method M]... "
        "[--set NAME=VALUE]...\n"
        "                                  [--per-trial] [--sensitivity]\n");
    return argc < 2 ? 2 : (std::strcmp(argv[1], "--help") == 0 ? 0 : 2);
  }
  const std::string command = argv[1];
  fs::path shared = sessions::shared_data_beside(MW_SOURCE_DIR);
  fs::path out;
  fs::path written;  // --sessions DIR: what `write` made
  bool per_trial = false;
  bool with_sensitivity = false;
  std::vector<SegmentMethod> methods;
  std::vector<std::string> settings;
  sessions::SpliceSettings splice;
  bool seeded = false;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--method" && i + 1 < argc) {
      const auto method = parse_segment_method(argv[++i]);
      if (!method) fail(std::string("unknown method ") + argv[i]);
      methods.push_back(*method);
      continue;
    }
    if (arg == "--seed" && i + 1 < argc) {
      char* end = nullptr;
      const unsigned long seed = std::strtoul(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0') fail(std::string("--seed ") + argv[i] + ": not a whole number");
      splice.seed = static_cast<uint32_t>(seed);
      seeded = true;
      continue;
    }
    if (arg == "--set" && i + 1 < argc) {
      settings.push_back(argv[++i]);
      continue;
    }
    if ((arg == "--shared" || arg == "--out" || arg == "--sessions") && i + 1 < argc) {
      (arg == "--shared" ? shared : arg == "--out" ? out : written) = argv[++i];
    } else if (arg == "--per-trial") {
      per_trial = true;
    } else if (arg == "--sensitivity") {
      with_sensitivity = true;
    } else {
      std::fprintf(stderr, "segment_sessions: unknown argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  if (seeded && !written.empty()) fail("--seed draws sessions; --sessions DIR reads written ones: give one");
  if (!fs::is_directory(shared / "bvh/bandai-dataset1")) fail("no Bandai takes under " + shared.string());
  if (command == "write") {
    if (out.empty()) fail("write needs --out DIR");
    return write_sessions(shared, out, splice);
  }
  if (methods.empty()) methods = {SegmentMethod::Energy, SegmentMethod::Ppca, SegmentMethod::Partition};
  return accuracy(shared, written, splice, per_trial, with_sensitivity, methods, settings);
}
