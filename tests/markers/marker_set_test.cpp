// Marker-set definitions: the shipped sets, the JSON schema and its errors, label matching and detection.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "markers/marker_set.h"

namespace mw {
namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> words;
  size_t at = 0;
  while (at < text.size()) {
    const size_t space = text.find(' ', at);
    const size_t end = space == std::string::npos ? text.size() : space;
    if (end > at) words.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return words;
}

// POINT:LABELS of ../shared/data/c3d/Qualisys.c3d, in the file's order (read from its parameter section).
const std::vector<std::string> kQualisysLabels = split(
    "L_IAS L_IPS R_IPS R_IAS SNJ SXS TV8 CV7 R_SCAP L_HDF L_HDB R_HDB R_HDF L_FTC L_WAND1 L_FLE L_FME L_FAX L_TTC "
    "L_WAND2 L_FAL L_TAM L_FCC L_FM1 L_FM5 R_FTC R_WAND1 R_FLE R_FME R_FAX R_TTC R_WAND2 R_FAL R_TAM R_FCC R_FM1 "
    "R_FM5 L_HM5 L_HM2 L_UHE L_RSP L_WAND4 L_HLE L_HME L_WAND3 R_HM5 R_HM2 R_UHE R_RSP R_WAND4 R_HLE R_HME R_WAND3 "
    "L_SAJ R_SAJ");

// POINT:LABELS of ../shared/data/c3d/Vicon.c3d: a box and an upper-limb set no shipped set describes.
const std::vector<std::string> kViconLabels = split(
    "boite:gauche_ext boite:gauche_int boite:droite_int boite:droite_ext boite:avant_gauche boite:avant_droit "
    "boite:arriere_droit boite:arriere_gauche Daphnee:ASISr Daphnee:ASISl Daphnee:PSISr Daphnee:PSISl Daphnee:STERr "
    "Daphnee:STERl Daphnee:STER Daphnee:XIPH Daphnee:T1 Daphnee:T10 Daphnee:CLAV_SC Daphnee:CLAVm Daphnee:CLAV_ant "
    "Daphnee:CLAV_post Daphnee:CLAVl Daphnee:CLAV_AC Daphnee:ACRO_tip Daphnee:SCAP_AA Daphnee:SCAPl Daphnee:SCAPm "
    "Daphnee:SCAP_CP Daphnee:SCAP_RS Daphnee:SCAP_SA Daphnee:SCAP_IA Daphnee:DELT Daphnee:ARMl Daphnee:ARMm "
    "Daphnee:ARMp_up Daphnee:ARMp_do Daphnee:EPICl Daphnee:EPICm Daphnee:LARMm Daphnee:LARMl Daphnee:LARM_elb "
    "Daphnee:LARM_ant Daphnee:STYLr Daphnee:STYLr_up Daphnee:STYLu Daphnee:WRIST Daphnee:INDEX Daphnee:LASTC "
    "Daphnee:MEDH Daphnee:LATH");

const std::string kPigLabels =
    "LFHD RFHD LBHD RBHD C7 T10 CLAV STRN RBAK LSHO LUPA LELB LFRM LWRA LWRB LFIN RSHO RUPA RELB RFRM RWRA RWRB RFIN "
    "LASI RASI LPSI RPSI LTHI LKNE LTIB LANK LHEE LTOE RTHI RKNE RTIB RANK RHEE RTOE";

const MarkerSet& shipped(std::string_view name) {
  for (const MarkerSet& set : shipped_marker_sets()) {
    if (set.name == name) return set;
  }
  ADD_FAILURE() << "no shipped set " << name;
  return shipped_marker_sets()[0];
}

std::vector<std::string> names_of(const MarkerSet& set) {
  std::vector<std::string> names;
  for (const MarkerDefinition& marker : set.markers) names.push_back(marker.name);
  return names;
}

void expect_same_set(const MarkerSet& a, const MarkerSet& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  ASSERT_EQ(a.markers.size(), b.markers.size());
  for (size_t m = 0; m < a.markers.size(); ++m) {
    EXPECT_EQ(a.markers[m].name, b.markers[m].name);
    EXPECT_EQ(a.markers[m].aliases, b.markers[m].aliases) << a.markers[m].name;
    EXPECT_EQ(a.markers[m].segment, b.markers[m].segment) << a.markers[m].name;
    EXPECT_EQ(a.markers[m].offset, b.markers[m].offset) << a.markers[m].name;  // exactly: floats round-trip
  }
}

TEST(ShippedMarkerSets, TheFourSetsParseInTheirOrderWithTheirMarkers) {
  const std::span<const MarkerSet> sets = shipped_marker_sets();
  ASSERT_EQ(sets.size(), 4u);
  EXPECT_EQ(sets[0].name, "plug-in-gait");
  EXPECT_EQ(sets[1].name, "cmu-41");
  EXPECT_EQ(sets[2].name, "cast");
  EXPECT_EQ(sets[3].name, "dance-27");
  EXPECT_EQ(names_of(sets[0]), split(kPigLabels));
  EXPECT_EQ(names_of(sets[1]),
            split("LFHD RFHD LBHD RBHD C7 T10 CLAV STRN RBAK LSHO LUPA LELB LFRM LWRA LWRB LFIN RSHO RUPA RELB RFRM "
                  "RWRA RWRB RFIN LFWT RFWT LBWT RBWT LTHI LKNE LSHN LANK LHEE LTOE LMT5 RTHI RKNE RSHN RANK RHEE "
                  "RTOE RMT5"));
  EXPECT_EQ(names_of(sets[2]), kQualisysLabels);  // every label of the sample is a body marker
  EXPECT_EQ(sets[3].markers.size(), 27u);
  for (const MarkerSet& set : sets) EXPECT_FALSE(set.description.empty()) << set.name;
}

TEST(ShippedMarkerSets, TheCompiledTextIsTheSourceFile) {
  for (const MarkerSet& set : shipped_marker_sets()) {
    const std::string file = "../markers/sets/" + set.name + ".json";
    const std::string text = testing::read_data_file(file);
    auto parsed = parse_marker_set(text, set.name + ".json");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    expect_same_set(*parsed, set);
  }
}

TEST(ShippedMarkerSets, EachRoundTripsThroughItsJson) {
  for (const MarkerSet& set : shipped_marker_sets()) {
    const std::string json = marker_set_json(set);
    auto parsed = parse_marker_set(json, "round-trip.json");
    ASSERT_TRUE(parsed.ok()) << set.name << ": " << parsed.error().message;
    expect_same_set(*parsed, set);
    EXPECT_EQ(marker_set_json(*parsed), json);
  }
  // The writer keeps offsets short: 0.123, not the float's 0.12300000339746475.
  EXPECT_NE(marker_set_json(shipped("plug-in-gait")).find("\"offset\":[0.123,0.063,0.06]"), std::string::npos);
}

// Where a marker is at rest, in the world (every segment frame is world aligned at rest).
Eigen::Vector3f rest_position(const MarkerDefinition& marker) {
  return standard_rest_positions()[static_cast<size_t>(marker.segment)] + marker.offset;
}

TEST(ShippedMarkerSets, LeftMarkersAreOnTheLeftAndRightOnesOnTheRight) {
  const auto joints = standard_joint_names();
  for (const MarkerSet& set : shipped_marker_sets()) {
    for (const MarkerDefinition& marker : set.markers) {
      const std::string joint(joints[static_cast<size_t>(marker.segment)]);
      const char side = marker.name[0];
      const bool sided_joint = joint.find("Left") != std::string::npos || joint.find("Right") != std::string::npos;
      if (side != 'L' && side != 'R') {  // C7, CLAV, STRN, SNJ, T10, TV8, SXS, CV7
        EXPECT_FALSE(sided_joint) << set.name << " " << marker.name;
        continue;
      }
      // A sided marker on a sided segment is on its side's; RBAK and R_SCAP are on the (central) thorax.
      if (sided_joint) {
        EXPECT_NE(joint.find(side == 'L' ? "Left" : "Right"), std::string::npos) << set.name << " " << marker.name;
      }
      EXPECT_GT(rest_position(marker).x() * (side == 'L' ? 1 : -1), 0.02f) << set.name << " " << marker.name;
    }
  }
}

// The designed sets are mirror images: each right marker is its left one with x negated; the cast set's offsets
// were estimated from one subject, whose wands sit at different heights, so only roughly.
TEST(ShippedMarkerSets, RightMarkersMirrorTheLeftOnes) {
  for (const MarkerSet& set : shipped_marker_sets()) {
    const float tolerance = set.name == "cast" ? 0.1f : 1e-6f;
    for (const MarkerDefinition& left : set.markers) {
      if (left.name[0] != 'L') continue;
      const int right = set.find("R" + left.name.substr(1));
      ASSERT_GE(right, 0) << set.name << " " << left.name;
      const Eigen::Vector3f mirrored = rest_position(set.markers[right]).cwiseProduct(Eigen::Vector3f(-1, 1, 1));
      EXPECT_LT((mirrored - rest_position(left)).norm(), tolerance) << set.name << " " << left.name;
    }
  }
}

// Every marker at rest is near its segment: within 20 cm of one of the segment's bones (from its joint to a child
// joint or its end site). A marker put on the wrong segment is half a body away.
TEST(ShippedMarkerSets, EveryMarkerIsNearItsSegmentsBone) {
  const Skeleton& skeleton = standard_skeleton();
  const auto rest = standard_rest_positions();
  for (const MarkerSet& set : shipped_marker_sets()) {
    for (const MarkerDefinition& marker : set.markers) {
      const Eigen::Vector3f p = rest_position(marker);
      float nearest = 1e9f;
      for (int child = 0; child < skeleton.joint_count(); ++child) {
        const bool own = child == marker.segment && skeleton.joints[child].end_site.has_value();
        if (skeleton.joints[child].parent != marker.segment && !own) continue;
        const Eigen::Vector3f a = rest[marker.segment];
        const Eigen::Vector3f b = own ? Eigen::Vector3f(a + *skeleton.joints[child].end_site) : rest[child];
        const float along = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0f, 1.0f);
        nearest = std::min(nearest, (a + along * (b - a) - p).norm());
      }
      EXPECT_LT(nearest, 0.2f) << set.name << " " << marker.name;
    }
  }
}

// The joints whose rotation a set observes: three non-collinear points (one at least 1 cm off the line through two
// others) among the segment's own markers and its child joints' markers, at rest. docs/markers.md lists them.
std::vector<std::string> determined_joints(const MarkerSet& set) {
  const Skeleton& skeleton = standard_skeleton();
  std::vector<std::string> determined;
  for (int joint = 0; joint < skeleton.joint_count(); ++joint) {
    std::vector<Eigen::Vector3f> points;
    for (const MarkerDefinition& marker : set.markers) {
      const int segment = marker.segment;
      if (segment == joint || skeleton.joints[segment].parent == joint) points.push_back(rest_position(marker));
    }
    bool spread = false;
    for (size_t a = 0; a < points.size(); ++a) {
      for (size_t b = 0; b < points.size(); ++b) {
        for (size_t c = 0; c < points.size() && a != b; ++c) {
          const Eigen::Vector3f u = points[b] - points[a];
          spread = spread || (u.cross(points[c] - points[a]).norm() / u.norm() >= 0.01f);
        }
      }
    }
    if (spread) determined.push_back(skeleton.joints[joint].name);
  }
  return determined;
}

TEST(ShippedMarkerSets, EachDeterminesTheJointsTheDocsList) {
  const std::string arms = "LeftShoulder LeftArm LeftForeArm LeftHand RightShoulder RightArm RightForeArm RightHand";
  EXPECT_EQ(determined_joints(shipped("plug-in-gait")),
            split("Hips LeftUpLeg LeftLeg RightUpLeg RightLeg Spine Spine1 Neck1 Head " + arms));
  const std::vector<std::string> full =
      split("Hips LeftUpLeg LeftLeg LeftFoot RightUpLeg RightLeg RightFoot Spine Spine1 Neck1 Head " + arms);
  EXPECT_EQ(determined_joints(shipped("cmu-41")), full);
  EXPECT_EQ(determined_joints(shipped("cast")), full);
  EXPECT_EQ(determined_joints(shipped("dance-27")), split("Hips LeftLeg RightLeg Spine Spine1 Neck1 Head"));
}

TEST(MarkerLabels, TheKeyDropsTheSubjectAndFoldsCaseAndSeparators) {
  EXPECT_EQ(marker_label_key("Daphnee:LKNE"), "LKNE");
  EXPECT_EQ(marker_label_key("a:b:l-ias"), "L_IAS");
  EXPECT_EQ(marker_label_key("l.fle"), "L_FLE");
  EXPECT_EQ(marker_label_key("R WAND1"), "R_WAND1");
  EXPECT_EQ(marker_label_key("subject:"), "");
  const MarkerSet& pig = shipped("plug-in-gait");
  EXPECT_EQ(pig.find("Dancer:lkne"), pig.find("LKNE"));
  EXPECT_EQ(pig.find("L-FLE"), pig.find("LKNE"));  // the alias
  EXPECT_EQ(pig.markers[static_cast<size_t>(pig.find("LKNE"))].name, "LKNE");
  EXPECT_EQ(pig.find("LKNEE"), -1);
}

TEST(MarkerLabels, AMatchGivesEachDefinitionItsCaptureMarkerTheFirstLabelWinning) {
  const MarkerSet& pig = shipped("plug-in-gait");
  const std::vector<std::string> labels{"box:corner", "s:LASI", "L_FLE", "LKNE", "RASI"};
  const MarkerSetMatch match = match_marker_set(pig, labels);
  EXPECT_EQ(match.set, &pig);
  ASSERT_EQ(match.capture_marker.size(), 39u);
  EXPECT_EQ(match.matched, 3);
  EXPECT_EQ(match.capture_marker[static_cast<size_t>(pig.find("LASI"))], 1);
  EXPECT_EQ(match.capture_marker[static_cast<size_t>(pig.find("LKNE"))], 2);  // L_FLE came first
  EXPECT_EQ(match.capture_marker[static_cast<size_t>(pig.find("RASI"))], 4);
  EXPECT_EQ(match.capture_marker[static_cast<size_t>(pig.find("LHEE"))], -1);
}

TEST(MarkerSetDetection, TheQualisysSamplesLabelsAreTheCastSet) {
  auto detected = detect_marker_set(kQualisysLabels);
  ASSERT_TRUE(detected.ok()) << detected.error().message;
  EXPECT_EQ(detected->name, "cast");
  EXPECT_EQ(match_marker_set(*detected, kQualisysLabels).matched, 55);
}

TEST(MarkerSetDetection, PlugInGaitLabelsWithViconSubjectPrefixes) {
  std::vector<std::string> labels;
  for (const std::string& name : split(kPigLabels)) labels.push_back("Dancer01:" + name);
  labels.push_back("Dancer01:LKNE_extra");  // an unlabelled extra is no obstacle
  auto detected = detect_marker_set(labels);
  ASSERT_TRUE(detected.ok()) << detected.error().message;
  EXPECT_EQ(detected->name, "plug-in-gait");
  // 36 of the 39 (92%) still detect it.
  labels.erase(labels.begin(), labels.begin() + 3);
  detected = detect_marker_set(labels);
  ASSERT_TRUE(detected.ok()) << detected.error().message;
  EXPECT_EQ(detected->name, "plug-in-gait");
}

TEST(MarkerSetDetection, EachShippedSetDetectsItself) {
  for (const MarkerSet& set : shipped_marker_sets()) {
    auto detected = detect_marker_set(names_of(set));
    ASSERT_TRUE(detected.ok()) << set.name << ": " << detected.error().message;
    EXPECT_EQ(detected->name, set.name);
  }
}

TEST(MarkerSetDetection, RefusesLabelsThatMatchNoSet) {
  auto detected = detect_marker_set(kViconLabels);
  ASSERT_FALSE(detected.ok());
  EXPECT_EQ(detected.error().kind, ErrorKind::Invalid);
  EXPECT_EQ(detected.error().message,
            "no shipped marker set matches the 51 marker labels (plug-in-gait 1/39, cmu-41 1/41, cast 0/55, "
            "dance-27 0/27; a set is detected with at least 90% of its markers present when no other set matches "
            "more labels, or as many with 90% of its own): pass --markerset NAME or FILE");
}

TEST(MarkerSetDetection, RefusesLabelsThatMatchTwoSetsAlike) {
  // Plug-in Gait without LUPA RUPA LFRM RFRM T10: every dance-27 marker is there (27 of 27), and 34 of Plug-in
  // Gait's 39 (87%): the light set qualifies, but the labels hold more of the full one.
  std::vector<std::string> labels;
  for (const std::string& name : split(kPigLabels)) {
    if (name != "LUPA" && name != "RUPA" && name != "LFRM" && name != "RFRM" && name != "T10") labels.push_back(name);
  }
  auto detected = detect_marker_set(labels);
  ASSERT_FALSE(detected.ok());
  EXPECT_EQ(detected.error().message,
            "the 34 marker labels match more than one shipped marker set (plug-in-gait 34/39, cmu-41 28/41, cast "
            "0/55, dance-27 27/27; a set is detected with at least 90% of its markers present when no other set "
            "matches more labels, or as many with 90% of its own): pass --markerset NAME or FILE");
}

std::string one_marker_set(const std::string& marker) {
  return R"({"name": "mine", "description": "test", "markers": [)"
         R"({"name": "LASI", "segment": "Hips", "offset": [0.12, 0.06, 0.06]}, )" +
         marker + "]}";
}

std::string parse_error_of(const std::string& text) {
  auto parsed = parse_marker_set(text, "plug.json");
  if (parsed.ok()) return "parsed";
  EXPECT_EQ(parsed.error().kind, ErrorKind::Invalid);
  return parsed.error().message;
}

TEST(MarkerSetJson, AMarkersErrorsNameTheFileTheMarkerAndTheKey) {
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segment": "LeftKnee", "offset": [0.05, 0, 0]})")),
            "plug.json: marker 2 (LKNE): segment 'LeftKnee' is not a standard joint (Hips, LeftUpLeg, LeftLeg, "
            "LeftFoot, LeftToeBase, RightUpLeg, RightLeg, RightFoot, RightToeBase, LowerBack, Spine, Spine1, Neck, "
            "Neck1, Head, LeftShoulder, LeftArm, LeftForeArm, LeftHand, LeftFingerBase, LeftHandFinger1, LThumb, "
            "RightShoulder, RightArm, RightForeArm, RightHand, RightFingerBase, RightHandFinger1, RThumb)");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segment": "LeftLeg", "offset": [0.6, 0, 0]})")),
            "plug.json: marker 2 (LKNE): offset is 0.600 m from the joint (at most 0.5 m)");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segment": "LeftLeg", "offset": [0.05, 0]})")),
            "plug.json: marker 2 (LKNE): offset must be [x, y, z] in metres");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segment": "LeftLeg", "offset": [0.05, "0", 0]})")),
            "plug.json: marker 2 (LKNE): offset must be [x, y, z] in metres");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "offset": [0.05, 0, 0]})")),
            "plug.json: marker 2 (LKNE): has no segment");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segment": "LeftLeg"})")),
            "plug.json: marker 2 (LKNE): has no offset");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "segmnt": "LeftLeg", "offset": [0, 0, 0]})")),
            "plug.json: marker 2 (LKNE): unknown key 'segmnt' (name, aliases, segment, offset)");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"segment": "LeftLeg", "offset": [0, 0, 0]})")),
            "plug.json: marker 2: has no name");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "s:LKNE", "segment": "LeftLeg", "offset": [0, 0, 0]})")),
            "plug.json: marker 2: name 's:LKNE' holds ':' (a subject prefix is not part of a marker's name)");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "LKNE", "aliases": "L_FLE", "segment": "LeftLeg", )"
                                          R"("offset": [0, 0, 0]})")),
            "plug.json: marker 2 (LKNE): aliases must be a list of labels");
  EXPECT_EQ(parse_error_of(one_marker_set(R"(7)")), "plug.json: marker 2: must be an object");
}

TEST(MarkerSetJson, DuplicateNamesAndAliasesAreRefusedAsMatched) {
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "lasi", "segment": "Hips", "offset": [0, 0, 0]})")),
            "plug.json: marker 2 (lasi): name matches marker 1 (LASI)'s label 'LASI'");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "RASI", "aliases": ["Lasi"], "segment": "Hips", )"
                                          R"("offset": [0, 0, 0]})")),
            "plug.json: marker 2 (RASI): alias 'Lasi' matches marker 1 (LASI)'s label 'LASI'");
  EXPECT_EQ(parse_error_of(one_marker_set(R"({"name": "RASI", "aliases": ["R_IAS", "r.ias"], "segment": "Hips", )"
                                          R"("offset": [0, 0, 0]})")),
            "plug.json: marker 2 (RASI): alias 'r.ias' matches this marker's label 'R_IAS'");
}

TEST(MarkerSetJson, TheWholeSetsErrors) {
  EXPECT_EQ(parse_error_of(R"({"name": "x", "markers": []})"), "plug.json: markers must be a list of 1-1000 markers");
  EXPECT_EQ(parse_error_of(R"({"name": "x"})"), "plug.json: markers must be given");
  EXPECT_EQ(parse_error_of(R"({"markers": [{"name": "A", "segment": "Hips", "offset": [0, 0, 0]}]})"),
            "plug.json: name must be given (a non-empty string)");
  EXPECT_EQ(parse_error_of(R"({"name": "x", "colour": "red"})"),
            "plug.json: unknown key 'colour' (name, description, markers)");
  EXPECT_EQ(parse_error_of(R"([1, 2])"), "plug.json: a marker set is a JSON object");
  EXPECT_EQ(parse_error_of(R"({"name": "x",)").rfind("plug.json: not JSON: ", 0), 0u);
  // A user's set without a description or aliases is fine.
  auto parsed = parse_marker_set(R"({"name": "mine", "markers": [{"name": "A", "segment": "Head", )"
                                 R"("offset": [0, 0.1, 0.08]}]})",
                                 "mine.json");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->markers[0].segment, index_of(StandardJoint::Head));
  EXPECT_NEAR(parsed->markers[0].offset.z(), 0.08f, 1e-7f);
}

TEST(MarkerSetLoading, AShippedNameThenAFile) {
  auto pig = load_marker_set("plug-in-gait");
  ASSERT_TRUE(pig.ok()) << pig.error().message;
  EXPECT_EQ(pig->markers.size(), 39u);

  const auto dir = testing::scratch_dir("sets");
  const auto path = dir / "mine.json";
  std::ofstream(path) << marker_set_json(shipped("dance-27"));
  auto mine = load_marker_set(path.string());
  ASSERT_TRUE(mine.ok()) << mine.error().message;
  expect_same_set(*mine, shipped("dance-27"));

  std::ofstream(dir / "bad.json") << one_marker_set(R"({"name": "LKNE", "segment": "Knee", "offset": [0, 0, 0]})");
  auto bad = load_marker_set((dir / "bad.json").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind((dir / "bad.json").string() + ": marker 2 (LKNE): segment 'Knee'", 0), 0u);

  auto missing = load_marker_set("plug-in-gate");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::NotFound);
  EXPECT_EQ(missing.error().message,
            "marker set 'plug-in-gate' is neither a shipped set (plug-in-gait, cmu-41, cast, dance-27) nor a file");
  EXPECT_FALSE(load_marker_set(dir.string()).ok());  // a folder is not read
}

}  // namespace
}  // namespace mw
