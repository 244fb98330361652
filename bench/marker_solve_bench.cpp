// Marker-solve benchmark (issue 25): solving the standard skeleton from 41 markers (the cmu-41 set) over an hour of
// 120 fps capture, as a ratio to reading the same hour as the BVH the solve gives, both measured in one run.
//
//   marker_solve_bench [--take FILE.bvh] [--minutes M] [--set NAME] [--threads N]
//
// The take (default data/bvh/cmu131/131_03.bvh, 120 fps) is retargeted onto the standard skeleton and repeated for
// M minutes (default 60); the set's markers are placed on it with 2 mm of noise. The solve is timed whole
// (seeding pass, calibration and per-frame inverse kinematics on N threads, default the machine's cores); the
// solved motion is written as BVH and read_bvh of that text (in memory) is timed too.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "bench/bench_support.h"
#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "markers/marker_set.h"
#include "markers/marker_solve.h"
#include "motion/bvh.h"
#include "motion/motion_file.h"

namespace {

using mw::bench::Clock;
using mw::bench::repeat_to;
using mw::bench::seconds_since;

int fail(const std::string& message) {
  std::fprintf(stderr, "marker_solve_bench: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string take_path = std::string(MW_SOURCE_DIR) + "/data/bvh/cmu131/131_03.bvh";
  std::string set_name = "cmu-41";
  double minutes = 60.0;
  mw::MarkerSolveOptions options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--take") {
      take_path = argv[i + 1];
    } else if (flag == "--minutes") {
      minutes = std::atof(argv[i + 1]);
    } else if (flag == "--set") {
      set_name = argv[i + 1];
    } else if (flag == "--threads") {
      options.threads = std::atoi(argv[i + 1]);
    } else {
      return fail("unknown option " + flag);
    }
  }
  auto take = mw::read_skeleton_motion(take_path);
  if (!take) return fail(take.error().message);
  auto standard = mw::retarget_to_standard(take->skeleton, take->motion, {}, take_path);
  if (!standard) return fail(standard.error().message);
  auto set = mw::load_marker_set(set_name);
  if (!set) return fail(set.error().message);
  const mw::Motion long_motion = repeat_to(standard->motion, minutes * 60.0);
  mw::MarkerCapture capture = mw::place_markers(mw::standard_skeleton(), long_motion, *set);
  std::mt19937 random(25);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  for (float& value : capture.positions) value += noise(random);
  const mw::MarkerSetMatch match = mw::match_marker_set(*set, capture.marker_names);
  std::printf("%s: %d markers of %s at %.0f fps, %d frames (%.1f min)\n", take_path.c_str(), match.matched,
              set->name.c_str(), capture.frame_rate, capture.frame_count,
              capture.frame_count / capture.frame_rate / 60);
  std::fflush(stdout);
  const Clock::time_point started = Clock::now();
  auto solved = mw::solve_markers(capture, match, options, [&](int done, int total) {
    std::fprintf(stderr, "\rsolving: %d of %d frames (%.0f s)", done, total, seconds_since(started));
  });
  const double solve_s = seconds_since(started);
  std::fprintf(stderr, "\n");
  if (!solved) return fail(solved.error().message);
  const std::string text = mw::write_bvh(solved->skeleton, solved->motion);
  const Clock::time_point read_started = Clock::now();
  auto read = mw::read_bvh(text, "solved.bvh");
  const double read_s = seconds_since(read_started);
  if (!read) return fail(read.error().message);
  const double duration_s = capture.frame_count / capture.frame_rate;
  std::printf(
      "solve: %.1f s on %d threads (%.0f frames/s, %.2fx real time); residual RMS %.2f mm; %zu of %d frames "
      "unconverged\n",
      solve_s, solved->report.threads, capture.frame_count / solve_s, duration_s / solve_s, solved->report.rms_mm,
      solved->report.unconverged_frames.size(), capture.frame_count);
  std::printf("read_bvh of the solved take (%.1f MB): %.2f s; solve / read = %.1f\n", text.size() / 1e6, read_s,
              solve_s / read_s);
  std::printf("target: at least 4x real time (%.0f s for this capture): %s\n", duration_s / 4,
              duration_s / solve_s >= 4 ? "met" : "not met");
  return 0;
}
