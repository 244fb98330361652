// Reads a BVH file with the installed MotionWave library and prints what it holds, and the size of the
// Labanotation score generated from it: the example of docs/library.md.
#include <cstdio>

#include "laban/generate.h"
#include "motion/motion_file.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: read_bvh FILE.bvh\n");
    return 2;
  }
  mw::Result<mw::ParsedMotion> parsed = mw::read_skeleton_motion(argv[1]);
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 1;
  }
  const mw::Skeleton& skeleton = parsed->skeleton;
  const mw::Motion& motion = parsed->motion;
  std::printf("%d joints, %d frames at %g fps, %.2f m tall\n", skeleton.joint_count(), motion.frame_count,
              motion.frame_rate, skeleton.rest_height());
  mw::Result<mw::Score> score = mw::generate_score(skeleton, motion);
  if (!score) {
    std::fprintf(stderr, "%s\n", score.error().message.c_str());
    return 1;
  }
  std::printf("%zu Labanotation symbols over %.2f s\n", score->symbols.size(), score->duration_s());
  return 0;
}
