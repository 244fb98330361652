#include "db/skeleton_json.h"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace mw {
namespace {

using nlohmann::json;

constexpr std::array<std::pair<Channel, std::string_view>, 6> kChannelNames = {{
    {Channel::Xposition, "Xposition"},
    {Channel::Yposition, "Yposition"},
    {Channel::Zposition, "Zposition"},
    {Channel::Xrotation, "Xrotation"},
    {Channel::Yrotation, "Yrotation"},
    {Channel::Zrotation, "Zrotation"},
}};

constexpr std::array<std::pair<EulerOrder, std::string_view>, 6> kOrderNames = {{
    {EulerOrder::XYZ, "XYZ"},
    {EulerOrder::XZY, "XZY"},
    {EulerOrder::YXZ, "YXZ"},
    {EulerOrder::YZX, "YZX"},
    {EulerOrder::ZXY, "ZXY"},
    {EulerOrder::ZYX, "ZYX"},
}};

template <class Enum, size_t N>
std::string_view name_of(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [candidate, name] : names) {
    if (candidate == value) return name;
  }
  return "?";
}

template <class Enum, size_t N>
std::optional<Enum> value_of(const std::array<std::pair<Enum, std::string_view>, N>& names, std::string_view name) {
  for (const auto& [candidate, candidate_name] : names) {
    if (candidate_name == name) return candidate;
  }
  return std::nullopt;
}

json vector_json(const Eigen::Vector3f& v) {
  return json::array({static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())});
}

std::optional<Eigen::Vector3f> vector_from(const json& value) {
  if (!value.is_array() || value.size() != 3) return std::nullopt;
  Eigen::Vector3f v;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number()) return std::nullopt;
    const float f = static_cast<float>(value[i].get<double>());
    if (!std::isfinite(f)) return std::nullopt;
    v[i] = f;
  }
  return v;
}

Error joint_error(size_t index, const std::string& name, std::string_view what) {
  std::string message = "skeleton JSON: joint " + std::to_string(index);
  if (!name.empty()) message += " (" + name + ")";
  message += ": ";
  message += what;
  return Error{std::move(message)};
}

// The document's encoding and version.
Status check_encoding(const json& document) {
  if (!document.is_object()) return Error{"skeleton JSON: not an object"};
  const auto encoding = document.find("encoding");
  if (encoding == document.end() || !encoding->is_string() || *encoding != "motionwave-skeleton") {
    return Error{"skeleton JSON: \"encoding\" is not \"motionwave-skeleton\""};
  }
  const auto version = document.find("version");
  if (version == document.end() || !version->is_number_integer()) {
    return Error{"skeleton JSON: \"version\" is missing"};
  }
  if (version->get<int64_t>() != kSkeletonEncodingVersion) {
    return Error{"skeleton JSON: version " + std::to_string(version->get<int64_t>()) +
                 " is not supported (this build reads version " + std::to_string(kSkeletonEncodingVersion) + ")"};
  }
  return {};
}

// One entry of "joints"; `index` is its position (the root is 0, parents come first).
Result<Joint> decode_joint(const json& entry, size_t index) {
  if (!entry.is_object()) return joint_error(index, "", "not an object");
  Joint joint;
  const auto name = entry.find("name");
  if (name == entry.end() || !name->is_string() || name->get_ref<const std::string&>().empty()) {
    return joint_error(index, "", "\"name\" is not a non-empty string");
  }
  joint.name = name->get<std::string>();

  const auto parent = entry.find("parent");
  if (parent == entry.end() || !parent->is_number_integer()) return joint_error(index, joint.name, "no parent");
  const int64_t parent_index = parent->get<int64_t>();
  if (index == 0 ? parent_index != -1 : (parent_index < 0 || parent_index >= static_cast<int64_t>(index))) {
    return joint_error(
        index, joint.name,
        index == 0 ? "the root's parent must be -1" : "parent " + std::to_string(parent_index) + " is not before it");
  }
  joint.parent = static_cast<int>(parent_index);

  const auto offset = entry.find("offset");
  const auto offset_value = offset == entry.end() ? std::nullopt : vector_from(*offset);
  if (!offset_value) return joint_error(index, joint.name, "\"offset\" is not three finite numbers");
  joint.offset = *offset_value;

  const auto channels = entry.find("channels");
  if (channels == entry.end() || !channels->is_array() || channels->size() > 6) {
    return joint_error(index, joint.name, "\"channels\" is not an array of at most 6 names");
  }
  for (const json& channel : *channels) {
    const auto value =
        channel.is_string() ? value_of(kChannelNames, channel.get_ref<const std::string&>()) : std::nullopt;
    if (!value) return joint_error(index, joint.name, "unknown channel " + channel.dump());
    joint.channels.push_back(*value);
  }

  const auto order = entry.find("rotation_order");
  const auto order_value = (order != entry.end() && order->is_string())
                               ? value_of(kOrderNames, order->get_ref<const std::string&>())
                               : std::nullopt;
  if (!order_value) return joint_error(index, joint.name, "\"rotation_order\" is not one of XYZ ... ZYX");
  joint.rotation_order = *order_value;

  if (const auto end_site = entry.find("end_site"); end_site != entry.end()) {
    const auto end_value = vector_from(*end_site);
    if (!end_value) return joint_error(index, joint.name, "\"end_site\" is not three finite numbers");
    joint.end_site = *end_value;
  }
  return joint;
}

}  // namespace

std::string encode_skeleton(const Skeleton& skeleton) {
  json joints = json::array();
  for (const Joint& joint : skeleton.joints) {
    json channels = json::array();
    for (Channel channel : joint.channels) channels.push_back(name_of(kChannelNames, channel));
    json entry = {{"name", joint.name},
                  {"parent", joint.parent},
                  {"offset", vector_json(joint.offset)},
                  {"channels", std::move(channels)},
                  {"rotation_order", name_of(kOrderNames, joint.rotation_order)}};
    if (joint.end_site) entry["end_site"] = vector_json(*joint.end_site);
    joints.push_back(std::move(entry));
  }
  const json document = {{"encoding", "motionwave-skeleton"},
                         {"version", kSkeletonEncodingVersion},
                         {"source_format", skeleton.source_format},
                         {"unit_scale", skeleton.unit_scale},
                         {"joints", std::move(joints)}};
  // Invalid UTF-8 in a joint name is replaced rather than thrown about.
  return document.dump(-1, ' ', false, json::error_handler_t::replace);
}

Result<Skeleton> decode_skeleton(std::string_view text) {
  const json document = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return Error{"skeleton JSON: not valid JSON"};
  MW_TRY(check_encoding(document));

  Skeleton skeleton;
  const auto source_format = document.find("source_format");
  if (source_format == document.end() || !source_format->is_string()) {
    return Error{"skeleton JSON: \"source_format\" is not a string"};
  }
  skeleton.source_format = source_format->get<std::string>();
  const auto unit_scale = document.find("unit_scale");
  if (unit_scale == document.end() || !unit_scale->is_number() || !std::isfinite(unit_scale->get<double>()) ||
      unit_scale->get<double>() <= 0) {
    return Error{"skeleton JSON: \"unit_scale\" is not a positive number"};
  }
  skeleton.unit_scale = unit_scale->get<double>();

  const auto joints = document.find("joints");
  if (joints == document.end() || !joints->is_array() || joints->empty()) {
    return Error{"skeleton JSON: \"joints\" is not a non-empty array"};
  }
  skeleton.joints.reserve(joints->size());
  for (size_t index = 0; index < joints->size(); ++index) {
    MW_ASSIGN_OR_RETURN(Joint joint, decode_joint((*joints)[index], index));
    skeleton.joints.push_back(std::move(joint));
  }
  return skeleton;
}

}  // namespace mw
