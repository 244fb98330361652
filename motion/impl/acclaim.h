// Internal to motion/: the Acclaim ASF/AMC reader's shared parts (not installed). The public interface is
// motion/asf_amc.h. The ASF parser (asf_reader.cpp), the skeleton layout (acclaim_skeleton.cpp) and the AMC
// parser (amc_reader.cpp) share the line tokeniser and the parsed ASF declared here.
//
// Conventions of the format, as this reader applies them:
// - `:units length f` means file lengths are inches times f, so one file unit is 0.0254 / f metres
//   (CMU: length 0.45, one unit = 1/0.45 inch).
// - Rotation sequences (`axis 0 0 20 XYZ`, root `order ... RX RY RZ`, `dof rx ry rz`) are about fixed axes,
//   first listed applied first: on column vectors R = R(last) * ... * R(first), e.g. XYZ gives Rz * Ry * Rx.
//   The `axis` angles are always written x y z; the token only gives the sequence.
// - A bone's `axis` C is its local frame in world at rest and the AMC values M rotate it in that frame, so the
//   bone frame in world is W = W_parent * C_parent^-1 * C * M. The motion model keeps every rest frame
//   world-aligned (Q = W * C^-1), which gives the local rotation Q_parent^-1 * Q = C * M * C^-1.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/euler.h"
#include "motion/motion.h"
#include "motion/result.h"
#include "motion/skeleton.h"
#include "motion/text_scan.h"

namespace mw::impl {

inline constexpr double kMetresPerInch = 0.0254;
inline constexpr double kDefaultFrameRate = 120.0;  // CMU's rate; an AMC states none unless a comment does (HDM05)
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------------------------------
// Lines and tokens

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

struct Line {
  int number = 0;  // 1-based
  std::string_view text;
  std::string_view comment;  // the text after '#', if any
  std::vector<Token> tokens;
  int end_column() const { return static_cast<int>(text.size()) + 1; }
};

// Commas and parentheses separate tokens like spaces (the spec's rule; `limits (-160.0 20.0)`).
inline bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == ',' || c == '(' || c == ')';
}

class LineReader {
 public:
  explicit LineReader(std::string_view text) : cursor_(text) {}

  // Splits the next line into `line`; false at the end of the text.
  bool next(Line& line);

  int lines_read() const { return cursor_.line_number(); }

 private:
  LineCursor cursor_;
};

// Case-insensitive (ASCII) prefix test.
bool istarts_with(std::string_view text, std::string_view prefix);
// The token quoted for a message, cut at 40 characters.
std::string in_quotes(std::string_view text);
// A whole token as a finite number (fast_float: an AMC file holds ~10^5 numbers).
bool parse_number(std::string_view token, double& value);
bool parse_int(std::string_view token, long& value);
bool all_digits(std::string_view token);
// A text file must not be empty nor hold NUL bytes; the error says where an editor would show the first one.
std::optional<Error> check_text(std::string_view text, std::string_view file, std::string_view kind);

// ---------------------------------------------------------------------------------------------------------------
// The ASF as written, before it becomes a Skeleton

enum class Dof : unsigned char { Tx, Ty, Tz, Rx, Ry, Rz, L };

std::optional<Dof> parse_dof(std::string_view token);
inline bool is_rotation(Dof dof) { return dof == Dof::Rx || dof == Dof::Ry || dof == Dof::Rz; }
inline bool is_translation(Dof dof) { return dof == Dof::Tx || dof == Dof::Ty || dof == Dof::Tz; }
inline int dof_axis(Dof dof) { return is_rotation(dof) ? int(dof) - int(Dof::Rx) : int(dof) - int(Dof::Tx); }
std::string dof_list(const std::vector<Dof>& dofs);  // "rx ry rz"

struct AsfRoot {
  std::vector<Dof> order;                                 // the AMC root values, in file order
  EulerOrder axis = EulerOrder::XYZ;                      // sequence of the orientation preset
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // file length units
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  // ASF angle units, about x, y, z
};

struct AsfBone {
  std::string name;
  int line = 0;  // of its `begin`
  bool has_direction = false;
  bool has_length = false;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // world, at rest
  double length = 0.0;                                  // file length units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();       // ASF angle units, about x, y, z
  EulerOrder axis_order = EulerOrder::XYZ;
  std::vector<Dof> dofs;  // the AMC values of this bone, in file order
  int parent = -2;        // bone index, -1 for the root, -2 before the hierarchy names one
  std::vector<int> children;
};

struct Asf {
  double length_factor = 1.0;  // `:units length`: file lengths are inches times this
  bool degrees = true;         // `:units angle`
  AsfRoot root;
  std::vector<AsfBone> bones;
  std::vector<int> root_children;
  std::map<std::string, int, std::less<>> bone_index;
};

// Parses an ASF file; errors are file:line:column.
Result<Asf> parse_asf(std::string_view text, std::string_view file);

// ---------------------------------------------------------------------------------------------------------------
// The skeleton, and how each joint's AMC values become its tracks

struct JointTrack {
  std::vector<Dof> dofs;                                     // the joint's AMC values, in file order
  Eigen::Quaterniond axis = Eigen::Quaterniond::Identity();  // C; for the root the orientation preset
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();       // unit, world at rest (for `l`)
  bool translates = false;                                   // has tx, ty or tz (not the root)
  bool stretches = false;                                    // has l
};

struct Layout {
  Skeleton skeleton;
  std::vector<JointTrack> tracks;                         // per joint
  std::map<std::string, int, std::less<>> joint_by_name;  // "root" and the bone names
  std::vector<int> translated_joints;
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // metres, the `position` preset
  double metres_per_unit = 1.0;
  double angle_scale = 1.0;  // ASF angle unit to radians
};

// The skeleton of a parsed ASF in metres, and each joint's tracks.
Layout build_layout(const Asf& asf, double metres_per_unit);

// Parses an AMC motion of the layout's skeleton; `asf_degrees` is the ASF's angle unit unless the AMC says.
Result<Motion> parse_amc(std::string_view text, std::string_view file, const Layout& layout, bool asf_degrees);

}  // namespace mw::impl
