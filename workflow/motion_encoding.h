// Encoding a motion for export: as BVH on its own or the standard skeleton, or as a GLB on a body of the library,
// after retargeting it onto the standard skeleton. Shared by export, compose, body and the viewer.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "db/library.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {
struct SourceClip;
}

namespace mw::workflow {

struct MotionEncoding {
  std::string format = "bvh";       // "bvh" or "glb"
  std::string skeleton = "source";  // bvh: "source" or "standard"
  std::string body;                 // glb: the library body's name
  bool allow_partial = false;       // retarget rigs that lack limbs, holding those at rest
  // The takes the motion comes from, whose performers, licences and rights a GLB carries (workflow/motion_credit.h).
  std::vector<int64_t> credit_takes{};
};

struct EncodedMotion {
  std::string bytes;
  int frames = 0;
  std::string retarget_summary;  // empty when the motion was written on its own skeleton
  std::string body_credit;       // the body's credit line, when it needs one
  std::string body_licence;
  std::string motion_credit;  // the motion's credit line (MotionCredit::line), when its takes were given
};

// A motion on the standard skeleton and what retargeting it there found ("" when it was on it already).
struct StandardMotion {
  Motion motion;
  std::string retarget_summary;
};

// `motion` of `skeleton` on the standard skeleton: the motion itself when it is on it already (a composition of
// retargeted takes), else retarget_to_standard of it (`allow_partial` holds limbs the rig lacks at rest).
Result<StandardMotion> standard_motion(const Skeleton& skeleton, const Motion& motion, bool allow_partial,
                                       std::string_view source_name);

// Encodes `motion` of `skeleton` as `encoding` asks; the body is read from `library` (glb only).
Result<EncodedMotion> encode_motion(const Library* library, const Skeleton& skeleton, const Motion& motion,
                                    const MotionEncoding& encoding, std::string_view source_name);

// Whether two skeletons are one rig: the same joints, by name, in the same order.
bool same_rig(const Skeleton& a, const Skeleton& b);

// When the clips are not all of one rig, retargets each onto the standard skeleton (in place) and returns a note
// saying so; returns "" when they already share a rig.
Result<std::string> retarget_mixed_rigs(std::vector<SourceClip>& clips);

}  // namespace mw::workflow
