#include "segment/evaluate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "motion/file_io.h"
#include "motion/text_scan.h"

namespace mw {
namespace {

struct Field {
  std::string text;
  int column = 1;  // 1-based character column where the field starts
};

// Splits one CSV line; a double-quoted field may hold commas and "" for a quote.
std::vector<Field> split_csv_line(std::string_view line) {
  std::vector<Field> fields;
  Field current;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current.text += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        current.text += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(current));
      current = Field{};
      current.column = static_cast<int>(i) + 2;
    } else {
      current.text += c;
    }
  }
  fields.push_back(std::move(current));
  for (Field& field : fields) {
    const size_t first = field.text.find_first_not_of(" \t");
    if (first == std::string::npos) {
      field.text.clear();
      continue;
    }
    field.text = field.text.substr(first, field.text.find_last_not_of(" \t") - first + 1);
  }
  return fields;
}

std::optional<int> parse_frame(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 1) return std::nullopt;
  return value;
}

// Precision, recall and F1 from the counts.
void set_scores(BoundaryCounts& out) {
  out.precision = out.detected == 0 ? 1.0 : static_cast<double>(out.hits) / out.detected;
  out.recall = out.labelled == 0 ? 1.0 : static_cast<double>(out.hits) / out.labelled;
  const double sum = out.precision + out.recall;
  out.f1 = sum > 0 ? 2.0 * out.precision * out.recall / sum : 0.0;
}

// One row's frames, checked against the row before it in its trial.
template <typename Value>
Result<LabelledBoundary> parse_label_row(std::string_view source, int line_number, std::string_view line,
                                         const Value& value, int previous_end) {
  auto frame = [&](const char* name, bool required) -> Result<std::optional<int>> {
    const Field* field = value(name);
    if (!field || field->text.empty()) {
      if (required) {
        return parse_error(source, line_number, field ? field->column : static_cast<int>(line.size()) + 1,
                           std::string("missing ") + name);
      }
      return std::optional<int>();
    }
    const auto parsed = parse_frame(field->text);
    if (!parsed) {
      return parse_error(source, line_number, field->column,
                         std::string(name) + " '" + field->text + "' is not a frame number (a whole number >= 1)");
    }
    return std::optional<int>(*parsed);
  };
  auto end_frame = frame("end_frame", true);
  if (!end_frame) return end_frame.error();
  auto start_frame = frame("start_frame", false);
  if (!start_frame) return start_frame.error();
  auto lo = frame("end_window_lo", false);
  if (!lo) return lo.error();
  auto hi = frame("end_window_hi", false);
  if (!hi) return hi.error();
  const int column_of_end = value("end_frame")->column;
  if (lo->has_value() != hi->has_value()) {
    return parse_error(source, line_number, 1, "end_window_lo and end_window_hi must be given together");
  }
  if (lo->has_value() && !(**lo <= **end_frame && **end_frame <= **hi)) {
    return parse_error(source, line_number, column_of_end,
                       "end_frame " + std::to_string(**end_frame) + " is outside its band " + std::to_string(**lo) +
                           ".." + std::to_string(**hi));
  }
  if (**end_frame <= previous_end) {
    return parse_error(source, line_number, column_of_end,
                       "end_frame " + std::to_string(**end_frame) + " does not follow the previous end_frame " +
                           std::to_string(previous_end));
  }
  if (start_frame->has_value() && **start_frame != previous_end + 1) {
    return parse_error(source, line_number, value("start_frame")->column,
                       "start_frame " + std::to_string(**start_frame) + " should be " +
                           std::to_string(previous_end + 1) + " (segments must be contiguous from frame 1)");
  }
  LabelledBoundary row;
  row.frame = **end_frame;
  row.window_lo = *lo;
  row.window_hi = *hi;
  if (const Field* l = value("label")) row.label = l->text;
  row.line = line_number;
  return row;
}

}  // namespace

Result<std::vector<BoundaryLabels>> parse_trial_labels(std::string_view text, std::string_view source) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<BoundaryLabels> trials;
  std::map<std::string, int> columns;  // name -> index
  std::set<std::string> finished;      // trials whose rows are over
  std::vector<LabelledBoundary> rows;  // of the trial being read
  std::string trial;
  int previous_end = 0;
  int line_number = 0;
  int header_line = 0;
  // The trial read so far becomes one entry: its last segment ends with the take.
  auto finish_trial = [&] {
    if (rows.empty()) return;
    BoundaryLabels labels;
    labels.source = std::string(source);
    labels.trial = trial;
    labels.line = rows.front().line;
    labels.frame_count = rows.back().frame;
    rows.pop_back();
    labels.boundaries = std::move(rows);
    rows.clear();
    finished.insert(trial);
    trials.push_back(std::move(labels));
    previous_end = 0;
  };
  LineCursor cursor(text);
  std::string_view line;
  while (cursor.next(line)) {
    line_number = cursor.line_number();
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    const std::vector<Field> fields = split_csv_line(line);
    if (columns.empty()) {
      header_line = line_number;
      for (size_t i = 0; i < fields.size(); ++i) {
        const std::string name = to_lower_ascii(fields[i].text);
        if (!name.empty()) columns.emplace(name, static_cast<int>(i));
      }
      if (!columns.count("end_frame")) {
        return parse_error(source, line_number, 1,
                           "no end_frame column in the header (expected e.g. "
                           "trial,segment,label,start_frame,end_frame,end_window_lo,end_window_hi)");
      }
      if (columns.count("end_window_lo") != columns.count("end_window_hi")) {
        return parse_error(source, line_number, 1, "the header has one of end_window_lo and end_window_hi only");
      }
      continue;
    }
    auto value = [&](const char* name) -> const Field* {
      const auto found = columns.find(name);
      if (found == columns.end() || found->second >= static_cast<int>(fields.size())) return nullptr;
      return &fields[found->second];
    };
    // A new trial starts its frames again from 1; a trial's rows must be together.
    if (const Field* t = value("trial"); t && !t->text.empty() && t->text != trial) {
      if (finished.count(t->text)) {
        return parse_error(source, line_number, t->column,
                           "trial '" + t->text + "' was given before: keep each trial's rows together");
      }
      finish_trial();
      trial = t->text;
    }
    auto row = parse_label_row(source, line_number, line, value, previous_end);
    if (!row) return row.error();
    previous_end = row->frame;
    rows.push_back(std::move(*row));
  }
  if (columns.empty()) return parse_error(source, 0, 0, "empty: no header and no labelled segment");
  finish_trial();
  if (trials.empty()) return parse_error(source, header_line, 0, "no labelled segment after the header");
  return trials;
}

Result<BoundaryLabels> parse_boundary_labels(std::string_view text, std::string_view source) {
  auto trials = parse_trial_labels(text, source);
  if (!trials) return trials.error();
  if (trials->size() > 1) {
    const BoundaryLabels& second = (*trials)[1];
    return parse_error(
        source, second.line, 1,
        "trial '" + second.trial + "' differs from '" + trials->front().trial + "': give one trial's labels");
  }
  return std::move(trials->front());
}

Result<std::vector<BoundaryLabels>> read_trial_labels(const std::filesystem::path& path) {
  auto text = read_regular_file(path, kMaxTextFileBytes);
  if (!text) return text.error();
  return parse_trial_labels(*text, path.string());
}

Result<BoundaryLabels> read_boundary_labels(const std::filesystem::path& path) {
  auto text = read_regular_file(path, kMaxTextFileBytes);
  if (!text) return text.error();
  return parse_boundary_labels(*text, path.string());
}

Result<BoundaryEvaluation> evaluate_boundaries(const std::vector<int>& detected, const BoundaryLabels& labels,
                                               int frame_count, double frame_rate, double tolerance_s) {
  if (labels.frame_count != frame_count) {
    return Error{labels.source + ": the labels are for a take of " + std::to_string(labels.frame_count) +
                 " frames, this take has " + std::to_string(frame_count)};
  }
  if (!std::isfinite(tolerance_s) || tolerance_s < 0) {
    return Error{"tolerance must be a number of seconds >= 0 (got " + std::to_string(tolerance_s) + ")"};
  }
  BoundaryEvaluation out;
  std::set<int> free(detected.begin(), detected.end());  // a frame detected twice is one boundary
  out.detected = static_cast<int>(free.size());
  out.labelled = static_cast<int>(labels.boundaries.size());
  const double tolerance_frames = tolerance_s * frame_rate;
  for (const LabelledBoundary& label : labels.boundaries) {
    BoundaryMatch match;
    match.label_frame = label.frame;
    if (label.window_lo && label.window_hi) {
      match.band_lo = *label.window_lo;
      match.band_hi = *label.window_hi;
    } else {
      match.band_lo = static_cast<int>(std::ceil(label.frame - tolerance_frames - 1e-9));
      match.band_hi = static_cast<int>(std::floor(label.frame + tolerance_frames + 1e-9));
    }
    out.matches.push_back(match);
  }
  // Points to intervals: taking the bands by their upper end and giving each the earliest free detection inside
  // it matches as many as any assignment can.
  std::vector<size_t> order(out.matches.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::pair(out.matches[a].band_hi, out.matches[a].band_lo) <
           std::pair(out.matches[b].band_hi, out.matches[b].band_lo);
  });
  for (size_t i : order) {
    BoundaryMatch& match = out.matches[i];
    const auto found = free.lower_bound(match.band_lo);
    if (found == free.end() || *found > match.band_hi) continue;
    match.detected_frame = *found;
    free.erase(found);
    ++out.hits;
  }
  out.false_positives.assign(free.begin(), free.end());
  set_scores(out);
  return out;
}

EvaluationTotals total_evaluations(const std::vector<BoundaryEvaluation>& evaluations) {
  EvaluationTotals totals;
  for (const BoundaryEvaluation& e : evaluations) {
    ++totals.trials;
    totals.detected += e.detected;
    totals.labelled += e.labelled;
    totals.hits += e.hits;
  }
  set_scores(totals);
  return totals;
}

}  // namespace mw
