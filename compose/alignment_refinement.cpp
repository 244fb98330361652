#include "compose/alignment_refinement.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <string>

namespace mw {
namespace {

// r = scale (a - (R_y(yaw) b + t)), with t = (dx, dy, dz) for positions and none for velocities.
struct PointResidual {
  Eigen::Vector3d a, b;
  double scale = 1.0;
  bool translate = true;

  template <class T>
  bool operator()(const T* yaw, const T* translation_xz, const T* height, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(yaw[0]), s = sin(yaw[0]);
    T x = c * b.x() + s * b.z(), y = T(b.y()), z = -s * b.x() + c * b.z();
    if (translate) {
      x += translation_xz[0];
      y += height[0];
      z += translation_xz[1];
    }
    residual[0] = T(scale) * (T(a.x()) - x);
    residual[1] = T(scale) * (T(a.y()) - y);
    residual[2] = T(scale) * (T(a.z()) - z);
    return true;
  }
};

struct Parameters {
  double yaw = 0.0;
  double translation_xz[2] = {0.0, 0.0};
  double height = 0.0;
};

// The problem over the window; loss functions are owned by the problem (Ceres deletes each once).
void build_problem(ceres::Problem& problem, const WindowPoints& points, Parameters& parameters,
                   const RefinementOptions& options) {
  auto robust = [&]() -> ceres::LossFunction* {
    if (options.loss == RobustLoss::Cauchy) return new ceres::CauchyLoss(options.loss_scale_m);
    return new ceres::HuberLoss(options.loss_scale_m);
  };
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double scale, bool translate, double weight) {
    auto* cost = new ceres::AutoDiffCostFunction<PointResidual, 3, 1, 2, 1>(new PointResidual{a, b, scale, translate});
    problem.AddResidualBlock(cost, new ceres::ScaledLoss(robust(), weight, ceres::TAKE_OWNERSHIP), &parameters.yaw,
                             parameters.translation_xz, &parameters.height);
  };
  for (size_t p = 0; p < points.weights.size(); ++p) {
    add(points.a_positions[p], points.b_positions[p], 1.0, true, points.weights[p]);
    if (options.velocity_weight_s > 0) {
      add(points.a_velocities[p], points.b_velocities[p], options.velocity_weight_s, false, points.weights[p]);
    }
  }
}

Parameters parameters_of(const RootAlignment& alignment) {
  Parameters parameters;
  parameters.yaw = alignment.yaw_rad;
  parameters.translation_xz[0] = alignment.dx_m;
  parameters.translation_xz[1] = alignment.dz_m;
  parameters.height = alignment.dy_m;
  return parameters;
}

// Ceres' message as one line of a report: its first line, without pointer addresses, at most 160 characters.
std::string one_line_reason(const std::string& message) {
  std::string line = message.substr(0, message.find('\n'));
  std::string out;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '0' && i + 1 < line.size() && (line[i + 1] == 'x' || line[i + 1] == 'X')) {
      size_t end = i + 2;
      while (end < line.size() && std::isxdigit(static_cast<unsigned char>(line[end]))) ++end;
      if (end > i + 2) {
        out += "(address)";
        i = end - 1;
        continue;
      }
    }
    out += line[i];
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '\r' || out.back() == '.')) out.pop_back();
  if (out.size() > 160) out = out.substr(0, 157) + "...";
  return out.empty() ? std::string("no reason given") : out;
}

}  // namespace

WindowPoints sample_window_points(std::span<const float> a_global_positions, int a_frame_count, int a_frame,
                                  std::span<const float> b_global_positions, int b_frame_count, int b_frame,
                                  int joint_count, double frame_rate, const WindowSampling& sampling) {
  WindowPoints points;
  const double joint_share = 1.0 / double(sampling.joints.size());
  auto position = [&](std::span<const float> positions, int frames, int frame, int joint) {
    frame = std::clamp(frame, 0, frames - 1);
    const float* p = &positions[(size_t(frame) * joint_count + joint) * 3];
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  auto velocity = [&](std::span<const float> positions, int frames, int frame, int joint) {
    const int before = std::clamp(frame - 1, 0, frames - 1), after = std::clamp(frame + 1, 0, frames - 1);
    if (after == before) return Eigen::Vector3d::Zero().eval();
    return ((position(positions, frames, after, joint) - position(positions, frames, before, joint)) * frame_rate /
            double(after - before))
        .eval();
  };
  for (size_t s = 0; s < sampling.offsets_frames.size(); ++s) {
    const int fa = std::clamp(a_frame + sampling.offsets_frames[s], 0, a_frame_count - 1);
    const int fb = std::clamp(b_frame + sampling.offsets_frames[s], 0, b_frame_count - 1);
    for (int joint : sampling.joints) {
      points.a_positions.push_back(position(a_global_positions, a_frame_count, fa, joint));
      points.b_positions.push_back(position(b_global_positions, b_frame_count, fb, joint));
      points.a_velocities.push_back(velocity(a_global_positions, a_frame_count, fa, joint));
      points.b_velocities.push_back(velocity(b_global_positions, b_frame_count, fb, joint));
      points.weights.push_back(sampling.weights[s] * joint_share);
    }
  }
  return points;
}

double alignment_cost(const WindowPoints& points, const RootAlignment& alignment, const RefinementOptions& options) {
  Parameters parameters = parameters_of(alignment);
  ceres::Problem problem;
  build_problem(problem, points, parameters, options);
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

Result<RefinedAlignment> refine_alignment(const WindowPoints& points, const RootAlignment& initial,
                                          const RefinementOptions& options) {
  if (points.weights.empty()) return Error{"alignment refinement: the window has no points"};
  if (!(options.loss_scale_m > 0)) return Error{"alignment refinement: loss_scale_m must be > 0"};
  // Ceres would log its multi-line report of a residual it cannot evaluate to standard error: refused here instead.
  for (size_t k = 0; k < points.weights.size(); ++k) {
    const bool finite = std::isfinite(points.weights[k]) &&
                        (k >= points.a_positions.size() || points.a_positions[k].allFinite()) &&
                        (k >= points.b_positions.size() || points.b_positions[k].allFinite()) &&
                        (k >= points.a_velocities.size() || points.a_velocities[k].allFinite()) &&
                        (k >= points.b_velocities.size() || points.b_velocities[k].allFinite());
    if (!finite) {
      return Error{"alignment refinement failed (not finite): point " + std::to_string(k) +
                   " of the window is not finite"};
    }
  }
  Parameters parameters = parameters_of(initial);
  ceres::Problem problem;
  build_problem(problem, points, parameters, options);
  if (options.refine_height) {
    problem.SetParameterLowerBound(&parameters.height, 0, -options.max_height_offset_m);
    problem.SetParameterUpperBound(&parameters.height, 0, options.max_height_offset_m);
  } else {
    problem.SetParameterBlockConstant(&parameters.height);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Error{std::string("alignment refinement failed (") +
                 ceres::TerminationTypeToString(summary.termination_type) + "): " + one_line_reason(summary.message)};
  }

  RefinedAlignment out;
  out.closed_form = initial;
  out.refined = {wrap_heading_rad(parameters.yaw), parameters.translation_xz[0], parameters.translation_xz[1],
                 options.refine_height ? parameters.height : initial.dy_m};
  // Both costs evaluated the same way, at the parameters returned; a refinement that is no better is not taken.
  out.cost_closed_form = alignment_cost(points, initial, options);
  out.cost_refined = alignment_cost(points, out.refined, options);
  if (!(out.cost_refined <= out.cost_closed_form)) {
    out.refined = initial;
    out.cost_refined = out.cost_closed_form;
  }
  out.iterations = int(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  return out;
}

std::vector<double> position_residuals_m(const WindowPoints& points, const RootAlignment& alignment) {
  std::vector<double> residuals;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(alignment.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d translation(alignment.dx_m, alignment.dy_m, alignment.dz_m);
  for (size_t p = 0; p < points.weights.size(); ++p) {
    residuals.push_back((points.a_positions[p] - (rotation * points.b_positions[p] + translation)).norm());
  }
  return residuals;
}

}  // namespace mw
