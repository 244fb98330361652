// Fuzz target: BVH text. Reads it; what reads is written back and read again, and a score is generated from it
// as `laban generate --file` does (the path that overflowed on a mutated Frame Time).
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "laban/generate.h"
#include "motion/bvh.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto parsed = mw::read_bvh(mw::fuzz::as_text(data, size), "fuzz.bvh");
  if (!parsed) return 0;
  const std::string written = mw::write_bvh(parsed->skeleton, parsed->motion);
  auto again = mw::read_bvh(written, "fuzz-written.bvh");
  (void)again;
  const mw::JointRoleMap roles = mw::map_joint_roles(parsed->skeleton);
  const std::vector<float> positions = mw::global_positions(parsed->skeleton, parsed->motion);
  std::vector<std::string> warnings;
  auto score = mw::generate_score(positions, parsed->motion.frame_count, parsed->motion.joint_count,
                                  parsed->motion.frame_rate, roles, {}, &warnings);
  (void)score;
  return 0;
}
