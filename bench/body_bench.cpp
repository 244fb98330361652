// Body benchmark (issue 10): retargeting onto the standard skeleton and GLB export of one hour of 120 fps capture,
// as ratios to reading the same hour of BVH, all measured in one run.
//
//   body_bench [--take FILE.bvh] [--hours H] [--body FILE.glb] [--rounds R]
//
// The take (default data/bvh/cmu131/131_03.bvh, 120 fps, 31 joints) is written as one BVH that repeats it for H
// hours; each round times read_bvh of that text (in memory), retarget_to_standard of the parsed motion, and
// export_glb of the result onto the body (default the stick figure). The median round is reported.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "body/glb_export.h"
#include "body/retarget.h"
#include "motion/bvh.h"
#include "motion/motion_file.h"

namespace {

using mw::bench::Clock;
using mw::bench::median;
using mw::bench::repeat_to;
using mw::bench::seconds_since;

int fail(const std::string& message) {
  std::fprintf(stderr, "body_bench: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string take_path = std::string(MW_SOURCE_DIR) + "/data/bvh/cmu131/131_03.bvh";
  std::string body_path = std::string(MW_SOURCE_DIR) + "/data/bodies/stickfigure_cmu31_tpose.glb";
  double hours = 1.0;
  int rounds = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--take")
      take_path = argv[i + 1];
    else if (flag == "--body")
      body_path = argv[i + 1];
    else if (flag == "--hours")
      hours = std::atof(argv[i + 1]);
    else if (flag == "--rounds")
      rounds = std::atoi(argv[i + 1]);
    else
      return fail("unknown option " + flag);
  }
  auto take = mw::read_skeleton_motion(take_path);
  if (!take) return fail(take.error().message);
  auto body = mw::read_file_bytes(body_path);
  if (!body) return fail(body.error().message);
  const mw::Motion long_motion = repeat_to(take->motion, hours * 3600.0);
  const std::string text = mw::write_bvh(take->skeleton, long_motion);
  std::printf("take %s: %d joints at %.0f fps, repeated to %d frames (%.2f h); BVH %.1f MB; body %s\n",
              take_path.c_str(), take->skeleton.joint_count(), take->motion.frame_rate, long_motion.frame_count, hours,
              text.size() / 1e6, body_path.c_str());

  std::vector<double> read_s, retarget_s, export_s;
  size_t glb_bytes = 0;
  for (int round = 0; round < rounds; ++round) {
    auto start = Clock::now();
    auto parsed = mw::read_bvh(text, "long.bvh");
    read_s.push_back(seconds_since(start));
    if (!parsed) return fail(parsed.error().message);
    start = Clock::now();
    auto retargeted = mw::retarget_to_standard(parsed->skeleton, parsed->motion);
    retarget_s.push_back(seconds_since(start));
    if (!retargeted) return fail(retargeted.error().message);
    start = Clock::now();
    auto glb = mw::export_glb(*body, "body", retargeted->motion);
    export_s.push_back(seconds_since(start));
    if (!glb) return fail(glb.error().message);
    glb_bytes = glb->size();
    std::printf("round %d: read %.3f s, retarget %.3f s, export %.3f s\n", round + 1, read_s.back(), retarget_s.back(),
                export_s.back());
  }
  const double read = median(read_s), retarget = median(retarget_s), exported = median(export_s);
  std::printf(
      "median: read %.3f s (%.0f frames/s), retarget %.3f s (%.0f frames/s), GLB export %.3f s "
      "(%.1f MB)\n",
      read, long_motion.frame_count / read, retarget, long_motion.frame_count / retarget, exported, glb_bytes / 1e6);
  std::printf("ratio to reading: retarget %.3f, GLB export %.3f, retarget + export %.3f\n", retarget / read,
              exported / read, (retarget + exported) / read);
  return 0;
}
