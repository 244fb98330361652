#include "compose/transition_blend.h"

#include <cmath>

#include "motion/enum_names.h"

namespace mw {

namespace {

constexpr EnumName<TransitionBlend> kBlends[] = {{TransitionBlend::Linear, "linear"},
                                                 {TransitionBlend::Hermite, "hermite"},
                                                 {TransitionBlend::Inertial, "inertial"}};

}  // namespace

std::string_view blend_name(TransitionBlend blend) { return enum_name(kBlends, blend); }
Result<TransitionBlend> parse_blend(std::string_view name) { return parse_enum_name(kBlends, name, "blend"); }
std::vector<std::string> blend_names() { return enum_names(kBlends); }

Eigen::Vector3f quaternion_log(const Eigen::Quaternionf& q_in) {
  Eigen::Quaternionf q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const float sine = q.vec().norm();
  if (sine < 1e-7f) return 2.0f * q.vec();
  return (2.0f * std::atan2(sine, q.w()) / sine) * q.vec();
}

Eigen::Quaternionf quaternion_exp(const Eigen::Vector3f& v) {
  const float angle = v.norm();
  if (angle < 1e-7f) return Eigen::Quaternionf(1.0f, 0.5f * v.x(), 0.5f * v.y(), 0.5f * v.z()).normalized();
  return Eigen::Quaternionf(Eigen::AngleAxisf(angle, v / angle));
}

namespace {

struct Hermite {
  double h00, h10, h01, h11;
};

Hermite hermite_basis(double t) {
  const double t3 = t * t * t, t4 = t3 * t, t5 = t4 * t;
  return {1 - 10 * t3 + 15 * t4 - 6 * t5, t - 6 * t3 + 8 * t4 - 3 * t5, 10 * t3 - 15 * t4 + 6 * t5,
          -4 * t3 + 7 * t4 - 3 * t5};
}

// Bollo's quintic: the offset x0 with velocity v0 (per frame) decayed to rest at T frames, evaluated at s frames.
Eigen::Vector3f inertial_offset(const Eigen::Vector3f& x0, const Eigen::Vector3f& v0, double T, double s) {
  Eigen::Vector3f out;
  for (int c = 0; c < 3; ++c) {
    const double x = x0[c], v = v0[c];
    const double a0 = (-8.0 * v * T - 20.0 * x) / (T * T);
    const double A = -(a0 * T * T + 6.0 * v * T + 12.0 * x) / (2.0 * std::pow(T, 5));
    const double B = (3.0 * a0 * T * T + 16.0 * v * T + 30.0 * x) / (2.0 * std::pow(T, 4));
    const double C = -(3.0 * a0 * T * T + 12.0 * v * T + 20.0 * x) / (2.0 * std::pow(T, 3));
    out[c] = float((((A * s + B) * s + C) * s + 0.5 * a0) * s * s + v * s + x);
  }
  return out;
}

// Same hemisphere as `reference`.
Eigen::Quaternionf near(const Eigen::Quaternionf& q, const Eigen::Quaternionf& reference) {
  return q.dot(reference) < 0 ? Eigen::Quaternionf(-q.coeffs()) : q;
}

}  // namespace

Eigen::Vector3f blend_vector(TransitionBlend blend, const TrackEnds<Eigen::Vector3f>& e, int k, int h) {
  const double T = h + 1.0, t = k / T;
  switch (blend) {
    case TransitionBlend::Linear:
      break;
    case TransitionBlend::Hermite: {
      const Hermite w = hermite_basis(t);
      const Eigen::Vector3f va = (e.a - e.a_before) * float(T), vb = (e.b_after - e.b) * float(T);
      return float(w.h00) * e.a + float(w.h10) * va + float(w.h01) * e.b + float(w.h11) * vb;
    }
    case TransitionBlend::Inertial: {
      const Eigen::Vector3f step = e.b_after - e.b;
      const auto target = [&](double s) -> Eigen::Vector3f { return e.b - float(T - s) * step; };
      const Eigen::Vector3f x0 = e.a - target(0), x_before = e.a_before - target(-1);
      return target(k) + inertial_offset(x0, x0 - x_before, T, k);
    }
  }
  return (1.0f - float(t)) * e.a + float(t) * e.b;
}

Eigen::Quaternionf blend_rotation(TransitionBlend blend, TrackEnds<Eigen::Quaternionf> e, int k, int h) {
  const double T = h + 1.0, t = k / T;
  e.a_before = near(e.a_before, e.a);
  e.b = near(e.b, e.a);
  e.b_after = near(e.b_after, e.b);
  switch (blend) {
    case TransitionBlend::Linear:
      break;
    case TransitionBlend::Hermite: {
      const Hermite w = hermite_basis(t);
      const Eigen::Vector3f d = quaternion_log(e.a.conjugate() * e.b);
      const Eigen::Vector3f wa = quaternion_log(e.a_before.conjugate() * e.a) * float(T);
      const Eigen::Vector3f wb = quaternion_log(e.b.conjugate() * e.b_after) * float(T);
      return (e.a * quaternion_exp(float(w.h10) * wa + float(w.h01) * d + float(w.h11) * wb)).normalized();
    }
    case TransitionBlend::Inertial: {
      const Eigen::Vector3f omega = quaternion_log(e.b.conjugate() * e.b_after);
      const auto target = [&](double s) { return e.b * quaternion_exp(-float(T - s) * omega); };
      const Eigen::Vector3f x0 = quaternion_log(target(0).conjugate() * e.a);
      const Eigen::Vector3f x_before = quaternion_log(target(-1).conjugate() * e.a_before);
      return (target(k) * quaternion_exp(inertial_offset(x0, x0 - x_before, T, k))).normalized();
    }
  }
  return e.a.slerp(float(t), e.b).normalized();
}

}  // namespace mw
