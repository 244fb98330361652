// Marker-set definitions: which segment of the standard skeleton (body/standard_skeleton.h) each marker sits on, and
// roughly where. Shipped sets are compiled in (markers/sets/*.json); a user's set is a JSON file of the same schema
// (docs/markers.md, "Marker sets").
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/result.h"

namespace mw {

struct MarkerDefinition {
  std::string name;                  // the label as studios write it ("LKNE")
  std::vector<std::string> aliases;  // other labels that mean this marker ("L_FLE")
  int segment = 0;                   // index of a standard joint: the marker moves with that joint's frame
  // Approximate position in the segment's frame, metres: at the standard skeleton's rest pose every frame is world
  // aligned (+Y up, facing +Z, the character's left on +X), so this is the marker minus the joint at rest.
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
};

struct MarkerSet {
  std::string name;         // "plug-in-gait", "cmu-41", "cast", "dance-27"
  std::string description;  // one line
  std::vector<MarkerDefinition> markers;

  // Index of the definition whose name or alias matches `label` (see marker_label_key), or -1.
  int find(std::string_view label) const;
};

// A label as matched against a set: the part after the last ':' (Vicon's "subject:LKNE"), upper case, with '-',
// ' ' and '.' read as '_'.
std::string marker_label_key(std::string_view label);

// Parses a marker set's JSON; errors name `file_name` and the offending marker or key.
Result<MarkerSet> parse_marker_set(std::string_view json_text, std::string_view file_name);
std::string marker_set_json(const MarkerSet& set);

// The shipped sets, in a fixed order.
std::span<const MarkerSet> shipped_marker_sets();

// A shipped set by name, else a JSON file at that path; NotFound names the shipped sets.
Result<MarkerSet> load_marker_set(std::string_view name_or_path);

// The standard joints whose rotation the set observes: three non-collinear points (one at least 1 cm off the line
// through two others) among the segment's own markers and its child joints' markers, at rest. In joint order.
std::vector<int> determined_joints(const MarkerSet& set);
std::vector<std::string> determined_joint_names(const MarkerSet& set);

// How a capture's labels match a set: the capture's marker index of each definition (-1 where absent).
struct MarkerSetMatch {
  const MarkerSet* set = nullptr;
  std::vector<int> capture_marker;  // [set.markers.size()]
  int matched = 0;                  // definitions found in the capture
};
MarkerSetMatch match_marker_set(const MarkerSet& set, std::span<const std::string> labels);

// The one shipped set that matches the labels (at least 90% of its markers present, and more than any other), or
// an Invalid error listing how well each set matched and saying to pass --markerset.
Result<MarkerSet> detect_marker_set(std::span<const std::string> labels);

}  // namespace mw
