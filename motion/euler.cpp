#include "motion/euler.h"

#include <cmath>

#include "motion/text_scan.h"

namespace mw {
namespace {

constexpr std::array<std::array<Axis, 3>, 6> kOrderAxes = {{
    {Axis::X, Axis::Y, Axis::Z},
    {Axis::X, Axis::Z, Axis::Y},
    {Axis::Y, Axis::X, Axis::Z},
    {Axis::Y, Axis::Z, Axis::X},
    {Axis::Z, Axis::X, Axis::Y},
    {Axis::Z, Axis::Y, Axis::X},
}};
constexpr std::array<std::string_view, 6> kOrderNames = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

Eigen::Vector3d unit_axis(Axis axis) { return Eigen::Vector3d::Unit(static_cast<int>(axis)); }

double wrap_pi(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);
  return angle <= -M_PI ? angle + 2.0 * M_PI : angle;
}

}  // namespace

std::array<Axis, 3> euler_axes(EulerOrder order) { return kOrderAxes[static_cast<int>(order)]; }

std::optional<EulerOrder> euler_order_from_axes(Axis a0, Axis a1, Axis a2) {
  for (int i = 0; i < 6; ++i) {
    if (kOrderAxes[i][0] == a0 && kOrderAxes[i][1] == a1 && kOrderAxes[i][2] == a2) return EulerOrder(i);
  }
  return std::nullopt;
}

Result<EulerOrder> parse_euler_order(std::string_view text) {
  for (size_t i = 0; i < kOrderNames.size(); ++i) {
    if (iequals(text, kOrderNames[i])) return EulerOrder(i);
  }
  return unknown_name_error("Euler order", text, kOrderNames);
}

std::string_view euler_order_name(EulerOrder order) { return kOrderNames[static_cast<int>(order)]; }

Eigen::Quaterniond euler_to_quaternion(EulerOrder order, const Eigen::Vector3d& angles_rad) {
  const auto axes = euler_axes(order);
  return Eigen::AngleAxisd(angles_rad[0], unit_axis(axes[0])) * Eigen::AngleAxisd(angles_rad[1], unit_axis(axes[1])) *
         Eigen::AngleAxisd(angles_rad[2], unit_axis(axes[2]));
}

Eigen::Vector3d quaternion_to_euler(EulerOrder order, const Eigen::Quaterniond& rotation) {
  const auto axes = euler_axes(order);
  const Eigen::Matrix3d m = rotation.normalized().toRotationMatrix();
  // Tait-Bryan angles for R = R_i(a) R_j(b) R_k(c): with the parity sign s of (i, j, k),
  // m(i,k) = s * sin(b); a and c follow from the remaining entries of row j / column k.
  const int i = static_cast<int>(axes[0]);
  const int j = static_cast<int>(axes[1]);
  const int k = static_cast<int>(axes[2]);
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::clamp(s * m(i, k), -1.0, 1.0);
  const double b = std::asin(sin_b);
  double a = 0.0;
  double c = 0.0;
  if (std::abs(sin_b) < 1.0 - 1e-12) {
    a = std::atan2(-s * m(j, k), m(k, k));
    c = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Gimbal lock: only a + c (or a - c) is determined; put it all in a.
    a = std::atan2(s * m(k, j), m(j, j));
    c = 0.0;
  }
  return {wrap_pi(a), b, wrap_pi(c)};
}

}  // namespace mw
