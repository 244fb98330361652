// The body's root: the joint the hips role maps to, with the rotation and translation of every joint above it
// folded in. Rigs differ in what carries the motion: CMU and iClone files animate joint 0 (the hips); Bandai Namco
// files keep `joint_Root` static at the origin and animate a six-channel `Hips` below it. Root alignment, heading,
// composition, the pose features and the segmenter read the body's root, whatever the file's hierarchy.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "motion/motion.h"
#include "motion/skeleton.h"

namespace mw {

// A global rigid transform: p_world = rotation * p_local + position.
struct RootTransform {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
};

struct BodyRoot {
  int joint = 0;                         // the hips role's joint; joint 0 when the roles do not name it
  std::vector<int> chain;                // joint 0 down to `joint`, inclusive
  std::vector<Eigen::Vector3f> offsets;  // rest offsets of the chain's joints (joint 0's is unused)
  // The body's forward direction in the body root's own frame: (left hip - right hip) x up in the rest pose, with
  // up the rest axis nearest to the line from the hips to the neck (+y for rigs standing in their rest pose; +x for
  // Bandai's, whose bones run along x). +z when the hips are not known.
  Eigen::Vector3f forward_local = Eigen::Vector3f::UnitZ();
};

// The body's root of a skeleton, from its joint roles.
BodyRoot find_body_root(const Skeleton& skeleton);
// Joint 0 with a given forward axis: the body root of rigs whose joint 0 is the hips, without a skeleton.
BodyRoot joint0_body_root(const Eigen::Vector3f& forward_local = Eigen::Vector3f::UnitZ());
// The body root's joint index (joint 0 when the roles do not name the hips).
int body_root_joint(const Skeleton& skeleton);

// The global transform of the chain's joint `depth` (0: joint 0, chain.size() - 1: the body root) at a frame.
RootTransform chain_transform(const BodyRoot& root, const Motion& motion, int frame, int depth);
inline RootTransform body_root_transform(const BodyRoot& root, const Motion& motion, int frame) {
  return chain_transform(root, motion, frame, int(root.chain.size()) - 1);
}

// Sets the body root's global transform at a frame, keeping the joints above it: its local rotation becomes
// parent⁻¹ · rotation; its position is reached by its own translation channel when it has one, else by joint 0's
// position (the body is moved as a whole).
void set_body_root_transform(const BodyRoot& root, Motion& motion, int frame, const RootTransform& transform);

}  // namespace mw
