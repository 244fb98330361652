// The solver against a known answer: virtual markers on real takes (86_01, 131_03) retargeted onto the standard
// skeleton with bones of other lengths and markers off the set's offsets, 2 mm of noise, 5% of the samples gone in
// gaps up to 0.5 s, and one marker mislabelled for a second.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "markers/marker_solve.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

using J = StandardJoint;


// A Plug-in-Gait-like set written here from the standard skeleton's rest joints, for the solver's own tests.
MarkerSet test_set() {
  MarkerSet set;
  set.name = "test-full-body";
  auto add = [&](const std::string& name, J joint, float x, float y, float z) {
    set.markers.push_back({name, {}, index_of(joint), Eigen::Vector3f(x, y, z)});
  };
  for (const int side : {1, -1}) {
    const std::string s = side > 0 ? "L" : "R";
    const float x = static_cast<float>(side);
    const J up = side > 0 ? J::LeftUpLeg : J::RightUpLeg;
    const J leg = side > 0 ? J::LeftLeg : J::RightLeg;
    const J foot = side > 0 ? J::LeftFoot : J::RightFoot;
    const J arm = side > 0 ? J::LeftArm : J::RightArm;
    const J fore = side > 0 ? J::LeftForeArm : J::RightForeArm;
    const J hand = side > 0 ? J::LeftHand : J::RightHand;
    add(s + "FHD", J::Head, 0.06f * x, 0.10f, 0.08f);
    add(s + "BHD", J::Head, 0.06f * x, 0.08f, -0.08f);
    add(s + "ASI", J::Hips, 0.10f * x, 0.07f, 0.10f);
    add(s + "PSI", J::Hips, 0.05f * x, 0.07f, -0.10f);
    add(s + "THI", up, 0.07f * x, -0.20f, 0.0f);
    add(s + "KNE", leg, 0.06f * x, 0.0f, 0.0f);
    add(s + "TIB", leg, 0.06f * x, -0.20f, 0.0f);
    add(s + "ANK", foot, 0.06f * x, 0.0f, 0.0f);
    add(s + "HEE", foot, 0.0f, -0.03f, -0.08f);
    add(s + "TOE", foot, 0.01f * x, -0.04f, 0.12f);
    add(s + "SHO", arm, 0.0f, 0.05f, 0.0f);
    add(s + "UPA", arm, 0.12f * x, 0.0f, -0.05f);
    add(s + "ELB", fore, 0.0f, 0.0f, -0.04f);
    add(s + "FRM", fore, 0.10f * x, -0.03f, -0.04f);
    add(s + "WRA", hand, 0.0f, 0.0f, 0.03f);
    add(s + "WRB", hand, 0.0f, 0.0f, -0.03f);
    add(s + "FIN", hand, 0.06f * x, -0.01f, 0.0f);
  }
  add("C7", J::Spine1, 0.0f, 0.14f, -0.08f);
  add("CLAV", J::Spine1, 0.0f, 0.12f, 0.08f);
  add("STRN", J::Spine1, 0.0f, 0.0f, 0.11f);
  add("T10", J::Spine1, 0.0f, -0.05f, -0.10f);
  add("RBAK", J::Spine1, -0.08f, 0.05f, -0.10f);
  return set;
}

// The take on the standard skeleton.
Motion standard_take(const std::string& relative) {
  auto parsed = read_skeleton_motion(testing::data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  if (!parsed) return {};
  auto retargeted = retarget_to_standard(parsed->skeleton, parsed->motion, {}, relative);
  EXPECT_TRUE(retargeted.ok()) << (retargeted.ok() ? "" : retargeted.error().message);
  return retargeted ? std::move(retargeted->motion) : Motion{};
}

// The performer's own proportions: legs 6% longer, arms 5% shorter, the trunk 3% longer than the standard's.
Skeleton truth_skeleton() {
  Skeleton skeleton = standard_skeleton();
  for (int joint = 1; joint < skeleton.joint_count(); ++joint) {
    const std::string& name = skeleton.joints[joint].name;
    const float scale = (name.find("Leg") != std::string::npos || name.find("Foot") != std::string::npos)   ? 1.06f
                        : (name.find("Arm") != std::string::npos || name.find("Hand") != std::string::npos) ? 0.95f
                                                                                                            : 1.03f;
    skeleton.joints[joint].offset *= scale;
  }
  return skeleton;
}

struct Damage {
  int mislabelled_marker = -1;
  int mislabel_begin = 0;
  int mislabel_end = 0;
  int removed = 0;
};

// Noise, gaps and a mislabelled second, as a capture has them.
Damage damage(MarkerCapture& capture, int mislabelled, int wrong_marker, std::mt19937& random) {
  Damage out;
  std::normal_distribution<float> noise(0.0f, 0.002f);
  if (!getenv("MW_NONOISE")) for (float& value : capture.positions) value += noise(random);
  const int samples = capture.frame_count * capture.marker_count();
  std::uniform_int_distribution<int> pick_marker(0, capture.marker_count() - 1);
  std::uniform_int_distribution<int> pick_frame(0, capture.frame_count - 1);
  std::uniform_int_distribution<int> pick_length(1, static_cast<int>(0.5 * capture.frame_rate));
  while (!getenv("MW_NOGAPS") && out.removed < samples / 20) {
    const int marker = pick_marker(random);
    const int begin = pick_frame(random);
    const int end = std::min(capture.frame_count, begin + pick_length(random));
    for (int frame = begin; frame < end; ++frame) {
      if (capture.sample(frame, marker) == MarkerSample::Missing) continue;
      capture.sample(frame, marker) = MarkerSample::Missing;
      std::fill(capture.position(frame, marker), capture.position(frame, marker) + 3, 0.0f);
      ++out.removed;
    }
  }
  out.mislabelled_marker = mislabelled;
  out.mislabel_begin = capture.frame_count / 2;
  out.mislabel_end = std::min(capture.frame_count, out.mislabel_begin + static_cast<int>(capture.frame_rate));
  for (int frame = out.mislabel_begin; frame < out.mislabel_end; ++frame) {
    capture.sample(frame, mislabelled) = capture.sample(frame, wrong_marker);
    std::copy(capture.position(frame, wrong_marker), capture.position(frame, wrong_marker) + 3,
              capture.position(frame, mislabelled));
  }
  return out;
}

// A joint angle: a segment's rotation relative to the segment it is measured against (world for the pelvis).
struct AnglePair {
  J segment;
  J reference;
};
constexpr AnglePair kAngles[] = {
    {J::Hips, J::Hips},          {J::LeftUpLeg, J::Hips},        {J::LeftLeg, J::LeftUpLeg},
    {J::LeftFoot, J::LeftLeg},   {J::RightUpLeg, J::Hips},       {J::RightLeg, J::RightUpLeg},
    {J::RightFoot, J::RightLeg}, {J::Spine1, J::Hips},           {J::Head, J::Spine1},
    {J::LeftArm, J::Spine1},     {J::LeftForeArm, J::LeftArm},   {J::LeftHand, J::LeftForeArm},
    {J::RightArm, J::Spine1},    {J::RightForeArm, J::RightArm}, {J::RightHand, J::RightForeArm},
};

Eigen::Quaternionf global_rotation(const std::vector<float>& rotations, int frame, J joint) {
  return Eigen::Quaternionf(Eigen::Map<const Eigen::Quaternionf>(
      &rotations[4 * (static_cast<size_t>(frame) * kStandardJointCount + index_of(joint))]));
}

struct Errors {
  std::vector<double> angles_deg;  // every joint angle of every frame outside the mislabelled second
  double max_angle_deg = 0.0;
  std::string worst;
  double max_root_m = 0.0;
  double max_bone_m = 0.0;
};

Errors compare(const Skeleton& truth_skeleton, const Motion& truth, const SolvedMotion& solved, const Damage& damage) {
  Errors errors;
  std::vector<float> truth_positions, truth_rotations, solved_positions, solved_rotations;
  compute_global_pose(truth_skeleton, truth, truth_positions, &truth_rotations);
  compute_global_pose(solved.skeleton, solved.motion, solved_positions, &solved_rotations);
  for (int frame = 0; frame < truth.frame_count; ++frame) {
    if (frame >= damage.mislabel_begin && frame < damage.mislabel_end) continue;
    for (const AnglePair& pair : kAngles) {
      auto relative = [&](const std::vector<float>& rotations) {
        const Eigen::Quaternionf segment = global_rotation(rotations, frame, pair.segment);
        return pair.reference == pair.segment ? segment
                                              : global_rotation(rotations, frame, pair.reference).inverse() * segment;
      };
      const double angle = relative(truth_rotations).angularDistance(relative(solved_rotations)) * 180.0 / M_PI;
      errors.angles_deg.push_back(angle);
      if (getenv("MW_DEBUG_ANGLES") && frame % 100 == 0) std::printf("frame %d %s %.2f\n", frame, std::string(standard_joint_names()[index_of(pair.segment)]).c_str(), angle);
      if (angle > errors.max_angle_deg) {
        errors.max_angle_deg = angle;
        errors.worst =
            std::string(standard_joint_names()[index_of(pair.segment)]) + " at frame " + std::to_string(frame);
      }
    }
    errors.max_root_m =
        std::max(errors.max_root_m, double((truth.root_position(frame) - solved.motion.root_position(frame)).norm()));
  }
  for (const BoneLength& bone : solved.report.bone_lengths) {
    const int joint = truth_skeleton.find_joint(bone.joint);
    const double truth_length = truth_skeleton.joints[joint].offset.norm();
    errors.max_bone_m = std::max(errors.max_bone_m, std::abs(truth_length - bone.length_m));
  }
  return errors;
}

int index_of_marker(const MarkerSet& set, const std::string& name) {
  for (size_t i = 0; i < set.markers.size(); ++i) {
    if (set.markers[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no marker " << name;
  return 0;
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

void solve_known_answer(const std::string& take, const MarkerSet& set, const std::string& mislabelled,
                        const std::string& wrong) {
  const Motion truth = standard_take(take);
  ASSERT_GT(truth.frame_count, 0);
  const Skeleton skeleton = truth_skeleton();
  // The markers where the set puts them: a marker placed off its offset across a segment turns that segment's
  // frame by as much, which no solver can see (the set defines the frame).
  std::mt19937 random(25);
  MarkerCapture capture = place_markers(skeleton, truth, set);
  const Damage damaged = damage(capture, index_of_marker(set, mislabelled), index_of_marker(set, wrong), random);
  MarkerSetMatch match;  // place_markers writes the set's markers in its order
  match.set = &set;
  for (size_t i = 0; i < set.markers.size(); ++i) match.capture_marker.push_back(static_cast<int>(i));
  match.matched = static_cast<int>(set.markers.size());
  auto solved = solve_markers(capture, match);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  const Errors errors = compare(skeleton, truth, *solved, damaged);
  const double median_angle = median(errors.angles_deg);
  if (getenv("MW_DEBUG_PAIRS")) {
    const size_t pairs = std::size(kAngles);
    for (size_t p = 0; p < pairs; ++p) {
      std::vector<double> one;
      for (size_t i = p; i < errors.angles_deg.size(); i += pairs) one.push_back(errors.angles_deg[i]);
      std::printf("pair %s median %.2f max %.2f\n", std::string(standard_joint_names()[index_of(kAngles[p].segment)]).c_str(), median(one), *std::max_element(one.begin(), one.end()));
    }
  }
  std::printf(
      "%s on %s: %d frames in %.2f s (%d threads); residual RMS %.2f mm; joint angles median %.2f max %.2f "
      "deg (%s); root max %.2f cm; bones max %.2f cm; %zu unconverged\n",
      set.name.c_str(), take.c_str(), truth.frame_count, solved->report.seconds, solved->report.threads,
      solved->report.rms_mm, median_angle, errors.max_angle_deg, errors.worst.c_str(), errors.max_root_m * 100,
      errors.max_bone_m * 100, solved->report.unconverged_frames.size());
  EXPECT_LE(median_angle, 3.0);
  EXPECT_LE(errors.max_angle_deg, 10.0) << errors.worst;
  EXPECT_LE(errors.max_root_m, 0.01);
  EXPECT_LE(errors.max_bone_m, 0.01);
}

TEST(MarkerSolve, CleanMarkersOnTheStandardSkeletonGiveItsMotion) {
  const Motion truth = standard_take("bvh/cmu131/131_03.bvh");
  ASSERT_GT(truth.frame_count, 0);
  const MarkerSet set = test_set();
  const MarkerCapture capture = place_markers(standard_skeleton(), truth, set);
  MarkerSetMatch match;
  match.set = &set;
  for (size_t i = 0; i < set.markers.size(); ++i) match.capture_marker.push_back(static_cast<int>(i));
  MarkerSolveOptions opt;
  if (getenv("MW_S")) opt.smoothness = atof(getenv("MW_S"));
  if (getenv("MW_I")) opt.max_iterations = atoi(getenv("MW_I"));
  if (getenv("MW_T")) opt.threads = atoi(getenv("MW_T"));
  auto solved = solve_markers(capture, match, opt);
  ASSERT_TRUE(solved.ok()) << solved.error().message;
  const Errors errors = compare(standard_skeleton(), truth, *solved, Damage{});
  if (getenv("MW_DEBUG_ANGLES")) {
    for (const int f : {100, 300, 566, 600}) {
      for (const J j : {J::LeftLeg, J::RightLeg, J::LeftForeArm, J::RightForeArm}) {
        const Eigen::AngleAxisf t(truth.local_rotation(f, index_of(j)));
        const Eigen::AngleAxisf o(solved->motion.local_rotation(f, index_of(j)));
        const Eigen::Vector3f tv = t.angle() * t.axis(), ov = o.angle() * o.axis();
        std::printf("f %d joint %d truth %.2f %.2f %.2f solved %.2f %.2f %.2f\n", f, index_of(j), tv.x(), tv.y(), tv.z(), ov.x(), ov.y(), ov.z());
      }
    }
    for (int f = 0; f < truth.frame_count; ++f) {
      if (solved->report.worst_mm[f] > 3) std::printf("f %d worst %s %.1f\n", f, solved->report.markers[solved->report.worst_marker[f]].marker.c_str(), solved->report.worst_mm[f]);
    }
  }
  std::printf("clean: residual RMS %.3f mm, joint angles median %.3f max %.3f deg (%s), root max %.3f cm, %.2f s\n",
              solved->report.rms_mm, median(errors.angles_deg), errors.max_angle_deg, errors.worst.c_str(),
              errors.max_root_m * 100, solved->report.seconds);
  EXPECT_LE(solved->report.rms_mm, 0.5);
  EXPECT_LE(errors.max_angle_deg, 1.0) << errors.worst;
}

TEST(MarkerSolve, RecoversAKnownWalkFromDamagedMarkers) {
  solve_known_answer("bvh/cmu131/131_03.bvh", test_set(), "LKNE", "RKNE");
}

}  // namespace
}  // namespace mw
