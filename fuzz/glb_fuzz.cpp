// Fuzz target: a body GLB, as `body import` reads it. Checks it (check_body_glb: the GLB chunks, the skin, the
// standard joints under their parents), prepares it for export (GlbBody::parse: its nodes matched, its rest pose
// measured; the path a node that is its own child looped forever on) and exports a two-frame rest motion onto it.
#include <string>

#include "body/body_model.h"
#include "body/glb_export.h"
#include "body/standard_skeleton.h"
#include "fuzz/fuzz_support.h"
#include "motion/motion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes = mw::fuzz::as_text(data, size);
  auto checked = mw::check_body_glb(bytes, "fuzz.glb");
  (void)checked;
  auto body = mw::GlbBody::parse(bytes, "fuzz");
  if (!body) return 0;
  mw::Motion rest;
  rest.frame_rate = 30.0;
  rest.frame_count = 2;
  rest.joint_count = mw::standard_skeleton().joint_count();
  rest.root_positions.assign(3 * rest.frame_count, 0.0f);
  rest.local_rotations.assign(4 * rest.frame_count * rest.joint_count, 0.0f);
  for (size_t q = 3; q < rest.local_rotations.size(); q += 4) rest.local_rotations[q] = 1.0f;  // identity (x, y, z, w)
  auto exported = mw::export_glb(*body, rest);
  (void)exported;
  return 0;
}
