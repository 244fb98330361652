#include "laban/supports.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "laban/key_poses.h"
#include "motion/smoothing.h"

namespace mw {
namespace {

float percentile(std::vector<float> values, double q) {
  if (values.empty()) return 0.0f;
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

// Runs of `value` shorter than min_frames that have the other value on both sides flip to it.
void absorb_short_runs(std::vector<bool>& mask, bool value, int min_frames) {
  const int n = static_cast<int>(mask.size());
  int f = 0;
  while (f < n) {
    int end = f;
    while (end < n && mask[end] == mask[f]) ++end;
    if (mask[f] == value && end - f < min_frames && f > 0 && end < n) {
      for (int g = f; g < end; ++g) mask[g] = !value;
    }
    f = end;
  }
}

struct Run {
  int begin = 0, end = 0;  // [begin, end)
};

std::vector<Run> runs_of(const std::vector<bool>& mask) {
  std::vector<Run> out;
  const int n = static_cast<int>(mask.size());
  for (int f = 0; f < n;) {
    if (!mask[f]) {
      ++f;
      continue;
    }
    int end = f;
    while (end < n && mask[end]) ++end;
    out.push_back({f, end});
    f = end;
  }
  return out;
}

// The level of a step from the centre's mean height over [begin, end) against standing height.
Level step_level(const SupportInput& input, const SupportOptions& options, float standing_y, int begin, int end) {
  double sum = 0;
  for (int f = begin; f < end; ++f) sum += input.centre[f].y();
  const double mean = sum / std::max(1, end - begin);
  if (mean < standing_y - options.low_drop_legs * input.leg_length_m) return Level::Low;
  if (mean > standing_y + options.high_rise_legs * input.leg_length_m) return Level::High;
  return Level::Middle;
}

// Where the centre travels over [from, end), seen from the body's facing at `facing_frame`.
Direction step_direction(const SupportInput& input, const SupportOptions& options, int from, int end,
                         int facing_frame) {
  Eigen::Vector3f travel = input.centre[std::max(from, end - 1)] - input.centre[from];
  travel.y() = 0;
  Eigen::Vector3f body = input.pelvis[facing_frame].to_body(travel);
  body.z() = 0;
  if (body.norm() < options.place_travel_legs * input.leg_length_m) return Direction::Place;
  return quantize(SphericalAngles{std::numbers::pi_v<float> / 2, std::atan2(body.y(), body.x())}).direction;
}

// Standing height: the centre's median height with both feet down (else with any foot down).
float standing_height(const SupportInput& input, const std::array<std::vector<bool>, 2>& contact) {
  std::vector<float> both, any;
  for (int f = 0; f < input.frames; ++f) {
    if (contact[0][f] && contact[1][f]) both.push_back(input.centre[f].y());
    if (contact[0][f] || contact[1][f]) any.push_back(input.centre[f].y());
  }
  return percentile(!both.empty() ? both : any, 0.5);
}

// The runs with neither foot down.
std::vector<Run> flights_of(const std::array<std::vector<bool>, 2>& contact, int frames) {
  std::vector<bool> airborne(frames);
  for (int f = 0; f < frames; ++f) airborne[f] = !contact[0][f] && !contact[1][f];
  return runs_of(airborne);
}

// Lift-offs of each foot (the frame after it leaves the floor), in order.
std::vector<int> lift_offs_of(const std::array<std::vector<bool>, 2>& contact, int frames) {
  std::vector<int> lift_offs;
  for (int k = 0; k < 2; ++k) {
    for (const Run& run : runs_of(contact[k])) {
      if (run.end < frames) lift_offs.push_back(run.end);
    }
  }
  std::sort(lift_offs.begin(), lift_offs.end());
  return lift_offs;
}

// What the steps of both feet are found from.
struct StepContext {
  const SupportInput& input;
  const SupportOptions& options;
  int max_step = 1;  // frames
  float standing_y = 0;
  std::vector<int> lift_offs;
  std::vector<Run> flights;
};

// The frames of a step, [begin, end), and the frame its travel is measured from.
struct StepFrames {
  int begin = 0, end = 0, travel_from = 0;
};

// The step at the touchdown that starts contact run r. It begins when the foot left the floor (its swing is part
// of the step), not before the body's last landing and not more than max_step before the touchdown; it ends when
// the foot lifts, at the next lift-off of either foot, or max_step after the touchdown.
StepFrames step_frames(const StepContext& context, const std::vector<Run>& contacts, size_t r) {
  const int touchdown = contacts[r].begin;
  int begin = r > 0 ? contacts[r - 1].end : 0;
  int travel_from = begin;
  for (const Run& flight : context.flights) {
    if (flight.end <= touchdown && flight.end > begin) {
      begin = flight.end;
      travel_from = flight.begin;  // a landing travels from the take-off
    }
  }
  begin = std::max(begin, touchdown - context.max_step);
  travel_from = std::min(travel_from, begin);
  int end = std::min(contacts[r].end, touchdown + context.max_step);
  const auto next = std::upper_bound(context.lift_offs.begin(), context.lift_offs.end(), touchdown);
  if (next != context.lift_offs.end()) end = std::min(end, *next);
  return {begin, end, travel_from};
}

// The steps of foot k (0 left, 1 right), one at each touchdown; the frames they take are marked in `stepping`.
void add_steps(const StepContext& context, int k, const std::vector<bool>& contact, std::vector<Symbol>& steps,
               std::vector<bool>& stepping) {
  const SupportInput& input = context.input;
  const double rate = input.frame_rate;
  const BodyPart part = k == 0 ? BodyPart::SupportLeft : BodyPart::SupportRight;
  const std::vector<Run> contacts = runs_of(contact);
  for (size_t r = 0; r < contacts.size(); ++r) {
    const int touchdown = contacts[r].begin;
    const auto [begin, end, travel_from] = step_frames(context, contacts, r);
    if (end <= begin) continue;
    Symbol step;
    step.part = part;
    step.direction = step_direction(input, context.options, travel_from, end, touchdown);
    step.level = step_level(input, context.options, context.standing_y, begin, end);
    step.start_s = begin / rate;
    step.duration_s = (end - begin) / rate;
    steps.push_back(step);
    for (int f = begin; f < end; ++f) stepping[f] = true;
  }
}

// Steps of one foot may not overlap (a swing that began while the previous step still ran): cut the earlier.
void cut_overlapping_steps(std::vector<Symbol>& steps) {
  std::sort(steps.begin(), steps.end(), [](const Symbol& a, const Symbol& b) {
    return a.part != b.part ? a.part < b.part : a.start_s < b.start_s;
  });
  for (size_t i = 1; i < steps.size(); ++i) {
    Symbol& before = steps[i - 1];
    if (before.part == steps[i].part && before.end_s() > steps[i].start_s) {
      before.duration_s = steps[i].start_s - before.start_s;
    }
  }
  std::erase_if(steps, [](const Symbol& s) { return s.duration_s <= 1e-9; });
}

// Holds: a foot stays down while no step is being made.
std::vector<Hold> notate_holds(const SupportInput& input, const SupportOptions& options,
                               const std::array<std::vector<bool>, 2>& contact, const std::vector<bool>& stepping) {
  const int frames = input.frames;
  const double rate = input.frame_rate;
  const int min_hold = std::max(1, static_cast<int>(std::lround(options.min_hold_s * rate)));
  std::vector<Hold> holds;
  for (int k = 0; k < 2; ++k) {
    std::vector<bool> holding(frames);
    for (int f = 0; f < frames; ++f) holding[f] = contact[k][f] && !stepping[f];
    for (const Run& run : runs_of(holding)) {
      if (run.end - run.begin < min_hold) continue;
      holds.push_back(Hold{k == 0 ? BodyPart::SupportLeft : BodyPart::SupportRight, run.begin / rate,
                           (run.end - run.begin) / rate});
    }
  }
  return holds;
}

}  // namespace

double nearest_eighth_rad(double angle_rad) {
  const double eighth = std::numbers::pi / 4;
  return std::round(angle_rad / eighth) * eighth;
}

std::array<std::vector<bool>, 2> foot_contacts(const SupportInput& input, const SupportOptions& options) {
  std::vector<float> lows(input.frames);
  for (int f = 0; f < input.frames; ++f) lows[f] = std::min(input.feet[0].lowest_y[f], input.feet[1].lowest_y[f]);
  const float floor_y = percentile(lows, 0.05);
  const int min_frames = std::max(1, static_cast<int>(std::lround(options.min_contact_s * input.frame_rate)));
  std::array<std::vector<bool>, 2> contact;
  for (int k = 0; k < 2; ++k) {
    const FootTrack& foot = input.feet[k];
    contact[k].resize(input.frames);
    const FootTrack& other = input.feet[1 - k];
    for (int f = 0; f < input.frames; ++f) {
      const bool near = foot.lowest_y[f] - floor_y < options.contact_height_m;
      const bool pivot = other.lowest_y[f] - floor_y > options.gesture_height_m;
      contact[k][f] = near && foot.speed_m_s[f] < (pivot ? options.pivot_speed_m_s : options.contact_speed_m_s);
    }
    absorb_short_runs(contact[k], false, min_frames);  // a heel bouncing does not lift the foot
    absorb_short_runs(contact[k], true, min_frames);   // a swing brushing the floor is no step
  }
  return contact;
}

Supports notate_supports(const SupportInput& input, const SupportOptions& options) {
  Supports out;
  out.contact = foot_contacts(input, options);
  const StepContext context{
      .input = input,
      .options = options,
      .max_step = std::max(1, static_cast<int>(std::lround(options.max_step_s * input.frame_rate))),
      .standing_y = standing_height(input, out.contact),
      .lift_offs = lift_offs_of(out.contact, input.frames),
      .flights = flights_of(out.contact, input.frames),
  };

  std::vector<bool> stepping(input.frames, false);
  for (int k = 0; k < 2; ++k) add_steps(context, k, out.contact[k], out.steps, stepping);
  cut_overlapping_steps(out.steps);
  out.holds = notate_holds(input, options, out.contact, stepping);
  return out;
}

std::vector<Turn> notate_turns(const std::vector<double>& yaw_rad, const std::array<std::vector<bool>, 2>& contact,
                               double frame_rate, const SupportOptions& options) {
  const int frames = static_cast<int>(yaw_rad.size());
  std::vector<Turn> out;
  if (frames < 3) return out;
  std::vector<float> yaw(yaw_rad.begin(), yaw_rad.end());
  yaw = smooth_gaussian(yaw, 0.05 * frame_rate);
  // +1 turning left, -1 right, 0 still, per frame.
  std::vector<int> way(frames, 0);
  for (int f = 0; f < frames; ++f) {
    const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
    const double rate = (yaw[b] - yaw[a]) * frame_rate / std::max(1, b - a);
    if (std::abs(rate) > options.turn_rate_rad_s) way[f] = rate > 0 ? 1 : -1;
  }
  // Pauses shorter than this within a turn one way do not end it.
  const int bridge = std::max(1, static_cast<int>(std::lround(0.15 * frame_rate)));
  int f = 0;
  while (f < frames) {
    if (way[f] == 0) {
      ++f;
      continue;
    }
    const int sign = way[f];
    int end = f + 1;
    for (int g = f + 1; g < frames && g <= end + bridge; ++g) {
      if (way[g] == -sign) break;
      if (way[g] == sign) end = g + 1;
    }
    const double amount = (yaw[std::min(end, frames - 1)] - yaw[f]) * sign;
    if (amount >= options.turn_threshold_rad) {
      Turn turn;
      turn.direction = sign > 0 ? TurnDirection::Left : TurnDirection::Right;
      turn.angle_rad = std::max(std::numbers::pi / 4, nearest_eighth_rad(amount));
      turn.start_s = f / frame_rate;
      turn.duration_s = std::max(1, end - f) / frame_rate;
      int down[2] = {0, 0};
      for (int g = f; g < end; ++g) {
        for (int k = 0; k < 2; ++k) down[k] += contact[k][g] ? 1 : 0;
      }
      const int half = (end - f + 1) / 2;
      const bool left = down[0] >= half, right = down[1] >= half;
      turn.support = left && right ? TurnSupport::Both
                     : left        ? TurnSupport::Left
                     : right       ? TurnSupport::Right
                                   : TurnSupport::Air;
      out.push_back(turn);
    }
    f = end;
  }
  return out;
}

}  // namespace mw
