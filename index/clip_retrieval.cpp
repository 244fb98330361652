#include "index/clip_retrieval.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>

#include "index/pose_feature_matrix.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

Result<std::string> read_content_label(const std::filesystem::path& json_path) {
  MW_ASSIGN_OR_RETURN(const std::string text, read_file_bytes(json_path));
  MW_TRY(check_json_depth(text, json_path.string()));
  const nlohmann::json labels = nlohmann::json::parse(text, nullptr, false);
  if (labels.is_discarded() || !labels.is_object() || !labels.contains("content") ||
      !labels["content"].is_number_integer()) {
    return Error{json_path.string() + ": expected a JSON object with an integer \"content\""};
  }
  return std::to_string(labels["content"].get<int64_t>());
}

// The other takes in order of their best match to `query`, one entry per take, those never matched last.
Result<std::vector<int>> rank_other_takes(const PoseIndex& index, int query, const ClipRetrievalConfig& config) {
  const PoseTakeRows& take = index.features().takes[query];
  const int columns = index.features().feature_count;
  const std::span<const float> phrase(index.features().row(take.first_row),
                                      static_cast<size_t>(take.frame_count) * columns);
  ClipQueryOptions options = config.clip;
  options.k = static_cast<int>(index.features().takes.size());
  options.exclude_take_id = take.take_id;
  options.one_per_take = true;
  MW_ASSIGN_OR_RETURN(const std::vector<ClipMatch> matches,
                      pose_index_query_clip(index, phrase, take.frame_rate, options));
  std::vector<int> ranked;
  for (const ClipMatch& match : matches) ranked.push_back(static_cast<int>(match.take_id));
  return ranked;
}

}  // namespace

Result<std::vector<LabelledTake>> read_labelled_takes(const std::filesystem::path& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return Error{folder.string() + ": not a folder"};
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<LabelledTake> takes;
  for (const auto& path : files) {
    MW_ASSIGN_OR_RETURN(std::string label, read_content_label(std::filesystem::path(path).replace_extension(".json")));
    MW_ASSIGN_OR_RETURN(ParsedMotion parsed, read_skeleton_motion(path));
    takes.push_back({path.filename().string(), std::move(label), std::move(parsed)});
  }
  return takes;
}

double retrieval_precision_at(const std::vector<bool>& ranked_relevant, int relevant_total, int k) {
  const int possible = std::min(k, relevant_total);
  if (possible <= 0) return 0.0;
  const int seen = std::min(k, static_cast<int>(ranked_relevant.size()));
  const auto hits = std::count(ranked_relevant.begin(), ranked_relevant.begin() + seen, true);
  return static_cast<double>(hits) / possible;
}

double retrieval_average_precision(const std::vector<bool>& ranked_relevant, int relevant_total) {
  if (relevant_total <= 0) return 0.0;
  double sum = 0.0;
  int hits = 0;
  for (size_t r = 0; r < ranked_relevant.size(); ++r) {
    if (!ranked_relevant[r]) continue;
    ++hits;
    sum += static_cast<double>(hits) / static_cast<double>(r + 1);
  }
  return sum / relevant_total;
}

Result<ClipRetrievalScores> evaluate_clip_retrieval(std::span<const LabelledTake> takes,
                                                    const ClipRetrievalConfig& config,
                                                    std::span<const std::string> query_labels) {
  PoseFeatureMatrix matrix;
  matrix.feature_count = pose_feature_count(config.features);
  std::map<std::string, int> label_counts;
  for (size_t t = 0; t < takes.size(); ++t) {
    const LabelledTake& take = takes[t];
    auto features = pose_features_compute(take.parsed.skeleton, take.parsed.motion, config.features);
    if (!features) return Error{take.name + ": " + features.error().message};
    MW_TRY(pose_feature_matrix_append(matrix, static_cast<int64_t>(t), take.name, take.parsed.motion.frame_rate,
                                      *features));
    ++label_counts[take.label];
  }
  MW_ASSIGN_OR_RETURN(const PoseIndex index, PoseIndex::build(std::move(matrix), {}, config.features, config.index));

  ClipRetrievalScores scores;
  double query_s = 0.0, cpu_s = 0.0;
  for (size_t q = 0; q < takes.size(); ++q) {
    const LabelledTake& take = takes[q];
    const int relevant = label_counts[take.label] - 1;
    if (relevant < 1) continue;
    if (!query_labels.empty() &&
        std::find(query_labels.begin(), query_labels.end(), take.label) == query_labels.end()) {
      continue;
    }
    const auto started = std::chrono::steady_clock::now();
    const std::clock_t cpu_started = std::clock();
    MW_ASSIGN_OR_RETURN(const std::vector<int> ranked, rank_other_takes(index, static_cast<int>(q), config));
    query_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    cpu_s += static_cast<double>(std::clock() - cpu_started) / CLOCKS_PER_SEC;
    std::vector<bool> flags;
    ClipRetrievalQuery scored;
    scored.name = take.name;
    scored.label = take.label;
    scored.relevant = relevant;
    for (const int other : ranked) {
      flags.push_back(takes[other].label == take.label);
      if (flags.back()) scored.relevant_ranks.push_back(static_cast<int>(flags.size()));
      if (scored.top.size() < 5) scored.top.push_back(takes[other].name);
    }
    for (size_t other = 0; other < takes.size(); ++other) {
      if (other == q || takes[other].label != take.label) continue;
      if (std::find(ranked.begin(), ranked.end(), static_cast<int>(other)) == ranked.end())
        scored.never_ranked.push_back(takes[other].name);
    }
    scored.precision_at_5 = retrieval_precision_at(flags, relevant, 5);
    scored.average_precision = retrieval_average_precision(flags, relevant);
    scores.queries.push_back(std::move(scored));
  }
  if (scores.queries.empty()) return Error{"no take shares its label with another take: nothing to retrieve"};
  for (const ClipRetrievalQuery& query : scores.queries) {
    scores.precision_at_5 += query.precision_at_5;
    scores.mean_average_precision += query.average_precision;
  }
  scores.seconds_per_query = query_s / static_cast<double>(scores.queries.size());
  scores.cpu_seconds_per_query = cpu_s / static_cast<double>(scores.queries.size());
  scores.precision_at_5 /= static_cast<double>(scores.queries.size());
  scores.mean_average_precision /= static_cast<double>(scores.queries.size());
  return scores;
}

}  // namespace mw
