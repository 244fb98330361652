// Marker captures as optical studios export them (C3D, Qualisys TSV): labelled 3-D points per frame, each present or
// missing in each frame. Converted once, at read: metres, +Y up (a Z-up lab's (x, y, z) becomes (x, z, -y)).
#pragma once

#include <string>
#include <vector>

namespace mw {

// What a marker's sample in one frame is: measured by the cameras, missing (occluded, or residual < 0 in C3D), or
// filled by gap filling (markers/gap_fill.h), never passed off as measured.
enum class MarkerSample : unsigned char { Missing = 0, Measured = 1, Filled = 2 };

// An event the file records (C3D EVENT: heel strikes, toe offs).
struct MarkerEvent {
  std::string label;    // "LHS"
  std::string context;  // "Left", or "" when the file gives none
  double time_s = 0.0;  // seconds from the first frame
};

struct MarkerCapture {
  std::vector<std::string> marker_names;  // labels as the file gives them, trimmed ("boite:gauche_ext", "L_IAS")
  std::vector<std::string> descriptions;  // one per marker, "" when none
  double frame_rate = 0.0;                // frames per second
  int frame_count = 0;
  int first_frame = 1;                // the file's number of its first frame (C3D header word 4)
  std::vector<float> positions;       // [frames x markers x 3], metres, +Y up; 0 where Missing
  std::vector<MarkerSample> samples;  // [frames x markers]
  std::vector<float> residuals_m;     // [frames x markers], the file's residual in metres (C3D), or empty
  std::vector<MarkerEvent> events;
  std::string source_up_axis = "Z";  // the file's up axis before conversion: "Z" or "Y"
  std::string system;                // "Vicon", "Qualisys", ... from the file (C3D MANUFACTURER:COMPANY), or ""
  int analog_channel_count = 0;      // analog channels the file holds (kept in the original, not read)

  int marker_count() const { return static_cast<int>(marker_names.size()); }
  const float* position(int frame, int marker) const { return &positions[3 * (frame * marker_count() + marker)]; }
  float* position(int frame, int marker) { return &positions[3 * (frame * marker_count() + marker)]; }
  MarkerSample sample(int frame, int marker) const { return samples[frame * marker_count() + marker]; }
  MarkerSample& sample(int frame, int marker) { return samples[frame * marker_count() + marker]; }
  bool has_position(int frame, int marker) const { return sample(frame, marker) != MarkerSample::Missing; }
};

}  // namespace mw
