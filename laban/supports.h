// The support columns and turn signs of a generated score: steps from foot contact, their direction from the travel
// of the centre of gravity, their level from its height, holds while standing, jumps as empty supports, and turns
// with their amount and the foot they turn on.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "laban/body_frame.h"
#include "laban/score.h"

namespace mw {

struct SupportOptions {
  // A foot is on the floor when its lowest point (toe or ankle) is within contact_height_m of the floor and that
  // point moves slower than contact_speed_m_s (the segmenter's contact test).
  double contact_height_m = 0.10;
  double contact_speed_m_s = 0.40;
  // Speeds for the contact test are smoothed lightly (a hop's flight lasts a tenth of a second).
  double contact_smoothing_s = 0.03;
  // A pivot: a foot near the floor while the other is lifted by more than gesture_height_m carries the weight even
  // when it turns faster (its toe circles the pivot) than contact_speed_m_s, up to pivot_speed_m_s.
  double gesture_height_m = 0.20;
  double pivot_speed_m_s = 1.0;
  // Contacts and flights shorter than this are noise (a foot brushing the floor, a heel bouncing).
  double min_contact_s = 0.05;
  // A step lasts until the next step, the foot's lifting, or this long at most: what follows is a hold.
  double max_step_s = 0.5;
  // A hold shorter than this is not written (the weight is passing on to the next step).
  double min_hold_s = 0.15;
  // Travel of the centre of gravity over the step below this fraction of the leg's length is a step in place.
  double place_travel_legs = 0.20;
  // Level: below standing height by low_drop_legs leg lengths is low (bent legs), above it by high_rise_legs high
  // (on the ball of the foot).
  double low_drop_legs = 0.07;
  double high_rise_legs = 0.045;
  // A turn: the heading turns faster than turn_rate_rad_s (after smoothing) and by at least turn_threshold_rad.
  double turn_rate_rad_s = 0.8;
  double turn_threshold_rad = 0.5235987755982988;  // 30 degrees
};

// Per frame, for each foot: its lowest point's height and speed (the lower of the ankle and the toe).
struct FootTrack {
  std::vector<float> lowest_y;
  std::vector<float> speed_m_s;
};

struct SupportInput {
  int frames = 0;
  double frame_rate = 0.0;
  std::vector<Eigen::Vector3f> centre;  // the centre of gravity, approximated by the pelvis centre
  std::vector<BodyFrame> pelvis;        // the body's facing
  std::array<FootTrack, 2> feet;        // left, right
  float leg_length_m = 0.9f;
};

struct Supports {
  std::vector<Symbol> steps;  // support.left and support.right symbols
  std::vector<Hold> holds;
  std::array<std::vector<bool>, 2> contact;  // per frame, left and right, after debouncing
};

// Contact per frame of each foot, debounced (runs shorter than min_contact_s are absorbed by their neighbours).
std::array<std::vector<bool>, 2> foot_contacts(const SupportInput& input, const SupportOptions& options);

// Steps at each touchdown (and a starting position for the feet on the floor at frame 0). A step lasts until the
// next touchdown of either foot, its own lifting, or max_step_s; its direction is the horizontal travel of the
// centre of gravity over it, seen from the body's facing at the touchdown (place when shorter than
// place_travel_legs); its level the centre's mean height over the step against standing height (the median height
// with both feet down). Holds fill the time a foot stays down with no step being made; with no foot down the
// support columns stay empty (a jump).
Supports notate_supports(const SupportInput& input, const SupportOptions& options);

// Turn signs from the heading (radians, unwrapped, counter-clockwise seen from above positive): runs where the
// smoothed heading turns faster than turn_rate_rad_s one way, by at least turn_threshold_rad, with the amount
// rounded to the nearest eighth of a turn. The turning foot: the one on the floor for most of the run (both, or
// air when neither is).
std::vector<Turn> notate_turns(const std::vector<double>& yaw_rad, const std::array<std::vector<bool>, 2>& contact,
                               double frame_rate, const SupportOptions& options);

// An amount rounded to the nearest eighth of a turn (0 when below a sixteenth).
double nearest_eighth_rad(double angle_rad);

}  // namespace mw
