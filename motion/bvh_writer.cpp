// BVH writer. Every joint gets its rotation channels in its skeleton's Euler order; the root and joints whose
// translation is animated also get position channels. The root's OFFSET is 0 0 0 and its position channels hold
// absolute positions: the BVH convention (and three.js' BVHLoader) adds OFFSET to the channels, so this is the one
// way every reader puts the body where it was.
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motion/bvh.h"

namespace mw {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

class Writer {
 public:
  Writer(const Skeleton& skeleton, const Motion& motion, const BvhWriteOptions& options)
      : skeleton_(skeleton),
        motion_(motion),
        options_(options),
        scale_(options.source_units && skeleton.unit_scale > 0 ? 1.0 / skeleton.unit_scale : 1.0) {
    children_.resize(skeleton.joints.size());
    for (int j = 1; j < skeleton.joint_count(); ++j) children_[skeleton.joints[j].parent].push_back(j);
    slots_.assign(skeleton.joints.size(), -1);
    for (size_t s = 0; s < motion.translated_joints.size(); ++s) slots_[motion.translated_joints[s]] = int(s);
  }

  std::string run() {
    out_ += "HIERARCHY\n";
    write_joint(0, 0);
    out_ += "MOTION\n";
    out_ += "Frames: " + std::to_string(motion_.frame_count) + "\n";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "Frame Time: %.9g\n", motion_.frame_rate > 0 ? 1.0 / motion_.frame_rate : 0.0);
    out_ += buffer;
    for (int f = 0; f < motion_.frame_count; ++f) write_frame(f);
    return std::move(out_);
  }

 private:
  void indent(int depth) { out_.append(static_cast<size_t>(depth), '\t'); }

  void append_number(double value) {
    char buffer[48];
    const int n = std::snprintf(buffer, sizeof buffer, "%.*f", options_.precision, value);
    // "-0.000000" reads back as zero but looks like noise.
    if (std::string_view(buffer, n).find_first_not_of("-0.") == std::string_view::npos) {
      out_ += '0';
    } else {
      out_.append(buffer, n);
    }
  }

  void write_vector(const Eigen::Vector3f& v) {
    for (int k = 0; k < 3; ++k) {
      out_ += ' ';
      append_number(v[k] * scale_);
    }
  }

  bool has_positions(int joint) const { return joint == 0 || slots_[joint] >= 0; }

  void write_joint(int joint, int depth) {
    const Joint& j = skeleton_.joints[joint];
    indent(depth);
    out_ += joint == 0 ? "ROOT " : "JOINT ";
    out_ += j.name.empty() ? "joint" + std::to_string(joint) : j.name;
    out_ += '\n';
    indent(depth);
    out_ += "{\n";
    indent(depth + 1);
    out_ += "OFFSET";
    const Eigen::Vector3f offset = joint == 0 ? Eigen::Vector3f::Zero() : j.offset;
    write_vector(offset);
    out_ += '\n';
    indent(depth + 1);
    const auto axes = euler_axes(j.rotation_order);
    out_ += has_positions(joint) ? "CHANNELS 6 Xposition Yposition Zposition" : "CHANNELS 3";
    for (Axis axis : axes) {
      out_ += ' ';
      out_ += static_cast<char>('X' + static_cast<int>(axis));
      out_ += "rotation";
    }
    out_ += '\n';
    for (int child : children_[joint]) write_joint(child, depth + 1);
    if (children_[joint].empty()) {
      indent(depth + 1);
      out_ += "End Site\n";
      indent(depth + 1);
      out_ += "{\n";
      indent(depth + 2);
      out_ += "OFFSET";
      write_vector(j.end_site.value_or(Eigen::Vector3f::Zero()));
      out_ += '\n';
      indent(depth + 1);
      out_ += "}\n";
    }
    indent(depth);
    out_ += "}\n";
  }

  void write_frame(int frame) {
    bool first = true;
    auto separator = [&] {
      if (!first) out_ += ' ';
      first = false;
    };
    write_frame_joint(0, frame, separator);
    out_ += '\n';
  }

  template <class Separator>
  void write_frame_joint(int joint, int frame, Separator& separator) {
    if (has_positions(joint)) {
      const Eigen::Vector3f position = joint == 0 ? Eigen::Vector3f(motion_.root_position(frame))
                                                  : Eigen::Vector3f(motion_.joint_translation(frame, slots_[joint]));
      for (int k = 0; k < 3; ++k) {
        separator();
        append_number(position[k] * scale_);
      }
    }
    const Eigen::Quaterniond rotation = motion_.local_rotation(frame, joint).cast<double>();
    const Eigen::Vector3d angles = quaternion_to_euler(skeleton_.joints[joint].rotation_order, rotation);
    for (int k = 0; k < 3; ++k) {
      separator();
      append_number(angles[k] * kRadToDeg);
    }
    for (int child : children_[joint]) write_frame_joint(child, frame, separator);
  }

  const Skeleton& skeleton_;
  const Motion& motion_;
  const BvhWriteOptions& options_;
  const double scale_;
  std::vector<std::vector<int>> children_;
  std::vector<int> slots_;
  std::string out_;
};

}  // namespace

std::string write_bvh(const Skeleton& skeleton, const Motion& motion, const BvhWriteOptions& options) {
  if (skeleton.joints.empty()) return {};
  // Every reader and the library refuse skeletons over the limits, so nothing written here is refused on reading.
  assert(!skeleton_limits_problem(skeleton).has_value());
  return Writer(skeleton, motion, options).run();
}

}  // namespace mw
