// Qualisys TSV reader: the header keys, the optional column line, then one line per frame, numbers parsed in place
// with fast_float.
#include "motion/qualisys_tsv.h"

#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "motion/c3d.h"
#include "motion/motion.h"
#include "motion/text_scan.h"
#include "motion/utf8.h"

namespace mw {
namespace {

constexpr double kMetresPerMillimetre = 0.001;

struct Field {
  std::string_view text;  // trimmed of spaces
  int column = 1;         // 1-based byte column of the field's start
};

std::vector<Field> split_tabs(std::string_view line) {
  std::vector<Field> fields;
  size_t start = 0;
  while (true) {
    const size_t tab = line.find('\t', start);
    std::string_view text = line.substr(start, tab == std::string_view::npos ? line.npos : tab - start);
    while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
    while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
    fields.push_back({text, static_cast<int>(start) + 1});
    if (tab == std::string_view::npos) break;
    start = tab + 1;
  }
  return fields;
}

// A header key: upper-case letters, digits and '_', starting with a letter ("NO_OF_FRAMES").
bool is_key(std::string_view text) {
  if (text.empty() || text.front() < 'A' || text.front() > 'Z') return false;
  for (char c : text) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

bool parse_double(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = fast_float::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && first != last;
}

bool parse_count(std::string_view text, int64_t& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size() && !text.empty() && value >= 0;
}

bool is_nan_text(std::string_view text) { return iequals(text, "nan") || iequals(text, "-nan"); }

struct Header {
  std::optional<int64_t> frames, markers, analog;
  std::optional<double> frequency;
  std::vector<std::string> names;
  int frames_line = 0, markers_line = 0, names_line = 0, frequency_line = 0;
  bool has_names = false;
};

class TsvReader {
 public:
  TsvReader(std::string_view text, std::string_view file_name) : text_(text), file_(file_name), cursor_(text) {}

  Result<MarkerCapture> read();

 private:
  Error error(int line, int column, const std::string& what) const {
    Error out = parse_error(file_, line, column, what);
    out.kind = ErrorKind::Invalid;
    return out;
  }
  bool next_line(std::string_view& line);
  Status read_key(std::string_view key, const std::vector<Field>& fields, int line);
  Result<int64_t> count_value(const std::vector<Field>& fields, int line, std::string_view key) const;
  Status check_header(int line) const;
  Status read_columns(const std::vector<Field>& fields, int line);
  Status read_frame(std::vector<Field> fields, int line, MarkerCapture& capture);
  Status read_sample(const Field* values, int line, int frame, int marker, MarkerCapture& capture) const;

  std::string_view text_;
  std::string_view file_;
  LineCursor cursor_;
  Header header_;
  int columns_known_ = -1;  // -1 until the column line or the first frame: 0 or 2 (Frame and Time) before values
  int frames_read_ = 0;
  int64_t last_frame_number_ = 0;
};

// The next line that is not blank, without its '\r'.
bool TsvReader::next_line(std::string_view& line) {
  while (cursor_.next(line)) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") != std::string_view::npos) return true;
  }
  return false;
}

Result<int64_t> TsvReader::count_value(const std::vector<Field>& fields, int line, std::string_view key) const {
  int64_t value = 0;
  if (fields.size() < 2 || !parse_count(fields[1].text, value) || value > std::numeric_limits<int>::max()) {
    const Field& at = fields.size() < 2 ? fields[0] : fields[1];
    return error(line, at.column,
                 "expected a whole number of 0 to 2147483647 after " + std::string(key) + ", found '" +
                     std::string(fields.size() < 2 ? std::string_view() : fields[1].text.substr(0, 40)) + "'");
  }
  return value;
}

Status TsvReader::read_key(std::string_view key, const std::vector<Field>& fields, int line) {
  if (key == "NO_OF_FRAMES") {
    MW_ASSIGN_OR_RETURN(header_.frames, count_value(fields, line, key));
    header_.frames_line = line;
  } else if (key == "NO_OF_MARKERS") {
    MW_ASSIGN_OR_RETURN(header_.markers, count_value(fields, line, key));
    header_.markers_line = line;
  } else if (key == "NO_OF_ANALOG") {
    MW_ASSIGN_OR_RETURN(header_.analog, count_value(fields, line, key));
  } else if (key == "FREQUENCY") {
    double rate = 0.0;
    if (fields.size() < 2 || !parse_double(fields[1].text, rate)) {
      return error(line, fields.size() < 2 ? 1 : fields[1].column,
                   "expected a number of frames a second after FREQUENCY");
    }
    header_.frequency = rate;
    header_.frequency_line = line;
  } else if (key == "DATA_INCLUDED") {
    const std::string kind = fields.size() < 2 ? std::string() : std::string(fields[1].text.substr(0, 20));
    if (kind != "3D") {
      return error(line, 0,
                   "DATA_INCLUDED is '" + kind + "'; only 3D marker data is read (export the 3D data from QTM)");
    }
  } else if (key == "MARKER_NAMES") {
    header_.has_names = true;
    header_.names_line = line;
    if (fields.size() - 1 > static_cast<size_t>(kMaxMarkerCount)) {
      return error(line, 0,
                   std::to_string(fields.size() - 1) + " marker names; at most " + std::to_string(kMaxMarkerCount) +
                       " markers are read");
    }
    for (size_t k = 1; k < fields.size(); ++k) {
      std::string name(fields[k].text);
      if (first_invalid_utf8(name)) name = latin1_to_utf8(name);
      header_.names.push_back(std::move(name));
    }
    // A line ending in a tab gives one empty name more than there are markers.
    if (!header_.names.empty() && header_.names.back().empty()) header_.names.pop_back();
  }
  // NO_OF_CAMERAS, ANALOG_FREQUENCY, DESCRIPTION, TIME_STAMP, TRAJECTORY_TYPES and others are not needed.
  return {};
}

Status TsvReader::check_header(int line) const {
  for (const auto& [present, key] :
       {std::pair{header_.frames.has_value(), "NO_OF_FRAMES"}, std::pair{header_.markers.has_value(), "NO_OF_MARKERS"},
        std::pair{header_.frequency.has_value(), "FREQUENCY"}, std::pair{header_.has_names, "MARKER_NAMES"}}) {
    if (!present) {
      return error(line, 0, std::string("expected the header key ") + key + " before the data (a QTM TSV export)");
    }
  }
  if (*header_.markers == 0) return error(header_.markers_line, 0, "NO_OF_MARKERS is 0: no markers");
  if (*header_.markers > kMaxMarkerCount) {
    return error(header_.markers_line, 0,
                 "NO_OF_MARKERS is " + std::to_string(*header_.markers) + "; at most " +
                     std::to_string(kMaxMarkerCount) + " markers are read");
  }
  if (header_.names.size() != static_cast<size_t>(*header_.markers)) {
    return error(header_.names_line, 0,
                 "MARKER_NAMES gives " + std::to_string(header_.names.size()) + " names for the " +
                     std::to_string(*header_.markers) + " markers of NO_OF_MARKERS");
  }
  for (size_t k = 0; k < header_.names.size(); ++k) {
    if (header_.names[k].empty())
      return error(header_.names_line, 0, "marker " + std::to_string(k + 1) + " has no name");
  }
  if (const auto problem = frame_rate_problem(*header_.frequency)) {
    return error(header_.frequency_line, 0, "FREQUENCY: " + *problem);
  }
  if (*header_.frames == 0) return error(header_.frames_line, 0, "NO_OF_FRAMES is 0: no frames");
  // A frame's line holds at least one byte (a tab or the newline) per value: a count the rest cannot hold is refused
  // before anything is allocated.
  const uint64_t least = static_cast<uint64_t>(*header_.frames) * 3 * static_cast<uint64_t>(*header_.markers);
  const uint64_t left = text_.size() - std::min(text_.size(), cursor_.line_offset());
  if (least > left) {
    return error(header_.frames_line, 0,
                 "NO_OF_FRAMES gives " + std::to_string(*header_.frames) + " frames of " +
                     std::to_string(*header_.markers) + " markers, more than the " + std::to_string(left) +
                     " bytes after the header can hold");
  }
  return {};
}

// "Frame", "Time" (either may be left out), then "NAME X", "NAME Y", "NAME Z" for each marker in order.
Status TsvReader::read_columns(const std::vector<Field>& fields, int line) {
  size_t k = 0;
  if (k < fields.size() && fields[k].text == "Frame") ++k;
  if (k < fields.size() && fields[k].text == "Time") ++k;
  if (k == 1) return error(line, fields[0].column, "expected the columns Frame and Time together, or neither");
  columns_known_ = static_cast<int>(k);
  size_t count = fields.size();
  if (count > k && fields.back().text.empty()) --count;  // a line ending in a tab
  const size_t markers = header_.names.size();
  if (count - k != 3 * markers) {
    return error(line, 0,
                 "expected " + std::to_string(3 * markers) + " marker columns (X, Y, Z of " + std::to_string(markers) +
                     " markers), found " + std::to_string(count - k));
  }
  for (size_t m = 0; m < markers; ++m) {
    for (int c = 0; c < 3; ++c) {
      const std::string expected = header_.names[m] + " " + "XYZ"[c];
      const Field& field = fields[k + 3 * m + static_cast<size_t>(c)];
      if (field.text != expected) {
        return error(line, field.column,
                     "expected the column '" + expected + "', found '" + std::string(field.text.substr(0, 60)) + "'");
      }
    }
  }
  return {};
}

// One marker's three values: Missing when any is empty or NaN, or all are 0 (older QTM's gap).
Status TsvReader::read_sample(const Field* values, int line, int frame, int marker, MarkerCapture& capture) const {
  double xyz[3];
  bool missing = false;
  for (int c = 0; c < 3; ++c) {
    const Field& field = values[c];
    if (field.text.empty() || is_nan_text(field.text)) {
      missing = true;
      continue;
    }
    const std::string what =
        header_.names[static_cast<size_t>(marker)] + " " + "XYZ"[c] + " of frame " + std::to_string(frame + 1);
    if (!parse_double(field.text, xyz[c]) || !std::isfinite(xyz[c])) {
      return error(line, field.column,
                   "expected a number for " + what + ", found '" + std::string(field.text.substr(0, 40)) + "'");
    }
    if (!fits_float(xyz[c])) return error(line, field.column, what + ": " + outside_float_range(xyz[c]));
  }
  if (missing || (xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0)) return {};
  capture.sample(frame, marker) = MarkerSample::Measured;
  float* out = capture.position(frame, marker);
  out[0] = static_cast<float>(xyz[0] * kMetresPerMillimetre);
  out[1] = static_cast<float>(xyz[2] * kMetresPerMillimetre);
  out[2] = static_cast<float>(-xyz[1] * kMetresPerMillimetre);
  return {};
}

Status TsvReader::read_frame(std::vector<Field> fields, int line, MarkerCapture& capture) {
  const size_t values = 3 * header_.names.size();
  if (fields.size() > values && fields.back().text.empty() && fields.size() != values + 2) fields.pop_back();
  if (columns_known_ < 0) {
    if (fields.size() != values && fields.size() != values + 2) {
      return error(line, 0,
                   "expected " + std::to_string(values) + " values, or Frame, Time and " + std::to_string(values) +
                       " values, found " + std::to_string(fields.size()) + " fields");
    }
    columns_known_ = fields.size() == values ? 0 : 2;
  }
  const size_t expected = values + static_cast<size_t>(columns_known_);
  if (fields.size() != expected) {
    return error(line, 0, "expected " + std::to_string(expected) + " fields, found " + std::to_string(fields.size()));
  }
  if (frames_read_ == *header_.frames) {
    return error(line, 0, "more frames than NO_OF_FRAMES gives (" + std::to_string(*header_.frames) + ")");
  }
  if (columns_known_ == 2) {
    int64_t number = 0;
    double time = 0.0;
    if (!parse_count(fields[0].text, number) || number > std::numeric_limits<int>::max() ||
        (frames_read_ > 0 && number != last_frame_number_ + 1)) {
      return error(line, 1,
                   "expected the frame number " +
                       (frames_read_ > 0 ? std::to_string(last_frame_number_ + 1) : std::string("(0 or more)")) +
                       ", found '" + std::string(fields[0].text.substr(0, 40)) + "'");
    }
    if (!parse_double(fields[1].text, time) || !std::isfinite(time)) {
      return error(line, fields[1].column,
                   "expected a time in seconds, found '" + std::string(fields[1].text.substr(0, 40)) + "'");
    }
    if (frames_read_ == 0) capture.first_frame = static_cast<int>(number);
    last_frame_number_ = number;
  }
  capture.positions.resize(capture.positions.size() + values, 0.0f);
  capture.samples.resize(capture.samples.size() + header_.names.size(), MarkerSample::Missing);
  capture.frame_count = frames_read_ + 1;
  for (size_t m = 0; m < header_.names.size(); ++m) {
    MW_TRY(read_sample(&fields[static_cast<size_t>(columns_known_) + 3 * m], line, frames_read_, static_cast<int>(m),
                       capture));
  }
  ++frames_read_;
  return {};
}

Result<MarkerCapture> TsvReader::read() {
  MW_TRY(check_line_endings(text_, file_));
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") cursor_ = LineCursor(text_.substr(3));
  std::string_view line;
  bool have_line = next_line(line);
  if (!have_line) return error(0, 0, "empty file: expected a QTM TSV export starting with NO_OF_FRAMES");
  for (; have_line; have_line = next_line(line)) {
    const std::vector<Field> fields = split_tabs(line);
    if (!is_key(fields[0].text)) break;
    MW_TRY(read_key(fields[0].text, fields, cursor_.line_number()));
  }
  MW_TRY(check_header(have_line ? cursor_.line_number() : cursor_.line_number() + 1));
  MarkerCapture capture;
  capture.marker_names = header_.names;
  capture.descriptions.assign(header_.names.size(), std::string());
  capture.frame_rate = *header_.frequency;
  capture.system = "Qualisys";
  capture.source_up_axis = "Z";
  capture.analog_channel_count = static_cast<int>(header_.analog.value_or(0));
  capture.frame_count = 0;
  const size_t values = 3 * header_.names.size() * static_cast<size_t>(*header_.frames);  // checked against the size
  capture.positions.reserve(values);
  capture.samples.reserve(values / 3);
  if (have_line && (line.substr(0, 5) == "Frame" || line.substr(0, 4) == "Time")) {
    MW_TRY(read_columns(split_tabs(line), cursor_.line_number()));
    have_line = next_line(line);
  }
  for (; have_line; have_line = next_line(line)) MW_TRY(read_frame(split_tabs(line), cursor_.line_number(), capture));
  if (frames_read_ != *header_.frames) {
    return error(header_.frames_line, 0,
                 "NO_OF_FRAMES gives " + std::to_string(*header_.frames) + " frames; the file has " +
                     std::to_string(frames_read_));
  }
  return capture;
}

}  // namespace

Result<MarkerCapture> read_qualisys_tsv(std::string_view text, std::string_view file_name) {
  return TsvReader(text, file_name).read();
}

}  // namespace mw
