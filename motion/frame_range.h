// A range of frames, half-open: [begin, end), as DESIGN fixes every range in the library and its files.
#pragma once

namespace mw {

struct FrameRange {
  int begin = 0;  // the first frame in the range
  int end = 0;    // one past the last frame

  int frame_count() const { return end - begin; }
  bool empty() const { return end <= begin; }
  bool contains(int frame) const { return frame >= begin && frame < end; }
  // In seconds at `frame_rate` (frames per second).
  double begin_s(double frame_rate) const { return begin / frame_rate; }
  double end_s(double frame_rate) const { return end / frame_rate; }
  friend bool operator==(const FrameRange&, const FrameRange&) = default;
};

}  // namespace mw
