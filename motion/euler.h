// Euler orders as a type. An order names the axes in the sequence a file lists its rotation channels; the
// rotation is the intrinsic product R = R(axis0, a0) * R(axis1, a1) * R(axis2, a2), as BVH and ASF define it.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string_view>

#include "motion/result.h"

namespace mw {

enum class Axis : unsigned char { X = 0, Y = 1, Z = 2 };

enum class EulerOrder : unsigned char { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

std::array<Axis, 3> euler_axes(EulerOrder order);
std::optional<EulerOrder> euler_order_from_axes(Axis a0, Axis a1, Axis a2);
// "XYZ", "zyx": case-insensitive, as in ASF `axis` and `order` lines. The error lists the six orders.
Result<EulerOrder> parse_euler_order(std::string_view text);
std::string_view euler_order_name(EulerOrder order);

// angles_rad[k] is the angle about the k-th axis of the order.
Eigen::Quaterniond euler_to_quaternion(EulerOrder order, const Eigen::Vector3d& angles_rad);
// The inverse: angles in (-pi, pi], the middle one in [-pi/2, pi/2].
Eigen::Vector3d quaternion_to_euler(EulerOrder order, const Eigen::Quaterniond& rotation);

}  // namespace mw
