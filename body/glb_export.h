// glTF export: a body model posed by a motion on the standard skeleton, as one binary glTF.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "motion/motion.h"
#include "motion/result.h"

namespace mw {

struct GlbExportOptions {
  std::string animation_name = "motion";
  // Who the motion is from and under what licence (workflow/motion_credit.h): asset.copyright gets the line, and
  // asset.extras.motion the JSON (an array of sources), beside what the body's own asset.extras say of the body.
  std::string motion_copyright{};
  std::string motion_credit_json{};
};

// A body GLB read once for exporting many motions onto it: parsed, its nodes matched to the standard joints and its
// rest pose measured. Immutable and cheap to copy (the parsed body is shared).
class GlbBody {
 public:
  // Fails, naming `body_name`, when the bytes are not a readable GLB or lack a standard joint node.
  static Result<GlbBody> parse(std::string_view body_glb, std::string_view body_name);
  // The bytes of the body's own buffer (mesh, skin, textures), the part of every export that the motion leaves.
  size_t body_buffer_bytes() const;

  // What parse() prepared (defined in glb_export.cpp, for export_glb).
  struct Prepared;
  const Prepared& prepared() const { return *prepared_; }

 private:
  explicit GlbBody(std::shared_ptr<const Prepared> prepared) : prepared_(std::move(prepared)) {}
  std::shared_ptr<const Prepared> prepared_;
};

// The body with one animation of `standard_motion` (a motion on standard_skeleton(), e.g. from
// retarget_to_standard): a rotation channel for every standard joint and a translation channel for Hips, LINEAR
// samplers keyed at the frame times f / frame_rate (duration (frames - 1) / frame_rate). The body's own rest pose
// is respected: each bone gets the world direction the standard bone has (a body bound in an A-pose is turned into
// the motion's pose like a T-pose body), and the root translation is scaled by the body's leg length over the
// standard one. Joints outside the standard skeleton (the rig's LHipJoint) keep their rest transform. The mesh,
// skin, materials and textures are kept as they are. The animation's samples are written straight into the GLB's
// binary chunk, after the body's buffer: times, the Hips translations, then each joint's rotations.
Result<std::string> export_glb(const GlbBody& body, const Motion& standard_motion,
                               const GlbExportOptions& options = {});

// One figure of a GLB that holds several (a performance's dancers): its motion on the standard skeleton, when it
// starts in the shared animation (seconds, >= 0), and the name of the node that holds it.
struct GlbFigure {
  const Motion* standard_motion = nullptr;
  double offset_s = 0.0;
  std::string name;
};

// The body once per figure, each figure's joints under a root node of its own named as the figure is (its skinned
// meshes stay roots of the scene, as glTF advises), posed by its motion in ONE animation (so that a glTF viewer
// plays them in sync): every figure's channels as export_glb writes them, its key times shifted by its offset
// (before its first key a figure holds its first pose, as glTF samplers clamp). The body's meshes, accessors and
// materials are shared; each figure has its own nodes and skins. The animation lasts the longest of offset +
// (frames - 1) / frame_rate.
Result<std::string> export_glb_figures(const GlbBody& body, const std::vector<GlbFigure>& figures,
                                       const GlbExportOptions& options = {});

// The same from the body's GLB bytes (named `body_name` in messages): GlbBody::parse, then export_glb.
Result<std::string> export_glb(std::string_view body_glb, std::string_view body_name, const Motion& standard_motion,
                               const GlbExportOptions& options = {});

}  // namespace mw
