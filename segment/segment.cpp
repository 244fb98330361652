#include "segment/segment.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <limits>

#include "segment/impl/detectors.h"

namespace mw {
namespace {

std::string number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("null");
}

constexpr SegmentMethod kSegmentMethods[] = {SegmentMethod::Energy, SegmentMethod::Ppca, SegmentMethod::Partition};

// The first frame whose signals hold a value that is not finite (a motion built in code can hold one; the file
// readers refuse them), or -1.
int first_non_finite_frame(const BodySignals& signals) {
  auto finite = [](const std::vector<float>& values, size_t per_frame, int frame) {
    for (size_t k = 0; k < per_frame; ++k) {
      if (!std::isfinite(values[static_cast<size_t>(frame) * per_frame + k])) return false;
    }
    return true;
  };
  for (int f = 0; f < signals.frame_count; ++f) {
    if (!finite(signals.pose_features, static_cast<size_t>(signals.feature_count), f) ||
        !finite(signals.energy, 1, f) ||
        (!signals.root_track.empty() && !finite(signals.root_track, BodySignals::kRootTrackValues, f))) {
      return f;
    }
  }
  return -1;
}

std::string field_error(std::string_view field, std::string_view constraint, double value) {
  return "segment option " + std::string(field) + " must be " + std::string(constraint) + " (got " + number(value) +
         ")";
}

}  // namespace

std::string_view segment_method_name(SegmentMethod method) {
  switch (method) {
    case SegmentMethod::Energy:
      return "energy";
    case SegmentMethod::Ppca:
      return "ppca";
    case SegmentMethod::Partition:
      return "partition";
  }
  return "energy";
}

std::optional<SegmentMethod> parse_segment_method(std::string_view name) {
  for (SegmentMethod method : kSegmentMethods) {
    if (name == segment_method_name(method)) return method;
  }
  return std::nullopt;
}

std::span<const PartitionField> partition_fields() {
  static constexpr PartitionField kFields[] = {{"penalty", &PartitionOptions::penalty},
                                               {"step_s", &PartitionOptions::step_s},
                                               {"noise_floor", &PartitionOptions::noise_floor},
                                               {"pose_smoothing_s", &PartitionOptions::pose_smoothing_s},
                                               {"trunk_weight", &PartitionOptions::trunk_weight},
                                               {"arm_weight", &PartitionOptions::arm_weight},
                                               {"leg_weight", &PartitionOptions::leg_weight},
                                               {"travel_window_s", &PartitionOptions::travel_window_s},
                                               {"travel_weight", &PartitionOptions::travel_weight},
                                               {"turn_window_s", &PartitionOptions::turn_window_s},
                                               {"turn_weight", &PartitionOptions::turn_weight},
                                               {"speed_window_s", &PartitionOptions::speed_window_s},
                                               {"speed_weight", &PartitionOptions::speed_weight},
                                               {"energy_weight", &PartitionOptions::energy_weight},
                                               {"placement_reach_s", &PartitionOptions::placement_reach_s},
                                               {"placement_tolerance", &PartitionOptions::placement_tolerance}};
  return kFields;
}

std::vector<std::string> segment_method_names() {
  std::vector<std::string> names;
  for (SegmentMethod method : kSegmentMethods) names.emplace_back(segment_method_name(method));
  return names;
}

SegmentOptions default_segment_options(SegmentMethod method) {
  SegmentOptions options;
  options.method = method;
  if (method == SegmentMethod::Ppca) {
    options.min_length_s = 2.0;
    options.max_length_s = 60.0;
  }
  if (method == SegmentMethod::Partition) {
    options.min_length_s = 1.5;
    options.max_length_s = 20.0;
  }
  return options;
}

Status check_segment_lengths(const SegmentOptions& options) {
  if (!std::isfinite(options.min_length_s) || options.min_length_s <= 0) {
    return Error{field_error("min_length_s", "> 0", options.min_length_s)};
  }
  if (!std::isfinite(options.max_length_s) || options.max_length_s < 2.0 * options.min_length_s) {
    return Error{field_error("max_length_s",
                             "at least twice min_length_s (" + number(options.min_length_s) +
                                 " s), so that every take can be cut into units within both",
                             options.max_length_s)};
  }
  return {};
}

Status check_segment_options(const SegmentOptions& options) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  MW_TRY(check_segment_lengths(options));
  const EnergyOptions& e = options.energy;
  if (!std::isfinite(e.smoothing_s) || e.smoothing_s < 0) {
    return Error{field_error("smoothing_s", ">= 0", e.smoothing_s)};
  }
  if (!positive(e.window_s)) return Error{field_error("window_s", "> 0", e.window_s)};
  if (!(e.min_depth > 0 && e.min_depth < 1)) return Error{field_error("min_depth", "in (0, 1)", e.min_depth)};
  if (!std::isfinite(e.activity_floor) || e.activity_floor < 0) {
    return Error{field_error("activity_floor", ">= 0", e.activity_floor)};
  }
  const PpcaOptions& p = options.ppca;
  if (!positive(p.window_s)) return Error{field_error("ppca window_s", "> 0", p.window_s)};
  if (!positive(p.step_s) || p.step_s > p.window_s) {
    return Error{field_error("step_s", "> 0 and at most window_s", p.step_s)};
  }
  if (!(p.variance_kept > 0 && p.variance_kept <= 1)) {
    return Error{field_error("variance_kept", "in (0, 1]", p.variance_kept)};
  }
  if (!positive(p.threshold)) return Error{field_error("threshold", "> 0", p.threshold)};
  if (!(p.rise_fraction > 0 && p.rise_fraction <= 1)) {
    return Error{field_error("rise_fraction", "in (0, 1]", p.rise_fraction)};
  }
  if (!positive(p.noise_floor)) return Error{field_error("noise_floor", "> 0", p.noise_floor)};
  if (!std::isfinite(p.localise_s) || p.localise_s < 0) {
    return Error{field_error("localise_s", ">= 0", p.localise_s)};
  }
  if (options.method == SegmentMethod::Partition) {  // the other methods do not read these
    const PartitionOptions& q = options.partition;
    if (!positive(q.penalty)) return Error{field_error("partition penalty", "> 0", q.penalty)};
    if (!positive(q.step_s) || q.step_s > options.min_length_s / 2) {
      return Error{field_error("partition step_s", "> 0 and at most half of min_length_s", q.step_s)};
    }
    if (!positive(q.noise_floor)) return Error{field_error("partition noise_floor", "> 0", q.noise_floor)};
    for (auto [name, value] :
         {std::pair{"travel_window_s", q.travel_window_s}, std::pair{"turn_window_s", q.turn_window_s},
          std::pair{"speed_window_s", q.speed_window_s}}) {
      if (!positive(value)) return Error{field_error(std::string("partition ") + name, "> 0", value)};
    }
    if (!std::isfinite(q.pose_smoothing_s) || q.pose_smoothing_s < 0) {
      return Error{field_error("partition pose_smoothing_s", ">= 0", q.pose_smoothing_s)};
    }
    for (auto [name, value] : {std::pair{"trunk_weight", q.trunk_weight}, std::pair{"arm_weight", q.arm_weight},
                               std::pair{"leg_weight", q.leg_weight}, std::pair{"travel_weight", q.travel_weight},
                               std::pair{"turn_weight", q.turn_weight}, std::pair{"speed_weight", q.speed_weight},
                               std::pair{"energy_weight", q.energy_weight}}) {
      if (!std::isfinite(value) || value < 0)
        return Error{field_error(std::string("partition ") + name, ">= 0", value)};
    }
    if (!std::isfinite(q.placement_reach_s) || q.placement_reach_s < 0) {
      return Error{field_error("partition placement_reach_s", ">= 0", q.placement_reach_s)};
    }
    if (!std::isfinite(q.placement_tolerance) || q.placement_tolerance < 0) {
      return Error{field_error("partition placement_tolerance", ">= 0", q.placement_tolerance)};
    }
  }
  return {};
}

std::string to_json(const SegmentOptions& options) {
  std::string out = "{\"method\":\"" + std::string(segment_method_name(options.method)) + "\"";
  auto add = [&out](std::string_view name, double value) { out += ",\"" + std::string(name) + "\":" + number(value); };
  add("min_length_s", options.min_length_s);
  add("max_length_s", options.max_length_s);
  add("smoothing_s", options.energy.smoothing_s);
  if (options.method == SegmentMethod::Energy) {
    add("window_s", options.energy.window_s);
    add("min_depth", options.energy.min_depth);
    add("activity_floor", options.energy.activity_floor);
  } else if (options.method == SegmentMethod::Partition) {
    for (const PartitionField& field : partition_fields()) add(field.name, options.partition.*field.member);
  } else {
    add("window_s", options.ppca.window_s);
    add("step_s", options.ppca.step_s);
    add("variance_kept", options.ppca.variance_kept);
    add("threshold", options.ppca.threshold);
    add("rise_fraction", options.ppca.rise_fraction);
    add("noise_floor", options.ppca.noise_floor);
    if (options.ppca.localise_s > 0) add("localise_s", options.ppca.localise_s);  // off by default: not recorded
  }
  return out + "}";
}

UnitLengthFrames unit_length_frames(const SegmentOptions& options, double frame_rate) {
  UnitLengthFrames out;
  // Clamped to impl::kFrameLimit, so that a huge length is no undefined conversion.
  const double limit = impl::kFrameLimit;
  out.min_frames = std::max(1, static_cast<int>(std::min(std::ceil(options.min_length_s * frame_rate - 1e-9), limit)));
  out.max_frames = std::max(2 * out.min_frames - 1,
                            static_cast<int>(std::min(std::floor(options.max_length_s * frame_rate + 1e-9), limit)));
  return out;
}

std::vector<SegmentUnit> Segmentation::units(int frame_count) const {
  std::vector<SegmentUnit> out;
  int begin = 0;
  for (int boundary : boundaries) {
    out.push_back({begin, boundary});
    begin = boundary;
  }
  if (frame_count > begin) out.push_back({begin, frame_count});
  return out;
}

std::vector<int> choose_boundaries(const std::vector<float>& cut_cost, int min_frames, int max_frames) {
  const int n = static_cast<int>(cut_cost.size());
  min_frames = std::max(1, min_frames);
  max_frames = std::max(max_frames, 2 * min_frames - 1);
  if (n < 2 * min_frames) return {};
  // best[t]: the least total cost of cutting frames [0, t) into units within the lengths, t itself a boundary.
  constexpr double kUnreachable = std::numeric_limits<double>::infinity();
  std::vector<double> best(n + 1, kUnreachable);
  std::vector<int> previous(n + 1, -1);
  best[0] = 0.0;
  std::deque<int> window;  // boundaries s in [t - max, t - min], best[] increasing from the front
  for (int t = min_frames; t <= n; ++t) {
    const int entering = t - min_frames;
    if (best[entering] < kUnreachable) {
      while (!window.empty() && best[window.back()] > best[entering]) window.pop_back();
      window.push_back(entering);
    }
    while (!window.empty() && window.front() < t - max_frames) window.pop_front();
    if (window.empty()) continue;
    best[t] = best[window.front()] + (t < n ? cut_cost[t] : 0.0);
    previous[t] = window.front();
  }
  std::vector<int> boundaries;
  if (best[n] == kUnreachable) return boundaries;
  for (int t = previous[n]; t > 0; t = previous[t]) boundaries.push_back(t);
  std::reverse(boundaries.begin(), boundaries.end());
  return boundaries;
}

Result<Segmentation> segment_signals(const BodySignals& signals, const SegmentOptions& options) {
  if (auto status = check_segment_options(options); !status) return status.error();
  if (const int bad = first_non_finite_frame(signals); bad >= 0) {
    return Error{"segment: frame " + std::to_string(bad) + " of the motion holds a value that is not finite"};
  }
  Segmentation segmentation;
  std::vector<float> costs;
  switch (options.method) {
    case SegmentMethod::Energy:
      costs = impl::energy_cut_costs(signals, options, segmentation.curve);
      break;
    case SegmentMethod::Ppca:
      costs = impl::ppca_cut_costs(signals, options, segmentation.curve);
      break;
    case SegmentMethod::Partition:
      costs = impl::partition_cut_costs(signals, options, segmentation.curve);
      break;
  }
  const UnitLengthFrames lengths = unit_length_frames(options, signals.frame_rate);
  segmentation.boundaries = choose_boundaries(costs, lengths.min_frames, lengths.max_frames);
  return segmentation;
}

Result<Segmentation> segment_motion(const Skeleton& skeleton, const Motion& motion, const SegmentOptions& options) {
  if (auto status = check_segment_options(options); !status) return status.error();
  auto signals = body_signals(skeleton, motion);
  if (!signals) return signals.error();
  return segment_signals(*signals, options);
}

namespace impl {

int frames_from_seconds(double seconds, double frame_rate, int at_least) {
  // Clamped, so that a huge time neither wraps nor overflows when added to a frame index.
  const double frames = std::min(std::round(seconds * frame_rate), static_cast<double>(kFrameLimit));
  return std::max(at_least, static_cast<int>(frames));
}

std::vector<float> forced_cut_costs(const std::vector<float>& smoothed_energy) {
  float peak = 0.0f;
  for (float e : smoothed_energy) peak = std::max(peak, e);
  std::vector<float> costs(smoothed_energy.size(), 1.0f);
  if (peak > 0) {
    for (size_t i = 0; i < costs.size(); ++i) costs[i] = 1.0f + smoothed_energy[i] / peak;
  }
  return costs;
}

}  // namespace impl
}  // namespace mw
