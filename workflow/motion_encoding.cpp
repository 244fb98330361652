#include "workflow/motion_encoding.h"

#include "body/glb_export.h"
#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "compose/composition.h"
#include "motion/bvh.h"
#include "workflow/motion_credit.h"

namespace mw::workflow {

bool same_rig(const Skeleton& a, const Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (int j = 0; j < a.joint_count(); ++j) {
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent) return false;
  }
  return true;
}

Result<StandardMotion> standard_motion(const Skeleton& skeleton, const Motion& motion, bool allow_partial,
                                       std::string_view source_name) {
  if (same_rig(skeleton, standard_skeleton())) return StandardMotion{motion, ""};
  RetargetOptions options;
  options.allow_partial = allow_partial;
  auto retargeted = retarget_to_standard(skeleton, motion, options, source_name);
  if (!retargeted) return retargeted.error();
  return StandardMotion{std::move(retargeted->motion), retargeted->report.summary()};
}

Result<EncodedMotion> encode_motion(const Library* library, const Skeleton& skeleton, const Motion& motion,
                                    const MotionEncoding& encoding, std::string_view source_name) {
  EncodedMotion encoded;
  encoded.frames = motion.frame_count;
  if (encoding.format == "bvh" && library && !encoding.credit_takes.empty()) {
    MW_ASSIGN_OR_RETURN(const MotionCredit credit, credit_of_takes(*library, encoding.credit_takes));
    encoded.motion_credit = credit.line();  // BVH has nowhere to hold it: the caller reports it
  }
  if (encoding.format == "bvh" && encoding.skeleton != "standard") {
    encoded.bytes = write_bvh(skeleton, motion);
    return encoded;
  }
  auto standard = workflow::standard_motion(skeleton, motion, encoding.allow_partial, source_name);
  if (!standard) return standard.error();
  encoded.retarget_summary = std::move(standard->retarget_summary);
  const Motion& standard_motion = standard->motion;
  if (encoding.format == "bvh") {
    encoded.bytes = write_bvh(standard_skeleton(), standard_motion);
    return encoded;
  }
  if (library == nullptr) return Error{"encoding as GLB: no library to take the body from"};
  auto body = library->get_body(encoding.body);
  if (!body) return body.error();
  auto glb = library->body_glb(encoding.body);
  if (!glb) return glb.error();
  GlbExportOptions options;
  options.animation_name = std::string(source_name);
  if (!encoding.credit_takes.empty()) {
    MW_ASSIGN_OR_RETURN(const MotionCredit credit, credit_of_takes(*library, encoding.credit_takes));
    options.motion_copyright = encoded.motion_credit = credit.line();
    options.motion_credit_json = credit.json().dump();
  }
  auto bytes = export_glb(*glb, "body " + body->name, standard_motion, options);
  if (!bytes) return bytes.error();
  encoded.bytes = std::move(*bytes);
  encoded.body_credit = body->credit;
  encoded.body_licence = body->licence;
  return encoded;
}

Result<std::string> retarget_mixed_rigs(std::vector<SourceClip>& clips) {
  bool mixed = false;
  for (size_t k = 1; k < clips.size(); ++k) mixed = mixed || !same_rig(clips[0].skeleton, clips[k].skeleton);
  if (!mixed) return std::string();
  std::string note = "the sources are of different skeletons: retargeted onto the standard skeleton (";
  for (size_t k = 0; k < clips.size(); ++k) {
    if (same_rig(clips[k].skeleton, standard_skeleton())) continue;
    auto retargeted = retarget_to_standard(clips[k].skeleton, clips[k].motion, {}, clips[k].name);
    if (!retargeted) return retargeted.error();
    note += (note.back() == '(' ? "" : "; ") + clips[k].name + ": " + retargeted->report.summary();
    clips[k].skeleton = standard_skeleton();
    clips[k].motion = std::move(retargeted->motion);
  }
  return note + ")";
}

}  // namespace mw::workflow
