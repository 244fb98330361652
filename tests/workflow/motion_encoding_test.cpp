// Encoding a motion for export (BVH on its own or the standard skeleton, GLB on a body), whether two skeletons are
// one rig, and retargeting the sources of a composition when their rigs differ.
#include "workflow/motion_encoding.h"

#include <gtest/gtest.h>

#include "body/standard_skeleton.h"
#include "compose/composition.h"
#include "db/db_test_support.h"
#include "motion/bvh.h"
#include "motion/motion_ops.h"
#include "workflow/suite_library.h"
#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

// Frames [0, frames) of a sample file.
ParsedMotion sample(const std::string& relative, int frames) {
  auto parsed = read_skeleton_motion(mw::testing::data_path(relative));
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  if (!parsed.ok()) return {};
  parsed->motion = extract_frames(parsed->motion, 0, frames).value();
  return std::move(*parsed);
}

SourceClip clip_of(const std::string& name, const ParsedMotion& parsed) {
  SourceClip clip;
  clip.name = name;
  clip.skeleton = parsed.skeleton;
  clip.motion = parsed.motion;
  return clip;
}

// A library (for its bodies, nothing imported) and short pieces of three rigs: CMU 05's 100-joint iClone rig (two
// takes), CMU 131's 31 joints, and the 31 joints of the bvh-matlab walk, named otherwise.
class MotionEncodingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = mw::testing::open_suite_library("motion_encoding_suite");
    if (!library_) return;
    dance_ = new ParsedMotion(sample("bvh/cmu05/005_02.bvh", 60));
    other_dance_ = new ParsedMotion(sample("bvh/cmu05/005_06.bvh", 60));
    hop_ = new ParsedMotion(sample("bvh/cmu131/131_03.bvh", 120));
    walk_ = new ParsedMotion(sample("bvh/wspr/walk.bvh", 120));
    chain_ = new ParsedMotion(mw::test::synthetic_motion(30, 5));
  }
  static void TearDownTestSuite() {
    for (ParsedMotion** parsed : {&dance_, &other_dance_, &hop_, &walk_, &chain_}) {
      delete *parsed;
      *parsed = nullptr;
    }
    mw::testing::close_suite_library(library_, "motion_encoding_suite");
  }
  void SetUp() override {
    ASSERT_NE(library_, nullptr);
    ASSERT_EQ(dance_->motion.frame_count, 60);
    ASSERT_EQ(other_dance_->motion.frame_count, 60);
    ASSERT_EQ(hop_->motion.frame_count, 120);
    ASSERT_EQ(walk_->motion.frame_count, 120);
  }
  static StandardMotion standard(const ParsedMotion& parsed, const std::string& name) {
    auto result = standard_motion(parsed.skeleton, parsed.motion, false, name);
    EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
    return result.ok() ? std::move(*result) : StandardMotion{};
  }

  static std::unique_ptr<Library> library_;
  static ParsedMotion *dance_, *other_dance_, *hop_, *walk_, *chain_;
};

std::unique_ptr<Library> MotionEncodingTest::library_;
ParsedMotion* MotionEncodingTest::dance_ = nullptr;
ParsedMotion* MotionEncodingTest::other_dance_ = nullptr;
ParsedMotion* MotionEncodingTest::hop_ = nullptr;
ParsedMotion* MotionEncodingTest::walk_ = nullptr;
ParsedMotion* MotionEncodingTest::chain_ = nullptr;

TEST_F(MotionEncodingTest, OneRigIsTheSameJointsByNameAndParentInOrder) {
  EXPECT_TRUE(same_rig(dance_->skeleton, other_dance_->skeleton));
  EXPECT_TRUE(same_rig(standard_skeleton(), standard_skeleton()));
  EXPECT_FALSE(same_rig(dance_->skeleton, hop_->skeleton));  // 100 joints against 31
  ASSERT_EQ(hop_->skeleton.joint_count(), walk_->skeleton.joint_count());
  EXPECT_FALSE(same_rig(hop_->skeleton, walk_->skeleton));  // 31 joints each, named otherwise

  Skeleton moved = hop_->skeleton;  // other offsets are still the same rig
  for (Joint& joint : moved.joints) joint.offset *= 2.0f;
  EXPECT_TRUE(same_rig(hop_->skeleton, moved));
  Skeleton renamed = hop_->skeleton;
  renamed.joints[5].name += "_x";
  EXPECT_FALSE(same_rig(hop_->skeleton, renamed));
  Skeleton reparented = hop_->skeleton;
  ASSERT_GT(reparented.joints[5].parent, 0);
  reparented.joints[5].parent = 0;
  EXPECT_FALSE(same_rig(hop_->skeleton, reparented));
}

TEST_F(MotionEncodingTest, AMotionOnTheStandardSkeletonIsKeptElseRetargeted) {
  const StandardMotion retargeted = standard(*hop_, "131_03.bvh");
  EXPECT_NE(retargeted.retarget_summary.find(" roles mapped"), std::string::npos) << retargeted.retarget_summary;
  EXPECT_EQ(retargeted.motion.joint_count, kStandardJointCount);
  EXPECT_EQ(retargeted.motion.frame_count, 120);
  EXPECT_DOUBLE_EQ(retargeted.motion.frame_rate, hop_->motion.frame_rate);

  auto kept = standard_motion(standard_skeleton(), retargeted.motion, false, "standard");
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  EXPECT_TRUE(kept->retarget_summary.empty());
  EXPECT_EQ(kept->motion.local_rotations, retargeted.motion.local_rotations);
  EXPECT_EQ(kept->motion.root_positions, retargeted.motion.root_positions);

  // A chain of joints with no body roles cannot be retargeted; the error names the source.
  auto chain = standard_motion(chain_->skeleton, chain_->motion, false, "chain.bvh");
  ASSERT_FALSE(chain.ok());
  EXPECT_NE(chain.error().message.find("chain.bvh"), std::string::npos) << chain.error().message;
}

TEST_F(MotionEncodingTest, BvhIsWrittenOnItsOwnSkeletonOrOnTheStandardOne) {
  auto own = encode_motion(nullptr, dance_->skeleton, dance_->motion, {}, "005_02");
  ASSERT_TRUE(own.ok()) << own.error().message;
  EXPECT_EQ(own->bytes, write_bvh(dance_->skeleton, dance_->motion));
  EXPECT_EQ(own->frames, 60);
  EXPECT_TRUE(own->retarget_summary.empty());

  MotionEncoding on_standard;
  on_standard.skeleton = "standard";
  auto standard_bvh = encode_motion(nullptr, hop_->skeleton, hop_->motion, on_standard, "131_03");
  ASSERT_TRUE(standard_bvh.ok()) << standard_bvh.error().message;
  const StandardMotion expected = standard(*hop_, "131_03");
  EXPECT_EQ(standard_bvh->bytes, write_bvh(standard_skeleton(), expected.motion));
  EXPECT_EQ(standard_bvh->retarget_summary, expected.retarget_summary);
  EXPECT_EQ(standard_bvh->frames, 120);
  auto read = read_bvh(standard_bvh->bytes, "standard.bvh");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(same_rig(read->skeleton, standard_skeleton()));

  EXPECT_FALSE(encode_motion(nullptr, chain_->skeleton, chain_->motion, on_standard, "chain").ok());
}

TEST_F(MotionEncodingTest, GlbNeedsALibraryAndOneOfItsBodies) {
  MotionEncoding glb;
  glb.format = "glb";
  glb.body = "stick";
  auto none = encode_motion(nullptr, dance_->skeleton, dance_->motion, glb, "005_02");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message, "encoding as GLB: no library to take the body from");

  auto stick = encode_motion(library_.get(), dance_->skeleton, dance_->motion, glb, "005_02");
  ASSERT_TRUE(stick.ok()) << stick.error().message;
  EXPECT_EQ(stick->bytes.substr(0, 4), "glTF");
  EXPECT_EQ(stick->frames, 60);
  EXPECT_FALSE(stick->retarget_summary.empty());
  EXPECT_TRUE(stick->body_credit.empty());  // CC0: no credit line needed
  EXPECT_EQ(stick->body_licence, "CC0 1.0");

  glb.body = "skeleton";
  auto credited = encode_motion(library_.get(), dance_->skeleton, dance_->motion, glb, "005_02");
  ASSERT_TRUE(credited.ok()) << credited.error().message;
  EXPECT_EQ(credited->body_credit, library_->get_body("skeleton").value().credit);
  EXPECT_FALSE(credited->body_credit.empty());

  glb.body = "nobody";
  auto unknown = encode_motion(library_.get(), dance_->skeleton, dance_->motion, glb, "005_02");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().kind, ErrorKind::NotFound);
}

TEST_F(MotionEncodingTest, SourcesOfOneRigAreLeftAsTheyAre) {
  std::vector<SourceClip> none;
  auto empty = retarget_mixed_rigs(none);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(*empty, "");

  std::vector<SourceClip> one = {clip_of("a", *hop_)};
  EXPECT_EQ(retarget_mixed_rigs(one).value(), "");
  EXPECT_EQ(one[0].skeleton.joint_count(), 31);

  std::vector<SourceClip> same = {clip_of("a", *dance_), clip_of("b", *other_dance_)};
  auto note = retarget_mixed_rigs(same);
  ASSERT_TRUE(note.ok()) << note.error().message;
  EXPECT_EQ(*note, "");
  EXPECT_EQ(same[0].motion.local_rotations, dance_->motion.local_rotations);
  EXPECT_EQ(same[1].skeleton.joint_count(), 100);
}

TEST_F(MotionEncodingTest, MixedRigsAreAllRetargetedOntoTheStandardSkeleton) {
  std::vector<SourceClip> mixed = {clip_of("take:1", *dance_), clip_of("hop.bvh", *hop_)};
  auto note = retarget_mixed_rigs(mixed);
  ASSERT_TRUE(note.ok()) << note.error().message;
  const std::string dance_summary = standard(*dance_, "take:1").retarget_summary;
  const std::string hop_summary = standard(*hop_, "hop.bvh").retarget_summary;
  EXPECT_EQ(*note, "the sources are of different skeletons: retargeted onto the standard skeleton (take:1: " +
                       dance_summary + "; hop.bvh: " + hop_summary + ")");
  for (const SourceClip& clip : mixed) {
    EXPECT_TRUE(same_rig(clip.skeleton, standard_skeleton())) << clip.name;
    EXPECT_EQ(clip.motion.joint_count, kStandardJointCount) << clip.name;
  }
  EXPECT_EQ(mixed[0].motion.frame_count, 60);
  EXPECT_EQ(mixed[1].motion.frame_count, 120);
  EXPECT_TRUE(check_same_skeleton(mixed[0].skeleton, mixed[1].skeleton).ok());

  // A source already on the standard skeleton is not retargeted again, nor named in the note.
  SourceClip on_standard;
  on_standard.name = "composed";
  on_standard.skeleton = standard_skeleton();
  on_standard.motion = standard(*hop_, "hop").motion;
  std::vector<SourceClip> partly = {on_standard, clip_of("walk.bvh", *walk_)};
  auto partly_note = retarget_mixed_rigs(partly);
  ASSERT_TRUE(partly_note.ok()) << partly_note.error().message;
  EXPECT_EQ(partly_note->find("composed"), std::string::npos) << *partly_note;
  EXPECT_NE(partly_note->find("(walk.bvh: "), std::string::npos) << *partly_note;
  EXPECT_EQ(partly[0].motion.local_rotations, on_standard.motion.local_rotations);

  // A source that cannot be retargeted fails the whole.
  std::vector<SourceClip> with_chain = {clip_of("take:1", *dance_), clip_of("chain", *chain_)};
  EXPECT_FALSE(retarget_mixed_rigs(with_chain).ok());
}

}  // namespace
}  // namespace mw::workflow
