// Marker takes in the library: imported with their originals as any take, their tracks read back bit for bit with
// filled samples still filled, refused wherever a skeleton is needed, derived takes linked both ways, and check()
// verifying the tracks.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "db/library.h"
#include "db_test_support.h"
#include "fixture_source.h"
#include "motion/bvh.h"

namespace mw {
namespace {

const std::string kGapFill = R"({"max_spline_gap_s": 0.25, "spline_samples": 4, "unfilled_gaps": 1})";

struct MarkerLibrary {
  std::filesystem::path path;
  Library library;
  MarkerCapture capture;
  std::string original;  // the bytes stored as the marker file
  int64_t take_id = 0;
};

MarkerLibrary marker_library(int frames = 60) {
  const auto path = test::temp_library_path();
  MarkerLibrary out{path, test::create_library(path), test::walk_markers(frames),
                    test::walk_bvh_prefix(MW_DATA_DIR, frames)};
  TakeMetadata metadata = test::sample_metadata();
  metadata.fields = {{"accession", "MW-2026-7"}, {"rights_holder", "The studio"}};
  auto imported =
      out.library.import_marker_take(metadata, "walk_markers.c3d", out.original, out.capture, {"C3D", kGapFill});
  EXPECT_TRUE(imported) << imported.error().message;
  if (imported) out.take_id = imported->take_id;
  return out;
}

TEST(MarkerTakes, AMarkerTakeIsATakeWithItsOriginalAndTracks) {
  MarkerLibrary m = marker_library();
  const TakeRecord take = m.library.get_take(m.take_id).value();
  EXPECT_EQ(take.kind, TakeKind::Marker);
  EXPECT_EQ(take.marker_count, 6);
  EXPECT_EQ(take.marker_source_kind, "C3D");
  EXPECT_EQ(take.joint_count, 0);
  EXPECT_EQ(take.frame_count, 60);
  EXPECT_NEAR(take.frame_rate, 120.0, 0.01);
  EXPECT_EQ(take.source_name, "walk_markers.c3d");
  EXPECT_EQ(take.source_format, "c3d");
  EXPECT_EQ(take.original_size, static_cast<int64_t>(m.original.size()));
  EXPECT_EQ(take.dance_title, test::sample_metadata().dance.title);
  EXPECT_TRUE(m.library.original_bytes(m.take_id).value() == m.original);
  EXPECT_EQ(m.library.generation().value(), 1);
  auto problems = m.library.check();
  ASSERT_TRUE(problems) << problems.error().message;
  EXPECT_TRUE(problems->empty()) << problems->front().what;
  // The catalogue finds it like any take.
  EXPECT_EQ(test::search_order(m.library, "walk_markers.c3d"), std::vector<std::string>{"take 1"});
  const auto stamps = m.library.record_stamps().value();
  EXPECT_TRUE(std::any_of(stamps.begin(), stamps.end(), [&](const RecordStamp& stamp) {
    return stamp.kind == RecordStamp::Kind::Take && stamp.id == m.take_id && !stamp.deleted;
  }));
}

TEST(MarkerTakes, TheTracksReadBackBitForBitWithFilledSamplesStillFilled) {
  MarkerLibrary m = marker_library();
  auto stored = m.library.load_markers(m.take_id);
  ASSERT_TRUE(stored) << stored.error().message;
  const MarkerCapture& back = stored->capture;
  EXPECT_EQ(stored->source_kind, "C3D");
  EXPECT_EQ(back.marker_names, m.capture.marker_names);
  EXPECT_EQ(back.descriptions, m.capture.descriptions);
  ASSERT_EQ(back.positions.size(), m.capture.positions.size());
  EXPECT_EQ(std::memcmp(back.positions.data(), m.capture.positions.data(), back.positions.size() * 4), 0);
  EXPECT_EQ(back.samples, m.capture.samples);
  EXPECT_EQ(back.sample(21, 4), MarkerSample::Filled);
  EXPECT_EQ(back.sample(12, 1), MarkerSample::Missing);
  EXPECT_EQ(back.sample(30, 1), MarkerSample::Measured);
  EXPECT_EQ(back.residuals_m, m.capture.residuals_m);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].label, "LHS");
  EXPECT_EQ(back.events[0].context, "Left");
  EXPECT_DOUBLE_EQ(back.events[0].time_s, 0.1);
  EXPECT_EQ(back.system, "Vicon");
  EXPECT_EQ(back.source_up_axis, "Z");
  EXPECT_EQ(back.frame_count, 60);
  // Stored canonical: keys sorted, no spaces.
  EXPECT_EQ(stored->gap_fill_json, R"({"max_spline_gap_s":0.25,"spline_samples":4,"unfilled_gaps":1})");
}

TEST(MarkerTakes, TheSameFileIsSkippedAndNothingChanges) {
  MarkerLibrary m = marker_library();
  const std::string before = m.library.dump().value();
  auto again = m.library.import_marker_take({}, "walk_markers.c3d", m.original, m.capture, {"C3D", "{}"});
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->outcome, ImportOutcome::Skipped);
  EXPECT_EQ(again->take_id, m.take_id);
  EXPECT_EQ(m.library.dump().value(), before);
}

TEST(MarkerTakes, WhereASkeletonIsNeededAMarkerTakeIsRefusedWithOneLine) {
  MarkerLibrary m = marker_library();
  const std::string line = "take 1 is a marker take (C3D, 6 markers): solve it first: motionwave solve take 1";
  auto motion = m.library.load_motion(m.take_id);
  ASSERT_FALSE(motion);
  EXPECT_EQ(motion.error().kind, ErrorKind::Conflict);
  EXPECT_EQ(motion.error().message, m.path.string() + ": " + line);
  const std::string before = m.library.dump().value();
  auto clip = m.library.add_clip(m.take_id, {.begin_frame = 0, .end_frame = 10});
  ASSERT_FALSE(clip);
  EXPECT_NE(clip.error().message.find(line), std::string::npos) << clip.error().message;
  auto clips = m.library.replace_clips_made_by(m.take_id, "energy", {{0, 10, "unit 1", "energy", "{}"}});
  ASSERT_FALSE(clips);
  EXPECT_NE(clips.error().message.find(line), std::string::npos) << clips.error().message;
  EXPECT_EQ(m.library.dump().value(), before);

  // And a skeleton take has no marker tracks.
  const std::string walk = test::walk_bvh_prefix(MW_DATA_DIR, 30);
  const int64_t skeleton_take =
      m.library.import_take({}, "walk.bvh", walk, read_bvh(walk, "walk.bvh").value()).value().take_id;
  auto markers = m.library.load_markers(skeleton_take);
  ASSERT_FALSE(markers);
  EXPECT_NE(markers.error().message.find("take 2 is a skeleton take: it has no marker tracks"), std::string::npos);
  EXPECT_EQ(m.library.get_take(skeleton_take).value().kind, TakeKind::Skeleton);
}

TEST(MarkerTakes, ABadCaptureOrSettingIsRefusedAndChangesNothing) {
  MarkerLibrary m = marker_library();
  const std::string before = m.library.dump().value();
  const auto refusal = [&](const MarkerCapture& capture, const MarkerImport& how) {
    auto result = m.library.import_marker_take({}, "other.c3d", "other bytes", capture, how);
    return result ? std::string() : result.error().message;
  };
  MarkerCapture short_samples = m.capture;
  short_samples.samples.pop_back();
  EXPECT_NE(refusal(short_samples, {"C3D", "{}"}).find("do not hold 60 frames of 6 markers"), std::string::npos);
  MarkerCapture not_finite = m.capture;
  not_finite.position(5, 2)[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(refusal(not_finite, {"C3D", "{}"}).find("RWRA at frame 5 is not a finite position"), std::string::npos);
  EXPECT_NE(refusal(m.capture, {"C3D", "[1, 2]"}).find("gap-fill settings: not a JSON object"), std::string::npos);
  EXPECT_NE(refusal(m.capture, {"", "{}"}).find("the kind of marker file is not given"), std::string::npos);
  MarkerCapture no_markers;
  no_markers.frame_rate = 100;
  no_markers.frame_count = 3;
  EXPECT_NE(refusal(no_markers, {"C3D", "{}"}).find("has no markers"), std::string::npos);
  // Cancelled at the stage that writes the tracks: rolled back whole.
  ImportOptions cancel;
  cancel.keep_going = [](std::string_view stage) { return stage != "markers"; };
  auto cancelled = m.library.import_marker_take({}, "other.c3d", "other bytes", m.capture, {"C3D", "{}"}, cancel);
  ASSERT_FALSE(cancelled);
  EXPECT_NE(cancelled.error().message.find("cancelled at stage \"markers\""), std::string::npos);
  EXPECT_EQ(m.library.dump().value(), before);
}

TEST(MarkerTakes, ADerivedTakeIsLinkedToItsSourceBothWays) {
  MarkerLibrary m = marker_library();
  // The motion the markers were placed from stands for the solved skeleton.
  const ParsedMotion solved = read_bvh(m.original, "walk.bvh").value();
  const std::string parameters = R"({"marker_set": "walk-test", "max_iterations": 25})";
  const std::string report = R"({"rms_mm": 4.5})";
  auto derived = m.library.add_derived_take(m.take_id, solved, parameters, report);
  ASSERT_TRUE(derived) << derived.error().message;
  EXPECT_EQ(derived->outcome, ImportOutcome::Imported);
  const TakeRecord take = m.library.get_take(derived->take_id).value();
  EXPECT_EQ(take.kind, TakeKind::Skeleton);
  EXPECT_EQ(take.source_name, "walk_markers.solved.bvh");
  EXPECT_EQ(take.source_format, "bvh");
  EXPECT_EQ(take.joint_count, 31);
  EXPECT_EQ(take.frame_count, 60);
  EXPECT_EQ(take.dance_title, test::sample_metadata().dance.title);
  EXPECT_EQ(take.performers, test::sample_metadata().performers);
  // The source's fields but its accession, which names the source's item.
  EXPECT_EQ(take.fields, (std::vector<RecordField>{{"rights_holder", "The studio"}}));
  EXPECT_EQ(take.unit_source, solved.unit_source);
  // Its original is the BVH written from the solved motion, and reads back as it.
  const std::string bvh = m.library.original_bytes(derived->take_id).value();
  EXPECT_TRUE(bvh == write_bvh(solved.skeleton, solved.motion));
  EXPECT_EQ(read_bvh(bvh, "solved.bvh").value().motion.frame_count, 60);
  EXPECT_EQ(m.library.load_motion(derived->take_id).value().motion.local_rotations, solved.motion.local_rotations);

  const auto from = m.library.derived_from(derived->take_id).value();
  ASSERT_TRUE(from.has_value());
  EXPECT_EQ(from->source_take_id, m.take_id);
  EXPECT_EQ(from->method, "marker-solve");
  EXPECT_EQ(from->parameters_json, R"({"marker_set":"walk-test","max_iterations":25})");
  EXPECT_EQ(from->report_json, R"({"rms_mm":4.5})");
  const auto of = m.library.derivations_of(m.take_id).value();
  ASSERT_EQ(of.size(), 1u);
  EXPECT_EQ(of[0].take_id, derived->take_id);
  EXPECT_FALSE(m.library.derived_from(m.take_id).value().has_value());
  EXPECT_TRUE(m.library.derivations_of(derived->take_id).value().empty());
  EXPECT_TRUE(m.library.check().value().empty());

  // The same solved motion again is the same take; nothing changes.
  const std::string before = m.library.dump().value();
  auto again = m.library.add_derived_take(m.take_id, solved, "{}", "{}");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->outcome, ImportOutcome::Skipped);
  EXPECT_EQ(again->take_id, derived->take_id);
  EXPECT_EQ(m.library.dump().value(), before);
}

TEST(MarkerTakes, ABadDerivationChangesNothing) {
  MarkerLibrary m = marker_library();
  const ParsedMotion solved = read_bvh(m.original, "walk.bvh").value();
  const std::string before = m.library.dump().value();
  auto bad_parameters = m.library.add_derived_take(m.take_id, solved, "not json", "{}");
  ASSERT_FALSE(bad_parameters);
  EXPECT_NE(bad_parameters.error().message.find("parameters: not a JSON object"), std::string::npos);
  auto no_source = m.library.add_derived_take(9, solved, "{}", "{}");
  ASSERT_FALSE(no_source);
  EXPECT_EQ(no_source.error().kind, ErrorKind::NotFound);
  EXPECT_NE(no_source.error().message.find("no take with id 9"), std::string::npos);
  ParsedMotion broken = solved;
  broken.motion.joint_count = 3;
  EXPECT_FALSE(m.library.add_derived_take(m.take_id, broken, "{}", "{}"));
  EXPECT_EQ(m.library.dump().value(), before);
  EXPECT_EQ(m.library.derived_from(9).error().kind, ErrorKind::NotFound);
}

TEST(MarkerTakes, DeletingTheSourceKeepsTheDerivedTakeAndDropsTheLink) {
  MarkerLibrary m = marker_library();
  const ParsedMotion solved = read_bvh(m.original, "walk.bvh").value();
  const int64_t derived = m.library.add_derived_take(m.take_id, solved, "{}", "{}").value().take_id;
  auto deletion = m.library.delete_take(m.take_id, false);
  ASSERT_TRUE(deletion) << deletion.error().message;
  EXPECT_NE(std::find(deletion->removed.begin(), deletion->removed.end(),
                      "the link of take 2 to its source, take 1 (marker-solve)"),
            deletion->removed.end());
  EXPECT_EQ(deletion->removed.back(), "take 1 with its original files, marker tracks");
  EXPECT_EQ(deletion->notes, std::vector<std::string>{"take 2 stays"});
  EXPECT_FALSE(m.library.derived_from(derived).value().has_value());
  EXPECT_TRUE(m.library.load_motion(derived));
  EXPECT_TRUE(m.library.check().value().empty());
}

TEST(MarkerTakes, CheckFindsDamagedOrMisplacedTracks) {
  MarkerLibrary m = marker_library();
  test::raw_exec(m.path, "UPDATE marker_track SET data = substr(data, 1, 100) WHERE take_id = 1");
  Library& library = m.library;
  auto problems = library.check().value();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].take_id, 1);
  EXPECT_NE(problems[0].what.find("take 1 (walk_markers.c3d): marker blob: 100 bytes, expected"), std::string::npos)
      << problems[0].what;
  EXPECT_FALSE(library.load_markers(1));
  test::raw_exec(m.path, "DELETE FROM marker_track WHERE take_id = 1");
  problems = library.check().value();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].what.find("the marker tracks are missing"), std::string::npos) << problems[0].what;
  // The schema keeps a take's kind and joints together, even for raw SQL.
  EXPECT_NE(test::raw_sql_error(m.path, "UPDATE take SET kind = 'skeleton' WHERE id = 1"), "");
  EXPECT_NE(test::raw_sql_error(m.path, "UPDATE take SET kind = 'points' WHERE id = 1"), "");
}

}  // namespace
}  // namespace mw
