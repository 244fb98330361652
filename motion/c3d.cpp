// C3D reader: the header, the parameter section's records, then the frames, every read checked against the buffer.
#include "motion/c3d.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/text_scan.h"
#include "motion/utf8.h"

namespace mw {

float dec_float(const unsigned char bytes[4]) {
  // The first word in the file holds the sign, the exponent and the high fraction bits: it is IEEE's high word.
  const uint32_t bits =
      uint32_t{bytes[0]} << 16 | uint32_t{bytes[1]} << 24 | uint32_t{bytes[2]} | uint32_t{bytes[3]} << 8;
  return std::bit_cast<float>(bits) / 4.0f;
}

namespace {

constexpr size_t kBlock = 512;
enum class Processor : unsigned char { Intel = 84, Dec = 85, Mips = 86 };

// The file's numbers in its byte order. Every caller has checked that the bytes it reads are in the buffer.
class Numbers {
 public:
  Numbers(std::string_view bytes, Processor processor) : bytes_(bytes), processor_(processor) {}

  uint8_t u8(size_t at) const { return static_cast<uint8_t>(bytes_[at]); }
  int8_t i8(size_t at) const { return static_cast<int8_t>(u8(at)); }
  uint16_t u16(size_t at) const {
    const unsigned first = u8(at), second = u8(at + 1);
    return static_cast<uint16_t>(processor_ == Processor::Mips ? first << 8 | second : second << 8 | first);
  }
  int16_t i16(size_t at) const { return static_cast<int16_t>(u16(at)); }
  float f32(size_t at) const {
    unsigned char b[4];
    std::memcpy(b, bytes_.data() + at, 4);
    if (processor_ == Processor::Dec) return dec_float(b);
    const uint32_t bits = processor_ == Processor::Mips
                              ? uint32_t{b[0]} << 24 | uint32_t{b[1]} << 16 | uint32_t{b[2]} << 8 | uint32_t{b[3]}
                              : uint32_t{b[3]} << 24 | uint32_t{b[2]} << 16 | uint32_t{b[1]} << 8 | uint32_t{b[0]};
    return std::bit_cast<float>(bits);
  }

 private:
  std::string_view bytes_;
  Processor processor_;
};

struct Parameter {
  int group_id = 0;
  std::string group;  // upper case, as every name here
  std::string name;
  int type = 0;  // -1 char, 1 byte, 2 int16, 4 float
  size_t dims[7] = {};
  int dim_count = 0;
  size_t data = 0;   // the offset of its data
  size_t count = 1;  // elements: the product of the dimensions

  std::string full_name() const { return group + ":" + name; }
};

// What the frames look like: from the parameters, the header where they give nothing.
struct Layout {
  int points = 0;
  double scale = 0.0;  // POINT:SCALE (negative: float data)
  bool float_data = false;
  double coordinate_factor = 0.0;  // metres per stored unit
  double residual_factor = 0.0;    // metres per unit of the residual byte
  double rate = 0.0;
  size_t data_offset = 0;
  int analog_channels = 0;
  int analog_per_frame = 0;  // samples of each channel in a frame
  uint64_t frame_bytes = 0;
  int64_t frames = 0;
  int first_frame = 1;
  const char* frames_source = "header gives";
  bool y_up = false;
};

std::string upper_ascii(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return out;
}

// A label or description as stored: cut at its first NUL, trimmed, and UTF-8 (Latin-1 when it is not).
std::string clean_text(std::string_view raw) {
  raw = raw.substr(0, raw.find('\0'));
  std::string text = trim(raw);
  if (first_invalid_utf8(text)) text = latin1_to_utf8(text);
  return text;
}

class C3dReader {
 public:
  C3dReader(std::string_view bytes, std::string_view file_name)
      : bytes_(bytes), file_(file_name), numbers_(bytes, Processor::Intel) {}

  Result<MarkerCapture> read();

 private:
  Error error_at(size_t offset, const std::string& what) const {
    return Error{std::string(file_) + ": offset " + std::to_string(offset) + ": " + what, ErrorKind::Invalid};
  }
  uint16_t header_word(int word) const { return numbers_.u16(2 * static_cast<size_t>(word - 1)); }

  Status read_start();
  Status read_parameters();
  Result<size_t> read_record(size_t at);
  Status read_parameter_body(Parameter& parameter, size_t body, size_t record);
  const Parameter* find(std::string_view group, std::string_view name) const;
  double element(const Parameter& parameter, size_t index) const;
  Result<std::optional<int64_t>> count_parameter(std::string_view group, std::string_view name) const;
  std::optional<double> float_parameter(std::string_view group, std::string_view name) const;
  std::vector<std::string> strings(const Parameter& parameter) const;
  std::vector<std::string> string_list(std::string_view group, std::string_view base, size_t wanted) const;

  Status read_points(Layout& layout) const;
  Status read_units(Layout& layout) const;
  Status read_frame_count(Layout& layout) const;
  Status read_analog(Layout& layout) const;
  Status check_frames_fit(Layout& layout) const;
  Status read_events(const Layout& layout, MarkerCapture& capture) const;
  void read_frames(const Layout& layout, MarkerCapture& capture) const;

  std::string_view bytes_;
  std::string_view file_;
  Numbers numbers_;
  size_t parameter_start_ = 0;
  size_t parameter_end_ = 0;
  std::vector<Parameter> parameters_;
};

Status C3dReader::read_start() {
  if (bytes_.size() < kBlock) {
    return error_at(0, "expected a 512-byte C3D header, found a file of " + std::to_string(bytes_.size()) + " bytes");
  }
  const uint8_t key = numbers_.u8(1);
  if (key != 0x50) {
    char text[64];
    std::snprintf(text, sizeof text, "expected the C3D key 0x50, found 0x%02x", key);
    return error_at(1, text);
  }
  const size_t block = numbers_.u8(0);
  if (block < 2) {
    return error_at(0, "the parameter section is said to start at block " + std::to_string(block) +
                           ", not after the header (block 2 or later)");
  }
  parameter_start_ = (block - 1) * kBlock;
  if (parameter_start_ + 4 > bytes_.size()) {
    return error_at(0, "the parameter section is said to start at byte " + std::to_string(parameter_start_) +
                           ", past the end of the file (" + std::to_string(bytes_.size()) + " bytes)");
  }
  const uint8_t processor = numbers_.u8(parameter_start_ + 3);
  if (processor < 84 || processor > 86) {
    return error_at(parameter_start_ + 3,
                    "processor type " + std::to_string(processor) + " is none of 84 (Intel), 85 (DEC) and 86 (MIPS)");
  }
  numbers_ = Numbers(bytes_, static_cast<Processor>(processor));
  const size_t blocks = numbers_.u8(parameter_start_ + 2);
  parameter_end_ = parameter_start_ + blocks * kBlock;
  if (blocks == 0 || parameter_end_ > bytes_.size()) {
    return error_at(parameter_start_ + 2, "the parameter section of " + std::to_string(blocks) +
                                              " blocks ends at byte " + std::to_string(parameter_end_) +
                                              "; the file has " + std::to_string(bytes_.size()) + " bytes");
  }
  return {};
}

// One record: returns the offset of the next, or 0 after the last.
Result<size_t> C3dReader::read_record(size_t at) {
  if (at + 2 > parameter_end_) return size_t{0};
  const int name_length = std::abs(int{numbers_.i8(at)});  // negative: locked
  const int id = numbers_.i8(at + 1);                      // negative: a group
  if (name_length == 0 || id == 0) return size_t{0};
  const size_t link_at = at + 2 + static_cast<size_t>(name_length);
  if (link_at + 2 > parameter_end_) {
    return error_at(at, "a record's name of " + std::to_string(name_length) +
                            " bytes runs past the end of the parameter section at byte " +
                            std::to_string(parameter_end_));
  }
  const std::string name = upper_ascii(trim(bytes_.substr(at + 2, static_cast<size_t>(name_length))));
  const int link = numbers_.i16(link_at);
  if (link < 0 || link == 1) {
    return error_at(link_at, "record " + name + " links to the offset " + std::to_string(link) +
                                 "; expected 0 (the last record) or at least 2 (the next record, counted from here)");
  }
  Parameter parameter;
  parameter.group_id = std::abs(id);
  parameter.name = name;
  if (id > 0) MW_TRY(read_parameter_body(parameter, link_at + 2, at));  // a group keeps type 0
  parameters_.push_back(std::move(parameter));
  const size_t next = link == 0 ? 0 : link_at + static_cast<size_t>(link);
  return next >= parameter_end_ ? size_t{0} : next;
}

Status C3dReader::read_parameter_body(Parameter& parameter, size_t body, size_t record) {
  const std::string section_end = std::to_string(parameter_end_);
  if (body + 2 > parameter_end_) {
    return error_at(
        record, "parameter " + parameter.name + " runs past the end of the parameter section at byte " + section_end);
  }
  parameter.type = numbers_.i8(body);
  if (parameter.type != -1 && parameter.type != 1 && parameter.type != 2 && parameter.type != 4) {
    return error_at(body, "parameter " + parameter.name + " has type " + std::to_string(parameter.type) +
                              "; expected -1 (char), 1 (byte), 2 (int16) or 4 (float)");
  }
  parameter.dim_count = numbers_.u8(body + 1);
  if (parameter.dim_count > 7) {
    return error_at(body + 1, "parameter " + parameter.name + " has " + std::to_string(parameter.dim_count) +
                                  " dimensions; at most 7");
  }
  parameter.data = body + 2 + static_cast<size_t>(parameter.dim_count);
  if (parameter.data > parameter_end_) {
    return error_at(body + 1, "parameter " + parameter.name +
                                  "'s dimensions run past the end of the parameter section at byte " + section_end);
  }
  for (int d = 0; d < parameter.dim_count; ++d) {
    parameter.dims[d] = numbers_.u8(body + 2 + static_cast<size_t>(d));
    parameter.count *= parameter.dims[d];  // at most 255^7: no overflow
  }
  const uint64_t size = static_cast<uint64_t>(std::abs(parameter.type)) * parameter.count;
  if (size > parameter_end_ - parameter.data) {
    return error_at(parameter.data, "parameter " + parameter.name + "'s data of " + std::to_string(size) +
                                        " bytes runs past the end of the parameter section at byte " + section_end);
  }
  return {};
}

Status C3dReader::read_parameters() {
  size_t at = parameter_start_ + 4;
  while (at != 0) {
    MW_ASSIGN_OR_RETURN(at, read_record(at));
  }
  // Groups may come after their parameters: name each parameter's group once all are read.
  for (Parameter& parameter : parameters_) {
    if (parameter.type == 0) continue;
    for (const Parameter& group : parameters_) {
      if (group.type == 0 && group.group_id == parameter.group_id) {
        parameter.group = group.name;
        break;
      }
    }
  }
  return {};
}

const Parameter* C3dReader::find(std::string_view group, std::string_view name) const {
  for (const Parameter& parameter : parameters_) {
    if (parameter.type != 0 && parameter.group == group && parameter.name == name) return &parameter;
  }
  return nullptr;
}

double C3dReader::element(const Parameter& parameter, size_t index) const {
  const size_t at = parameter.data + index * static_cast<size_t>(std::abs(parameter.type));
  switch (parameter.type) {
    case 2:
      return numbers_.i16(at);
    case 4:
      return numbers_.f32(at);
    default:
      return numbers_.u8(at);
  }
}

// The first element as a count: an int16 is read unsigned (the 16-bit convention for POINT:FRAMES and the like),
// a float must be a whole number. nullopt when the parameter is absent, empty or of characters.
Result<std::optional<int64_t>> C3dReader::count_parameter(std::string_view group, std::string_view name) const {
  const Parameter* parameter = find(group, name);
  if (!parameter || parameter->type == -1 || parameter->count == 0) return std::optional<int64_t>();
  if (parameter->type == 2) return std::optional<int64_t>(numbers_.u16(parameter->data));
  const double value = element(*parameter, 0);
  if (!(value >= 0 && value <= std::numeric_limits<int>::max()) || value != std::floor(value)) {
    return error_at(parameter->data, parameter->full_name() + " is " + format_fixed(value, 3) +
                                         "; expected a whole number of at most 2147483647");
  }
  return std::optional<int64_t>(static_cast<int64_t>(value));
}

std::optional<double> C3dReader::float_parameter(std::string_view group, std::string_view name) const {
  const Parameter* parameter = find(group, name);
  if (!parameter || parameter->type == -1 || parameter->count == 0) return std::nullopt;
  return element(*parameter, 0);
}

// A character parameter's strings: dimensions [width, n, ...] hold n x ... strings of `width` bytes.
std::vector<std::string> C3dReader::strings(const Parameter& parameter) const {
  std::vector<std::string> out;
  if (parameter.type != -1) return out;
  const std::string_view data = bytes_.substr(parameter.data, parameter.count);
  if (parameter.dim_count <= 1) {
    out.push_back(clean_text(data));
    return out;
  }
  const size_t width = parameter.dims[0];
  size_t items = 1;
  for (int d = 1; d < parameter.dim_count; ++d) items *= parameter.dims[d];
  // items * width is the count, within the section; with width 0, items empty strings are as many as the section
  // has bytes at most 255^6: only the first 65,535 are kept.
  items = std::min<size_t>(items, 65535);
  for (size_t k = 0; k < items; ++k) out.push_back(clean_text(data.substr(std::min(k * width, data.size()), width)));
  return out;
}

// GROUP:BASE, BASE2, BASE3, ... (LABELS holds at most 255), `wanted` strings, "" for those the file does not give.
std::vector<std::string> C3dReader::string_list(std::string_view group, std::string_view base, size_t wanted) const {
  std::vector<std::string> out;
  for (int part = 1; out.size() < wanted; ++part) {
    const Parameter* parameter = find(group, part == 1 ? std::string(base) : std::string(base) + std::to_string(part));
    if (!parameter) break;
    for (std::string& text : strings(*parameter)) {
      if (out.size() < wanted) out.push_back(std::move(text));
    }
  }
  out.resize(wanted);
  return out;
}

Status C3dReader::read_points(Layout& layout) const {
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> used, count_parameter("POINT", "USED"));
  const Parameter* used_parameter = find("POINT", "USED");
  const size_t used_at = used_parameter ? used_parameter->data : 2;
  const int64_t points = used ? *used : header_word(2);
  if (points == 0) return error_at(used_at, "no markers: POINT:USED is 0");
  if (points > kMaxMarkerCount) {
    return error_at(used_at, "POINT:USED gives " + std::to_string(points) + " markers; at most " +
                                 std::to_string(kMaxMarkerCount) + " are read");
  }
  layout.points = static_cast<int>(points);

  const Parameter* scale_parameter = find("POINT", "SCALE");
  const std::optional<double> scale = float_parameter("POINT", "SCALE");
  layout.scale = scale ? *scale : numbers_.f32(12);
  if (!std::isfinite(layout.scale) || layout.scale == 0 || !fits_float(32768.0 * std::abs(layout.scale))) {
    return error_at(scale && scale_parameter ? scale_parameter->data : 12,
                    "POINT:SCALE is " + format_fixed(layout.scale, 6) +
                        "; expected a non-zero number (negative for float data) that 32768 times fits a float");
  }
  layout.float_data = layout.scale < 0;

  const Parameter* rate_parameter = find("POINT", "RATE");
  const std::optional<double> rate = float_parameter("POINT", "RATE");
  layout.rate = rate ? *rate : numbers_.f32(20);
  if (const auto problem = frame_rate_problem(layout.rate)) {
    return error_at(rate && rate_parameter ? rate_parameter->data : 20, "POINT:RATE: " + *problem);
  }
  if (const Parameter* screen = find("POINT", "Y_SCREEN")) {
    const std::vector<std::string> texts = strings(*screen);
    layout.y_up = !texts.empty() && (upper_ascii(texts.front()) == "+Y" || upper_ascii(texts.front()) == "Y");
  }
  return {};
}

Status C3dReader::read_units(Layout& layout) const {
  double unit_m = 0.001;  // the format's default
  if (const Parameter* units = find("POINT", "UNITS")) {
    std::string chosen;
    for (const std::string& text : strings(*units)) {
      const std::string lower = to_lower_ascii(text.substr(0, 40));
      if (lower.empty()) continue;
      if (!chosen.empty() && lower != chosen) {
        return error_at(units->data, "POINT:UNITS gives both '" + chosen + "' and '" + lower + "'; expected one unit");
      }
      chosen = lower;
    }
    if (chosen == "cm") {
      unit_m = 0.01;
    } else if (chosen == "m") {
      unit_m = 1.0;
    } else if (!chosen.empty() && chosen != "mm") {
      return error_at(units->data, "POINT:UNITS is '" + chosen + "'; expected mm, cm or m");
    }
  }
  layout.coordinate_factor = layout.float_data ? unit_m : std::abs(layout.scale) * unit_m;
  layout.residual_factor = std::abs(layout.scale) * unit_m;
  return {};
}

// TRIAL:ACTUAL_START_FIELD and ACTUAL_END_FIELD (two 16-bit words each, low first), else POINT:LONG_FRAMES (a
// float), else POINT:FRAMES (an int16 read unsigned), else the header's first and last frames.
Status C3dReader::read_frame_count(Layout& layout) const {
  const int64_t header_first = header_word(4), header_last = header_word(5);
  layout.first_frame = static_cast<int>(header_first);
  layout.frames = header_last >= header_first ? header_last - header_first + 1 : 0;
  int64_t from_parameters = 0;
  const Parameter* start = find("TRIAL", "ACTUAL_START_FIELD");
  const Parameter* end = find("TRIAL", "ACTUAL_END_FIELD");
  if (start && end && start->type == 2 && end->type == 2 && start->count >= 2 && end->count >= 2) {
    const int64_t first = numbers_.u16(start->data) + (int64_t{numbers_.u16(start->data + 2)} << 16);
    const int64_t last = numbers_.u16(end->data) + (int64_t{numbers_.u16(end->data + 2)} << 16);
    if (last < first || first > std::numeric_limits<int>::max()) {
      return error_at(end->data, "TRIAL:ACTUAL_START_FIELD and ACTUAL_END_FIELD give frames " + std::to_string(first) +
                                     " to " + std::to_string(last));
    }
    layout.first_frame = static_cast<int>(first);
    from_parameters = last - first + 1;
  }
  for (const char* name : {"LONG_FRAMES", "FRAMES"}) {
    if (from_parameters > 0) break;
    MW_ASSIGN_OR_RETURN(const std::optional<int64_t> frames, count_parameter("POINT", name));
    if (frames) from_parameters = *frames;
  }
  if (from_parameters > 0) {
    layout.frames = from_parameters;
    layout.frames_source = "parameters give";
  }
  if (layout.frames == 0) {
    return error_at(6, "no frames: the header's first and last frames are " + std::to_string(header_first) + " and " +
                           std::to_string(header_last) + ", and the parameters give none");
  }
  if (layout.frames > std::numeric_limits<int>::max()) {
    return error_at(end ? end->data : 6, std::to_string(layout.frames) + " frames; at most 2147483647");
  }
  return {};
}

// ANALOG:USED channels (else the header's analog values per frame over its samples per frame), each sampled the
// header's word 10 times a frame (else ANALOG:RATE / POINT:RATE).
Status C3dReader::read_analog(Layout& layout) const {
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> used, count_parameter("ANALOG", "USED"));
  const int64_t header_per_frame = header_word(10);
  const int64_t channels = used ? *used : header_per_frame > 0 ? header_word(3) / header_per_frame : 0;
  int64_t per_frame = header_per_frame;
  if (per_frame == 0 && channels > 0) {
    const std::optional<double> analog_rate = float_parameter("ANALOG", "RATE");
    const double ratio = analog_rate ? *analog_rate / layout.rate : 0.0;
    if (!(ratio >= 0 && ratio <= 65535)) {
      return error_at(find("ANALOG", "RATE")->data,
                      "ANALOG:RATE is " + format_fixed(*analog_rate, 3) + "; expected 0 to 65535 times POINT:RATE");
    }
    per_frame = std::llround(ratio);
  }
  if (channels > 65535) {
    return error_at(find("ANALOG", "USED")->data,
                    "ANALOG:USED gives " + std::to_string(channels) + " channels; at most 65535");
  }
  layout.analog_channels = static_cast<int>(channels);
  layout.analog_per_frame = static_cast<int>(per_frame);
  return {};
}

Status C3dReader::check_frames_fit(Layout& layout) const {
  const uint64_t word = layout.float_data ? 4 : 2;
  layout.frame_bytes = word * (4 * static_cast<uint64_t>(layout.points) +
                               static_cast<uint64_t>(layout.analog_channels) * layout.analog_per_frame);
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> start, count_parameter("POINT", "DATA_START"));
  const int64_t block = start ? *start : header_word(9);
  const Parameter* start_parameter = find("POINT", "DATA_START");
  if (block < 2 || static_cast<uint64_t>(block - 1) * kBlock < parameter_end_) {
    return error_at(start && start_parameter ? start_parameter->data : 16,
                    "the data is said to start at block " + std::to_string(block) +
                        ", within the header or the parameter section (which ends at byte " +
                        std::to_string(parameter_end_) + ")");
  }
  layout.data_offset = static_cast<size_t>(block - 1) * kBlock;
  const uint64_t available = bytes_.size() > layout.data_offset ? bytes_.size() - layout.data_offset : 0;
  const uint64_t held = available / layout.frame_bytes;
  if (held < static_cast<uint64_t>(layout.frames)) {
    return error_at(bytes_.size(), "the file holds " + std::to_string(held) + " of the " +
                                       std::to_string(layout.frames) + " frames its " + layout.frames_source);
  }
  return {};
}

// EVENT:USED events, EVENT:TIMES 2 x n (minutes, seconds from the trial's frame 1), LABELS and CONTEXTS.
Status C3dReader::read_events(const Layout& layout, MarkerCapture& capture) const {
  MW_ASSIGN_OR_RETURN(const std::optional<int64_t> used, count_parameter("EVENT", "USED"));
  if (!used || *used == 0) return {};
  const size_t count = static_cast<size_t>(*used);
  const Parameter* times = find("EVENT", "TIMES");
  if (!times || times->type == -1 || times->count < 2 * count) {
    return error_at(times ? times->data : find("EVENT", "USED")->data,
                    "EVENT:TIMES holds " + std::to_string(times && times->type != -1 ? times->count / 2 : 0) +
                        " times for the " + std::to_string(count) + " events of EVENT:USED");
  }
  const std::vector<std::string> labels = string_list("EVENT", "LABELS", count);
  const std::vector<std::string> contexts = string_list("EVENT", "CONTEXTS", count);
  const double first_frame_time = (layout.first_frame - 1) / layout.rate;
  for (size_t k = 0; k < count; ++k) {
    const double seconds = element(*times, 2 * k) * 60.0 + element(*times, 2 * k + 1);
    if (!std::isfinite(seconds)) {
      return error_at(times->data + 8 * k, "the time of event " + std::to_string(k + 1) + " is not a finite number");
    }
    capture.events.push_back({labels[k], contexts[k], seconds - first_frame_time});
  }
  return {};
}

void C3dReader::read_frames(const Layout& layout, MarkerCapture& capture) const {
  const size_t markers = static_cast<size_t>(layout.points);
  const size_t frames = static_cast<size_t>(layout.frames);
  capture.positions.assign(frames * markers * 3, 0.0f);
  capture.samples.assign(frames * markers, MarkerSample::Missing);
  capture.residuals_m.assign(frames * markers, -1.0f);
  const size_t word = layout.float_data ? 4 : 2;
  for (size_t f = 0; f < frames; ++f) {
    const size_t frame_at = layout.data_offset + f * layout.frame_bytes;
    for (size_t m = 0; m < markers; ++m) {
      const size_t at = frame_at + m * 4 * word;
      double v[4];
      for (size_t c = 0; c < 4; ++c) v[c] = layout.float_data ? numbers_.f32(at + 4 * c) : numbers_.i16(at + 2 * c);
      // Missing: a negative (or NaN) residual word, a coordinate no number, or all zero with no residual and no
      // camera, as some exporters write a gap.
      const bool zero = v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 0;
      if (!(v[3] >= 0) || zero || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
      const size_t k = f * markers + m;
      const unsigned residual = static_cast<unsigned>(std::min(v[3], 65535.0)) & 0xffu;  // the high byte: cameras
      capture.samples[k] = MarkerSample::Measured;
      capture.residuals_m[k] = static_cast<float>(residual * layout.residual_factor);
      const double x = v[0] * layout.coordinate_factor, y = v[1] * layout.coordinate_factor;
      const double z = v[2] * layout.coordinate_factor;
      float* out = &capture.positions[3 * k];
      out[0] = static_cast<float>(x);
      out[1] = static_cast<float>(layout.y_up ? y : z);
      out[2] = static_cast<float>(layout.y_up ? z : -y);
    }
  }
}

Result<MarkerCapture> C3dReader::read() {
  MW_TRY(read_start());
  MW_TRY(read_parameters());
  Layout layout;
  MW_TRY(read_points(layout));
  MW_TRY(read_units(layout));
  MW_TRY(read_frame_count(layout));
  MW_TRY(read_analog(layout));
  MW_TRY(check_frames_fit(layout));
  MarkerCapture capture;
  const size_t markers = static_cast<size_t>(layout.points);
  capture.marker_names = string_list("POINT", "LABELS", markers);
  for (size_t m = 0; m < markers; ++m) {
    if (capture.marker_names[m].empty()) capture.marker_names[m] = "Marker_" + std::to_string(m + 1);
  }
  capture.descriptions = string_list("POINT", "DESCRIPTIONS", markers);
  capture.frame_rate = layout.rate;
  capture.frame_count = static_cast<int>(layout.frames);
  capture.first_frame = layout.first_frame;
  capture.source_up_axis = layout.y_up ? "Y" : "Z";
  if (const Parameter* company = find("MANUFACTURER", "COMPANY")) {
    const std::vector<std::string> texts = strings(*company);
    if (!texts.empty()) capture.system = texts.front();
  }
  capture.analog_channel_count = layout.analog_channels;
  MW_TRY(read_events(layout, capture));
  read_frames(layout, capture);
  return capture;
}

}  // namespace

Result<MarkerCapture> read_c3d(std::string_view bytes, std::string_view file_name) {
  return C3dReader(bytes, file_name).read();
}

}  // namespace mw
