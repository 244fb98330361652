// Retargeting any rig the joint-role map knows onto the standard skeleton.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motion/joint_roles.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"

namespace mw {

struct RetargetOptions {
  // Retarget a rig that lacks required roles (an arm, a leg): the limbs it lacks are held at rest.
  bool allow_partial = false;
};

struct RoleSource {
  JointRole role;
  std::string joint;  // the source joint's name
};

// What the retargeting found in the source rig and what it did.
struct RetargetReport {
  std::string convention;           // the joint-role convention that matched ("cmu-bvh", "bandai", "guessed", ...)
  std::vector<RoleSource> mapped;   // roles named by the convention
  std::vector<RoleSource> guessed;  // roles found from a name guess or the chain
  std::vector<JointRole> missing;   // roles the rig lacks; their bones are held at rest
  float root_scale = 1.0f;          // standard leg length / source leg length, applied to the root translation
  float floor_shift_m = 0.0f;       // added to the root height so the lowest foot contact of the take is on y = 0
  bool partial = false;             // a required role was missing and allow_partial held its limb at rest

  // "cmu-bvh: 20 roles mapped, 0 guessed, 0 missing; root scale 0.97"
  std::string summary() const;
};

// A motion on standard_skeleton(), with the report.
struct RetargetedMotion {
  Motion motion;
  RetargetReport report;
};

// The roles without which a take cannot be retargeted (pelvis, both arms and both legs down to wrist and ankle).
std::span<const JointRole> required_retarget_roles();

// Retargets `motion` of `skeleton` onto the standard skeleton. Works on the source's world-space forward
// kinematics, so rigs whose motion is carried by a translated child of a static root (Bandai's joint_Root -> Hips)
// retarget like any other. Each standard bone gets the global direction of the matching source bone (its twist
// from the source joint's rotation); differences of rest pose (A-pose against T-pose) cancel because directions,
// not local rotations, are copied. The root translation is scaled by leg length, the take is shifted so its
// lowest foot contact touches y = 0, and bones whose roles the rig lacks keep their rest pose relative to their
// parent. `source_name` names the take in error messages.
Result<RetargetedMotion> retarget_to_standard(const Skeleton& skeleton, const Motion& motion,
                                              const RetargetOptions& options = {},
                                              std::string_view source_name = "motion");

}  // namespace mw
