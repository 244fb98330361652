// The marker solver: docs/markers.md, "Solving". Ceres stays inside this file.
#include "markers/marker_solve.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "body/standard_skeleton.h"
#include "motion/kinematics.h"

namespace mw {
namespace {

constexpr int kJoints = kStandardJointCount;

// The skeleton as the solver sees it: the joints with a marker on them or below them (slots; slot 0 the root), the
// others held at rest. A pose is one parameter block: the root's position, then each slot's rotation (angle-axis).
struct SolveModel {
  std::vector<int> slot_joint;
  std::array<int, kJoints> joint_slot{};
  std::array<Eigen::Vector3d, kJoints> rest_offset{};
  std::array<int, kJoints> scale_index{};       // index into the scales block, -1 for the root
  std::array<int, kJoints> own_markers{};       // markers on each joint's own segment
  std::array<std::vector<int>, kJoints> chain;  // the joints from the root down to each joint
  int scale_count = 0;

  int pose_size() const { return 3 + 3 * static_cast<int>(slot_joint.size()); }
};

// One of the set's markers found in the capture.
struct SolveMarker {
  int capture_index = 0;
  int joint = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // the set's approximate offset
  std::string name;
};

SolveModel make_model(const std::vector<SolveMarker>& markers) {
  const Skeleton& skeleton = standard_skeleton();
  SolveModel model;
  std::array<bool, kJoints> carries{};
  for (const SolveMarker& marker : markers) {
    ++model.own_markers[marker.joint];
    for (int joint = marker.joint; joint >= 0; joint = skeleton.joints[joint].parent) carries[joint] = true;
  }
  carries[0] = true;
  for (int joint = 0; joint < kJoints; ++joint) {
    model.rest_offset[joint] = skeleton.joints[joint].offset.cast<double>();
    model.joint_slot[joint] = carries[joint] ? static_cast<int>(model.slot_joint.size()) : -1;
    if (carries[joint]) model.slot_joint.push_back(joint);
    model.scale_index[joint] = (carries[joint] && joint != 0) ? model.scale_count++ : -1;
    const int parent = skeleton.joints[joint].parent;
    if (parent >= 0) model.chain[joint] = model.chain[parent];
    model.chain[joint].push_back(joint);
  }
  return model;
}

// Where a marker on `joint` at `offset` (its frame) is: forward kinematics down the marker's chain only.
// `blocks[0]` is the root's position, `blocks[1 + k]` the rotation (angle-axis) of the chain's k-th joint; `scales`
// the bone scales. Quaternions in Ceres order (w, x, y, z).
template <typename T, typename S>
void marker_position(const SolveModel& model, int joint, T const* const* blocks, const S* scales, const S* offset,
                     T* out) {
  T rotation[4];
  ceres::AngleAxisToQuaternion(blocks[1], rotation);
  T position[3] = {blocks[0][0], blocks[0][1], blocks[0][2]};
  const std::vector<int>& chain = model.chain[joint];
  for (size_t k = 1; k < chain.size(); ++k) {
    const int link = chain[k];
    const S scale = scales[model.scale_index[link]];
    const T bone[3] = {T(scale * model.rest_offset[link].x()), T(scale * model.rest_offset[link].y()),
                       T(scale * model.rest_offset[link].z())};
    T moved[3];
    ceres::UnitQuaternionRotatePoint(rotation, bone, moved);
    for (int axis = 0; axis < 3; ++axis) position[axis] += moved[axis];
    T local[4];
    T composed[4];
    ceres::AngleAxisToQuaternion(blocks[1 + k], local);
    ceres::QuaternionProduct(rotation, local, composed);
    std::copy(composed, composed + 4, rotation);
  }
  const T marker[3] = {T(offset[0]), T(offset[1]), T(offset[2])};
  T moved[3];
  ceres::UnitQuaternionRotatePoint(rotation, marker, moved);
  for (int axis = 0; axis < 3; ++axis) out[axis] = position[axis] + moved[axis];
}

// One marker in one frame: the solved marker minus the observed one, times the sample's weight (0 when missing).
// Its parameters are the root's position and the rotations down its chain; calibrating, also the bone scales and
// the marker's offset.
struct MarkerCost {
  const SolveModel* model;
  int joint;
  const double* observed;  // [3], read at each evaluation: a frame's problem is reused for the next frame
  const double* weight;
  const double* scales;  // solving: the calibrated scales
  const double* offset;  // solving: the calibrated offset
  bool calibrating;

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    T solved[3];
    if (calibrating) {
      const size_t links = model->chain[joint].size();
      marker_position(*model, joint, parameters, parameters[links + 1], parameters[links + 2], solved);
    } else {
      marker_position(*model, joint, parameters, scales, offset, solved);
    }
    for (int axis = 0; axis < 3; ++axis) residuals[axis] = T(*weight) * (solved[axis] - T(observed[axis]));
    return true;
  }
};

// The parameter blocks of a marker's cost within one pose array (and, calibrating, the scales and its offset).
std::vector<double*> marker_blocks(const SolveModel& model, int joint, double* pose, double* scales, double* offset) {
  std::vector<double*> blocks = {pose};
  for (const int link : model.chain[joint]) blocks.push_back(pose + 3 + 3 * model.joint_slot[link]);
  if (scales != nullptr) {
    blocks.push_back(scales);
    blocks.push_back(offset);
  }
  return blocks;
}

ceres::CostFunction* marker_cost(const MarkerCost& cost) {
  auto* function = new ceres::DynamicAutoDiffCostFunction<MarkerCost, 8>(new MarkerCost(cost));
  function->AddParameterBlock(3);
  for (size_t k = 0; k < cost.model->chain[cost.joint].size(); ++k) function->AddParameterBlock(3);
  if (cost.calibrating) {
    function->AddParameterBlock(cost.model->scale_count);
    function->AddParameterBlock(3);
  }
  function->SetNumResiduals(3);
  return function;
}

// A soft joint limit: a hinge's rotation about `axis` past `limit` radians the wrong way (a knee bending forward,
// an elbow backward) costs the limit weight per radian beyond it.
struct JointLimit {
  int joint;
  int axis;
  double sign;  // the direction that is past the limit
  double limit;
};
constexpr std::array<JointLimit, 4> kJointLimits = {{
    {static_cast<int>(StandardJoint::LeftLeg), 0, -1.0, 0.1},
    {static_cast<int>(StandardJoint::RightLeg), 0, -1.0, 0.1},
    {static_cast<int>(StandardJoint::LeftForeArm), 1, 1.0, 0.1},
    {static_cast<int>(StandardJoint::RightForeArm), 1, -1.0, 0.1},
}};

// A block's regular terms, linear or piecewise linear with an analytic Jacobian: temporal smoothness (the change
// from the previous frame's value), a weak prior toward rest that pins what the markers leave free (the spine's
// share of a trunk bend), and a joint's soft limit.
class BlockRegularity : public ceres::SizedCostFunction<7, 3> {
 public:
  BlockRegularity(const double* previous, const double* smoothness, double prior, const JointLimit* limit,
                  double limit_weight)
      : previous_(previous), smoothness_(smoothness), prior_(prior), limit_(limit), limit_weight_(limit_weight) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* value = parameters[0];
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
    if (jacobian != nullptr) std::fill(jacobian, jacobian + 21, 0.0);
    for (int i = 0; i < 3; ++i) {
      residuals[i] = *smoothness_ * (value[i] - previous_[i]);
      residuals[3 + i] = prior_ * value[i];
      if (jacobian != nullptr) {
        jacobian[i * 3 + i] = *smoothness_;
        jacobian[(3 + i) * 3 + i] = prior_;
      }
    }
    residuals[6] = 0.0;
    if (limit_ != nullptr) {
      const double past = limit_->sign * value[limit_->axis] - limit_->limit;
      if (past > 0) {
        residuals[6] = limit_weight_ * past;
        if (jacobian != nullptr) jacobian[6 * 3 + limit_->axis] = limit_weight_ * limit_->sign;
      }
    }
    return true;
  }

 private:
  const double* previous_;
  const double* smoothness_;  // 0 for a frame solved from scratch
  double prior_;
  const JointLimit* limit_;
  double limit_weight_;
};

const JointLimit* limit_of(int joint) {
  for (const JointLimit& limit : kJointLimits) {
    if (limit.joint == joint) return &limit;
  }
  return nullptr;
}

// A weighted pull of a block toward a target: the bone scales toward 1, an offset toward the set's.
class BlockPrior : public ceres::CostFunction {
 public:
  BlockPrior(std::vector<double> target, std::vector<double> weight)
      : target_(std::move(target)), weight_(std::move(weight)) {
    set_num_residuals(static_cast<int>(target_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(target_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int size = static_cast<int>(target_.size());
    for (int i = 0; i < size; ++i) residuals[i] = weight_[i] * (parameters[0][i] - target_[i]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::fill(jacobians[0], jacobians[0] + size * size, 0.0);
      for (int i = 0; i < size; ++i) jacobians[0][i * size + i] = weight_[i];
    }
    return true;
  }

 private:
  std::vector<double> target_;
  std::vector<double> weight_;
};

// What calibration gives: each bone's scale of its standard length and each marker's offset on its segment.
struct Calibration {
  std::vector<double> scales;
  std::vector<Eigen::Vector3d> offsets;  // [markers]
};

// A sample's weight in a frame's problem: measured 1, filled (never measured) 0.5, missing 0.
constexpr double kFilledWeight = 0.5;

void read_frame(const MarkerCapture& capture, const std::vector<SolveMarker>& markers, int frame, double* observed,
                double* weights) {
  for (size_t m = 0; m < markers.size(); ++m) {
    const int index = markers[m].capture_index;
    const MarkerSample sample = capture.sample(frame, index);
    weights[m] = sample == MarkerSample::Measured ? 1.0 : sample == MarkerSample::Filled ? kFilledWeight : 0.0;
    for (int axis = 0; axis < 3; ++axis)
      observed[3 * m + axis] = weights[m] > 0 ? capture.position(frame, index)[axis] : 0.0;
  }
}

// A pose to start a frame from scratch: the pelvis placed by its markers (a rigid fit when three or more are
// present), every other joint at rest.
void initial_pose(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
                  const double* observed, const double* weights, double* pose) {
  std::fill(pose, pose + model.pose_size(), 0.0);
  std::vector<Eigen::Vector3d> from;
  std::vector<Eigen::Vector3d> to;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int present = 0;
  for (size_t m = 0; m < markers.size(); ++m) {
    if (weights[m] <= 0) continue;
    const Eigen::Vector3d seen(observed[3 * m], observed[3 * m + 1], observed[3 * m + 2]);
    centroid += seen;
    ++present;
    if (markers[m].joint == 0) {
      from.push_back(calibration.offsets[m]);
      to.push_back(seen);
    }
  }
  if (from.size() >= 3) {
    Eigen::Matrix3Xd source(3, from.size());
    Eigen::Matrix3Xd target(3, to.size());
    for (size_t i = 0; i < from.size(); ++i) {
      source.col(i) = from[i];
      target.col(i) = to[i];
    }
    const Eigen::Matrix4d fit = Eigen::umeyama(source, target, false);
    const Eigen::AngleAxisd rotation(Eigen::Matrix3d(fit.topLeftCorner<3, 3>()));
    Eigen::Vector3d::Map(pose) = fit.topRightCorner<3, 1>();
    Eigen::Vector3d::Map(pose + 3) = rotation.angle() * rotation.axis();
  } else if (present > 0) {
    Eigen::Vector3d::Map(pose) = centroid / present;
  }
}

ceres::Solver::Options frame_solver_options(int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-7;
  options.gradient_tolerance = 1e-10;
  options.parameter_tolerance = 1e-8;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  return options;
}

// Inverse kinematics of one frame after another: one Ceres problem, built once, whose observations, previous
// pose and smoothness weight change between frames.
class FrameSolver {
 public:
  FrameSolver(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
              const MarkerSolveOptions& options)
      : model_(model),
        markers_(markers),
        calibration_(calibration),
        options_(options),
        pose_(model.pose_size(), 0.0),
        previous_(pose_.size(), 0.0),
        observed_(3 * markers.size(), 0.0),
        weights_(markers.size(), 0.0) {
    ceres::Problem::Options problem_options;
    problem_options.enable_fast_removal = false;
    problem_ = std::make_unique<ceres::Problem>(problem_options);
    for (size_t m = 0; m < markers.size(); ++m) {
      const MarkerCost cost{&model,       markers[m].joint,          &observed_[3 * m],
                            &weights_[m], calibration.scales.data(), calibration.offsets[m].data(),
                            false};
      problem_->AddResidualBlock(marker_cost(cost), new ceres::CauchyLoss(options.robust_scale_m),
                                 marker_blocks(model, markers[m].joint, pose_.data(), nullptr, nullptr));
    }
    smoothness_.assign(1 + model.slot_joint.size(), 0.0);
    add_pose_regularity(*problem_, model, pose_.data(), previous_.data(), smoothness_.data(), options);
  }

  // Solves `frame`, from the last frame's pose (`warm`) or from scratch; false when it did not converge.
  bool solve(const MarkerCapture& capture, int frame, bool warm) {
    read_frame(capture, markers_, frame, observed_.data(), weights_.data());
    if (!warm) return solve_from_scratch();
    previous_ = pose_;
    set_smoothness();
    ceres::Solver::Summary summary;
    ceres::Solve(frame_solver_options(options_.max_iterations), problem_.get(), &summary);
    return summary.termination_type == ceres::CONVERGENCE;
  }

  // From the pelvis's rigid fit with the arms out (T-pose) and with them down, whichever ends lower: inverse
  // kinematics from the T-pose alone can settle with an arm twisted.
  // Solves `frame` starting at `seed` (a pose of the seeding pass), without smoothing.
  bool solve_from(const MarkerCapture& capture, int frame, const std::vector<double>& seed) {
    read_frame(capture, markers_, frame, observed_.data(), weights_.data());
    pose_ = seed;
    std::fill(smoothness_.begin(), smoothness_.end(), 0.0);
    ceres::Solver::Summary summary;
    ceres::Solve(frame_solver_options(8 * options_.max_iterations), problem_.get(), &summary);
    return summary.termination_type == ceres::CONVERGENCE;
  }

  bool solve_from_scratch() {
    std::fill(smoothness_.begin(), smoothness_.end(), 0.0);
    std::vector<double> best;
    double best_cost = 0.0;
    bool converged = false;
    for (const double arms_down : {0.0, 1.4}) {
      initial_pose(model_, markers_, calibration_, observed_.data(), weights_.data(), pose_.data());
      for (const auto& [joint, sign] :
           {std::pair{StandardJoint::LeftArm, -1.0}, std::pair{StandardJoint::RightArm, 1.0}}) {
        const int slot = model_.joint_slot[index_of(joint)];
        if (slot > 0) pose_[3 + 3 * slot + 2] = sign * arms_down;
      }
      ceres::Solver::Summary summary;
      ceres::Solve(frame_solver_options(8 * options_.max_iterations), problem_.get(), &summary);
      if (best.empty() || summary.final_cost < best_cost) {
        best = pose_;
        best_cost = summary.final_cost;
        converged = summary.termination_type == ceres::CONVERGENCE;
      }
    }
    pose_ = best;
    return converged;
  }

  // The smoothness weights of a warm start: a segment that has lost more than half its own markers in this frame
  // is held to its last rotation 25 times as firmly, so that what the markers no longer show (a shank's twist
  // while its tibia marker is hidden) stays as it was instead of drifting.
  void set_smoothness() {
    std::fill(smoothness_.begin(), smoothness_.end(), options_.smoothness);
    std::vector<int> present(model_.slot_joint.size(), 0);
    for (size_t m = 0; m < markers_.size(); ++m) present[model_.joint_slot[markers_[m].joint]] += weights_[m] > 0;
    for (size_t slot = 0; slot < present.size(); ++slot) {
      const int own = model_.own_markers[model_.slot_joint[slot]];
      if (own > 0 && 2 * present[slot] < own) smoothness_[1 + slot] = 25.0 * options_.smoothness;
    }
  }

  const std::vector<double>& pose() const { return pose_; }
  const std::vector<double>& observed() const { return observed_; }
  const std::vector<double>& weights() const { return weights_; }

  // `smoothness`: one weight for the root's position, then one per slot.
  static void add_pose_regularity(ceres::Problem& problem, const SolveModel& model, double* pose,
                                  const double* previous, const double* smoothness, const MarkerSolveOptions& options) {
    problem.AddResidualBlock(new BlockRegularity(previous, &smoothness[0], 0.0, nullptr, 0.0), nullptr, pose);
    for (size_t slot = 0; slot < model.slot_joint.size(); ++slot) {
      const int joint = model.slot_joint[slot];
      // Only where the segment's own markers leave its rotation free: a prior on an observed segment would pull
      // calibration toward turning its markers' offsets instead.
      const double prior = (slot == 0 || model.own_markers[joint] >= 3) ? 0.0 : kRestPrior;
      problem.AddResidualBlock(new BlockRegularity(previous + 3 + 3 * slot, &smoothness[1 + slot], prior,
                                                   limit_of(joint), options.joint_limit_weight),
                               nullptr, pose + 3 + 3 * slot);
    }
  }

 private:
  static constexpr double kRestPrior = 0.002;  // metres per radian: pins null spaces, moves nothing observed

  const SolveModel& model_;
  const std::vector<SolveMarker>& markers_;
  const Calibration& calibration_;
  const MarkerSolveOptions& options_;
  std::vector<double> pose_;
  std::vector<double> previous_;
  std::vector<double> observed_;
  std::vector<double> weights_;
  std::vector<double> smoothness_;
  std::unique_ptr<ceres::Problem> problem_;
};

// The seeding pass's stride: about 15 frames a second.
int calibration_stride(const MarkerCapture& capture) {
  return std::max(1, static_cast<int>(std::lround(capture.frame_rate / 15.0)));
}

// A second-order Butterworth low-pass at `cutoff_hz`, run forward then backward over one run of samples (the
// bilinear transform with prewarping; the run's first value held before it, its last after it, against edge
// transients).
void filter_run(std::vector<double>& values, double cutoff_hz, double frame_rate) {
  const double k = std::tan(M_PI * cutoff_hz / frame_rate);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm;
  const double b1 = 2.0 * b0;
  const double a1 = 2.0 * (k * k - 1.0) * norm;
  const double a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  for (int pass = 0; pass < 2; ++pass) {
    double x1 = values.front();
    double x2 = x1;
    double y1 = x1;
    double y2 = x1;
    for (double& value : values) {
      const double y = b0 * value + b1 * x1 + b0 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = value;
      y2 = y1;
      y1 = y;
      value = y;
    }
    std::reverse(values.begin(), values.end());
  }
}

// A marker moving faster than 15 m/s between two frames: a swap of labels, not motion (a dancer's hand reaches
// about 10 m/s). The filter does not smooth across it, which would smear the wrong label into its neighbours.
bool jumps(const MarkerCapture& capture, int frame, int marker, double max_step_m) {
  const Eigen::Map<const Eigen::Vector3f> now(capture.position(frame, marker));
  const Eigen::Map<const Eigen::Vector3f> before(capture.position(frame - 1, marker));
  return (now - before).norm() > max_step_m;
}

// The capture's markers filtered as MarkerSolveOptions::filter_hz says, each run of present samples without a jump
// on its own.
MarkerCapture filtered_markers(const MarkerCapture& capture, double cutoff_hz) {
  MarkerCapture filtered = capture;
  if (cutoff_hz <= 0 || cutoff_hz >= 0.45 * capture.frame_rate) return filtered;
  const double max_step_m = 15.0 / capture.frame_rate;
  std::vector<double> run;
  for (int marker = 0; marker < capture.marker_count(); ++marker) {
    for (int begin = 0; begin < capture.frame_count;) {
      if (!capture.has_position(begin, marker)) {
        ++begin;
        continue;
      }
      int end = begin + 1;
      while (end < capture.frame_count && capture.has_position(end, marker) &&
             !jumps(capture, end, marker, max_step_m)) {
        ++end;
      }
      for (int axis = 0; axis < 3; ++axis) {
        run.clear();
        for (int frame = begin; frame < end; ++frame) run.push_back(capture.position(frame, marker)[axis]);
        filter_run(run, cutoff_hz, capture.frame_rate);
        for (int frame = begin; frame < end; ++frame) {
          filtered.position(frame, marker)[axis] = static_cast<float>(run[frame - begin]);
        }
      }
      begin = end;
    }
  }
  return filtered;
}

// `count` frames spread over the first two minutes of the take (the body does not change; the seeding pass need
// not run through an hour for them): in each of `count` equal windows, the frame with the most markers present,
// among the frames of the seeding stride.
std::vector<int> pick_calibration_frames(const MarkerCapture& capture, const std::vector<SolveMarker>& markers,
                                         int count) {
  std::vector<int> frames;
  const int stride = calibration_stride(capture);
  const int span = std::min(capture.frame_count, static_cast<int>(120.0 * capture.frame_rate));
  count = std::clamp(count, 1, (span + stride - 1) / stride);
  for (int window = 0; window < count; ++window) {
    const int begin = static_cast<int>(static_cast<int64_t>(window) * span / count);
    const int end = static_cast<int>(static_cast<int64_t>(window + 1) * span / count);
    int best = -1;
    int best_present = -1;
    for (int frame = (begin + stride - 1) / stride * stride; frame < end; frame += stride) {
      int present = 0;
      for (const SolveMarker& marker : markers)
        present += capture.sample(frame, marker.capture_index) == MarkerSample::Measured;
      if (present > best_present) {
        best = frame;
        best_present = present;
      }
    }
    if (best >= 0) frames.push_back(best);
  }
  return frames;
}

void choose_sparse_solver(ceres::Solver::Options& options) {
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    options.linear_solver_type = ceres::DENSE_QR;
  }
}

// One least-squares problem over the chosen frames' poses, every bone's scale and every marker's offset: the
// poses start from inverse kinematics with the standard skeleton and the set's offsets; the scales are pulled
// weakly toward 1 and the offsets toward the set's, so what the frames do not show stays as the set says.
constexpr double kOffsetPrior = 1.0;  // per metre an offset moves from the set's

// Poses of chosen frames from one pass over the take at the seeding stride, each frame from the one before (the
// first from scratch), with the set's skeleton: where calibration starts.
// Inverse kinematics from scratch can settle in a wrong pose (a leg twisted) that the frames after it keep.
struct Seeds {
  std::vector<int> frames;  // ascending, multiples of the stride
  std::vector<std::vector<double>> poses;
  std::vector<std::vector<double>> observed;
  std::vector<std::vector<double>> weights;
};

Seeds seed_pass(const SolveModel& model, const std::vector<SolveMarker>& markers, const MarkerCapture& capture,
                const MarkerSolveOptions& options, std::vector<int> wanted) {
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  Calibration set_calibration{std::vector<double>(model.scale_count, 1.0), {}};
  for (const SolveMarker& marker : markers) set_calibration.offsets.push_back(marker.offset);
  MarkerSolveOptions pass_options = options;
  pass_options.max_iterations = 2 * options.max_iterations;
  FrameSolver solver(model, markers, set_calibration, pass_options);
  const int stride = calibration_stride(capture);
  Seeds seeds;
  size_t next = 0;
  for (int frame = 0; frame < capture.frame_count && next < wanted.size(); frame += stride) {
    (void)solver.solve(capture, frame, frame > 0);
    if (frame != wanted[next]) continue;
    seeds.frames.push_back(frame);
    seeds.poses.push_back(solver.pose());
    seeds.observed.push_back(solver.observed());
    seeds.weights.push_back(solver.weights());
    ++next;
  }
  return seeds;
}

Calibration calibrate(const SolveModel& model, const std::vector<SolveMarker>& markers, const Seeds& seeds,
                      const std::vector<int>& frames, const MarkerSolveOptions& options) {
  Calibration calibration{std::vector<double>(model.scale_count, 1.0), {}};
  for (const SolveMarker& marker : markers) calibration.offsets.push_back(marker.offset);
  std::vector<std::vector<double>> poses;
  std::vector<const std::vector<double>*> observed;
  std::vector<std::vector<double>> weights;
  for (const int frame : frames) {
    const size_t at = std::lower_bound(seeds.frames.begin(), seeds.frames.end(), frame) - seeds.frames.begin();
    poses.push_back(seeds.poses[at]);
    observed.push_back(&seeds.observed[at]);
    weights.push_back(seeds.weights[at]);
  }
  std::vector<double> scales = calibration.scales;
  std::vector<double> offsets;
  for (const Eigen::Vector3d& offset : calibration.offsets)
    offsets.insert(offsets.end(), offset.data(), offset.data() + 3);
  const std::vector<double> no_smoothing(1 + model.slot_joint.size(), 0.0);
  ceres::Problem problem;
  for (size_t i = 0; i < frames.size(); ++i) {
    for (size_t m = 0; m < markers.size(); ++m) {
      if (weights[i][m] <= 0) continue;
      const MarkerCost cost{&model, markers[m].joint, &(*observed[i])[3 * m], &weights[i][m], nullptr, nullptr, true};
      problem.AddResidualBlock(marker_cost(cost), new ceres::CauchyLoss(options.robust_scale_m),
                               marker_blocks(model, markers[m].joint, poses[i].data(), scales.data(), &offsets[3 * m]));
    }
    FrameSolver::add_pose_regularity(problem, model, poses[i].data(), poses[i].data(), no_smoothing.data(), options);
  }
  std::vector<double> scale_weights(model.scale_count, 0.0);
  for (int joint = 0; joint < kJoints; ++joint) {
    if (model.scale_index[joint] >= 0)
      scale_weights[model.scale_index[joint]] = 0.3 * model.rest_offset[joint].norm() + 1e-3;
  }
  problem.AddResidualBlock(new BlockPrior(std::vector<double>(model.scale_count, 1.0), scale_weights), nullptr,
                           scales.data());
  for (int i = 0; i < model.scale_count; ++i) {
    problem.SetParameterLowerBound(scales.data(), i, 0.5);
    problem.SetParameterUpperBound(scales.data(), i, 2.0);
  }
  for (size_t m = 0; m < markers.size(); ++m) {
    problem.AddResidualBlock(new BlockPrior({markers[m].offset.x(), markers[m].offset.y(), markers[m].offset.z()},
                                            {kOffsetPrior, kOffsetPrior, kOffsetPrior}),
                             nullptr, &offsets[3 * m]);
  }
  ceres::Solver::Options solver_options = frame_solver_options(500);
  choose_sparse_solver(solver_options);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  calibration.scales = scales;
  for (size_t m = 0; m < markers.size(); ++m)
    calibration.offsets[m] = Eigen::Map<const Eigen::Vector3d>(&offsets[3 * m]);
  return calibration;
}

// Per-marker residual sums of one thread's frames.
struct ResidualTally {
  std::vector<double> sum_squares;
  std::vector<double> max;
  std::vector<int> count;
};

// A solved pose into the motion: the root's position and each slot's rotation.
void write_pose(const SolveModel& model, const std::vector<double>& pose, int frame, Motion& motion) {
  motion.root_position(frame) = Eigen::Vector3d(pose[0], pose[1], pose[2]).cast<float>();
  for (size_t slot = 0; slot < model.slot_joint.size(); ++slot) {
    const Eigen::Vector3d vector(pose[3 + 3 * slot], pose[4 + 3 * slot], pose[5 + 3 * slot]);
    const double angle = vector.norm();
    const Eigen::Quaterniond rotation =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, vector / angle)) : Eigen::Quaterniond::Identity();
    motion.local_rotation(frame, model.slot_joint[slot]) = rotation.cast<float>();
  }
}

// The pose a frame of the motion holds, as the solver's parameters.
std::vector<double> pose_of(const SolveModel& model, const Motion& motion, int frame) {
  std::vector<double> pose(model.pose_size(), 0.0);
  Eigen::Vector3d::Map(pose.data()) = motion.root_position(frame).cast<double>();
  for (size_t slot = 0; slot < model.slot_joint.size(); ++slot) {
    const Eigen::AngleAxisd rotation(motion.local_rotation(frame, model.slot_joint[slot]).cast<double>());
    Eigen::Vector3d::Map(pose.data() + 3 + 3 * slot) = rotation.angle() * rotation.axis();
  }
  return pose;
}

// Every frame's residuals, from the motion as solved, into the tally and each frame's worst marker.
void tally_residuals(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
                     const MarkerCapture& capture, const Motion& motion, ResidualTally& tally,
                     MarkerSolveReport& report) {
  tally.sum_squares.assign(markers.size(), 0.0);
  tally.max.assign(markers.size(), 0.0);
  tally.count.assign(markers.size(), 0);
  std::vector<double> observed(3 * markers.size());
  std::vector<double> weights(markers.size());
  for (int frame = 0; frame < capture.frame_count; ++frame) {
    read_frame(capture, markers, frame, observed.data(), weights.data());
    std::vector<double> pose = pose_of(model, motion, frame);
    report.worst_marker[frame] = -1;
    report.worst_mm[frame] = 0.0f;
    for (size_t m = 0; m < markers.size(); ++m) {
      if (weights[m] <= 0) continue;
      const std::vector<double*> blocks = marker_blocks(model, markers[m].joint, pose.data(), nullptr, nullptr);
      double solved[3];
      marker_position<double, double>(model, markers[m].joint, blocks.data(), calibration.scales.data(),
                                      calibration.offsets[m].data(), solved);
      const double error =
          (Eigen::Map<const Eigen::Vector3d>(solved) - Eigen::Map<const Eigen::Vector3d>(&observed[3 * m])).norm();
      tally.sum_squares[m] += error * error;
      tally.max[m] = std::max(tally.max[m], error);
      ++tally.count[m];
      if (error * 1000.0 > report.worst_mm[frame]) {
        report.worst_mm[frame] = static_cast<float>(error * 1000.0);
        report.worst_marker[frame] = static_cast<int>(m);
      }
    }
  }
}

}  // namespace
}  // namespace mw

namespace mw {
namespace {

// The set's markers the capture has, or why they cannot carry the skeleton: three on the pelvis, and one at least
// on the lower half of each limb.
Result<std::vector<SolveMarker>> solve_markers_of(const MarkerSetMatch& match) {
  std::vector<SolveMarker> markers;
  for (size_t i = 0; i < match.set->markers.size(); ++i) {
    if (match.capture_marker[i] < 0) continue;
    const MarkerDefinition& definition = match.set->markers[i];
    markers.push_back({match.capture_marker[i], definition.segment, definition.offset.cast<double>(), definition.name});
  }
  const Skeleton& skeleton = standard_skeleton();
  auto count_below = [&](StandardJoint limb) {
    int count = 0;
    for (const SolveMarker& marker : markers) {
      for (int joint = marker.joint; joint >= 0; joint = skeleton.joints[joint].parent)
        count += joint == index_of(limb);
    }
    return count;
  };
  std::vector<std::string> lacking;
  if (std::count_if(markers.begin(), markers.end(), [](const SolveMarker& m) { return m.joint == 0; }) < 3) {
    lacking.emplace_back("three pelvis (Hips) markers");
  }
  for (const StandardJoint limb :
       {StandardJoint::LeftLeg, StandardJoint::RightLeg, StandardJoint::LeftForeArm, StandardJoint::RightForeArm}) {
    if (count_below(limb) == 0)
      lacking.push_back("a marker on or below " + std::string(standard_joint_names()[index_of(limb)]));
  }
  if (!lacking.empty()) {
    std::string message = "marker set '" + match.set->name + "': the capture has " + std::to_string(markers.size()) +
                          " of its " + std::to_string(match.set->markers.size()) + " markers and lacks ";
    for (size_t i = 0; i < lacking.size(); ++i) message += (i > 0 ? ", " : "") + lacking[i];
    return Error{message + ", which the solver needs", ErrorKind::Invalid};
  }
  return markers;
}

Skeleton calibrated_skeleton(const SolveModel& model, const Calibration& calibration) {
  Skeleton skeleton = standard_skeleton();
  for (int joint = 0; joint < kJoints; ++joint) {
    if (model.scale_index[joint] < 0) continue;
    skeleton.joints[joint].offset *= static_cast<float>(calibration.scales[model.scale_index[joint]]);
  }
  return skeleton;
}

// Solves frames [begin, end) in order, each from the one before, the first from scratch.
void solve_span(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
                const MarkerCapture& capture, const MarkerSolveOptions& options, int begin, int end, Motion& motion,
                std::vector<int>& unconverged, std::atomic<int>& done) {
  FrameSolver solver(model, markers, calibration, options);
  for (int frame = begin; frame < end; ++frame) {
    if (!solver.solve(capture, frame, frame > begin)) unconverged.push_back(frame);
    write_pose(model, solver.pose(), frame, motion);
    done.fetch_add(1, std::memory_order_relaxed);
  }
}

// Joins span `begin` to the one before it: from the last frame before it, the frames are solved again, each from
// the one before, until three in a row agree with what the span solved from scratch (every rotation within 0.01
// rad, the root within 2 mm); until then the frames solved from the span before replace them. A span started
// from scratch can settle in a wrong pose (a leg twisted) that its next frames would keep. Returns the frames
// replaced.
int stitch(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
           const MarkerCapture& capture, const MarkerSolveOptions& options, int begin, int end, Motion& motion,
           std::vector<int>& unconverged) {
  FrameSolver solver(model, markers, calibration, options);
  (void)solver.solve_from(capture, begin - 1, pose_of(model, motion, begin - 1));
  int agreeing = 0;
  int replaced = 0;
  for (int frame = begin; frame < end && agreeing < 3; ++frame) {
    const bool converged = solver.solve(capture, frame, true);
    const std::vector<double> span = pose_of(model, motion, frame);
    double rotation = 0.0;
    for (size_t i = 3; i < span.size(); ++i) rotation = std::max(rotation, std::abs(span[i] - solver.pose()[i]));
    const double root = (Eigen::Vector3d::Map(span.data()) - Eigen::Vector3d::Map(solver.pose().data())).norm();
    agreeing = (rotation < 0.01 && root < 0.002) ? agreeing + 1 : 0;
    write_pose(model, solver.pose(), frame, motion);
    ++replaced;
    std::erase(unconverged, frame);
    if (!converged) unconverged.push_back(frame);
  }
  return replaced;
}

void summarise(const SolveModel& model, const std::vector<SolveMarker>& markers, const Calibration& calibration,
               const ResidualTally& tally, MarkerSolveReport& report) {
  double total_squares = 0.0;
  int total = 0;
  for (size_t m = 0; m < markers.size(); ++m) {
    MarkerResidualStats stats;
    stats.marker = markers[m].name;
    const double squares = tally.sum_squares[m];
    stats.frames = tally.count[m];
    stats.max_mm = tally.max[m] * 1000.0;
    stats.rms_mm = stats.frames > 0 ? std::sqrt(squares / stats.frames) * 1000.0 : 0.0;
    total_squares += squares;
    total += stats.frames;
    report.markers.push_back(stats);
  }
  std::sort(report.unconverged_frames.begin(), report.unconverged_frames.end());
  report.unconverged_frames.erase(std::unique(report.unconverged_frames.begin(), report.unconverged_frames.end()),
                                  report.unconverged_frames.end());
  report.rms_mm = total > 0 ? std::sqrt(total_squares / total) * 1000.0 : 0.0;
  for (int joint = 0; joint < kJoints; ++joint) {
    if (model.scale_index[joint] < 0) continue;
    report.bone_lengths.push_back({std::string(standard_joint_names()[joint]),
                                   calibration.scales[model.scale_index[joint]] * model.rest_offset[joint].norm()});
  }
}

}  // namespace

Result<SolvedMotion> solve_markers(const MarkerCapture& measured, const MarkerSetMatch& match,
                                   const MarkerSolveOptions& options, const SolveProgress& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (match.set == nullptr || measured.frame_count <= 0)
    return Error{"no marker set or no frames to solve", ErrorKind::Invalid};
  MW_ASSIGN_OR_RETURN(const std::vector<SolveMarker> markers, solve_markers_of(match));
  const MarkerCapture capture = filtered_markers(measured, options.filter_hz);
  const SolveModel model = make_model(markers);
  SolvedMotion solved;
  MarkerSolveReport& report = solved.report;
  report.marker_set = match.set->name;
  report.calibration_frames = pick_calibration_frames(capture, markers, options.calibration_frames);
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  report.threads =
      std::clamp(options.threads > 0 ? options.threads : hardware, 1, std::max(1, capture.frame_count / 60));
  const Seeds seeds = seed_pass(model, markers, capture, options, report.calibration_frames);
  const Calibration calibration = calibrate(model, markers, seeds, report.calibration_frames, options);
  solved.skeleton = calibrated_skeleton(model, calibration);
  solved.motion.frame_rate = capture.frame_rate;
  solved.motion.allocate(capture.frame_count, kJoints);
  std::vector<int> span_begins;  // each thread's first frame
  for (int t = 0; t <= report.threads; ++t) {
    span_begins.push_back(static_cast<int>(static_cast<int64_t>(t) * capture.frame_count / report.threads));
  }
  std::vector<std::vector<int>> unconverged(report.threads);
  std::atomic<int> done{0};
  std::vector<std::thread> workers;
  for (int t = 0; t < report.threads; ++t) {
    workers.emplace_back([&, t] {
      solve_span(model, markers, calibration, capture, options, span_begins[t], span_begins[t + 1], solved.motion,
                 unconverged[t], done);
    });
  }
  while (progress && done.load() < capture.frame_count) {
    progress(done.load(), capture.frame_count);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& worker : workers) worker.join();
  for (int t = 1; t < report.threads; ++t) {
    report.stitched_frames += stitch(model, markers, calibration, capture, options, span_begins[t], span_begins[t + 1],
                                     solved.motion, unconverged[t]);
  }
  if (progress) progress(capture.frame_count, capture.frame_count);
  for (const std::vector<int>& frames : unconverged) {
    report.unconverged_frames.insert(report.unconverged_frames.end(), frames.begin(), frames.end());
  }
  report.worst_marker.assign(capture.frame_count, -1);
  report.worst_mm.assign(capture.frame_count, 0.0f);
  ResidualTally tally;
  tally_residuals(model, markers, calibration, capture, solved.motion, tally, report);
  summarise(model, markers, calibration, tally, report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solved;
}

MarkerCapture place_markers(const Skeleton& skeleton, const Motion& motion, const MarkerSet& set) {
  MarkerCapture capture;
  const int markers = static_cast<int>(set.markers.size());
  for (const MarkerDefinition& marker : set.markers) {
    capture.marker_names.push_back(marker.name);
    capture.descriptions.emplace_back();
  }
  capture.frame_rate = motion.frame_rate;
  capture.frame_count = motion.frame_count;
  capture.source_up_axis = "Y";
  capture.positions.assign(static_cast<size_t>(motion.frame_count) * markers * 3, 0.0f);
  capture.samples.assign(static_cast<size_t>(motion.frame_count) * markers, MarkerSample::Measured);
  std::vector<float> positions;
  std::vector<float> rotations;
  compute_global_pose(skeleton, motion, positions, &rotations);
  const int joints = skeleton.joint_count();
  for (int frame = 0; frame < motion.frame_count; ++frame) {
    for (int m = 0; m < markers; ++m) {
      const size_t slot = static_cast<size_t>(frame) * joints + set.markers[m].segment;
      const Eigen::Map<const Eigen::Vector3f> origin(&positions[3 * slot]);
      const Eigen::Map<const Eigen::Quaternionf> rotation(&rotations[4 * slot]);
      Eigen::Map<Eigen::Vector3f>(capture.position(frame, m)) = origin + rotation * set.markers[m].offset;
    }
  }
  return capture;
}

}  // namespace mw
