// The PPCA detector, after Barbic et al. 2004, section 3.2. From the last cut, a Gaussian model of the first K
// frames (mean and the probabilistic-PCA covariance C = W W^T + sigma^2 I) is tested on the T frames that follow
// it: H(K) is their mean squared Mahalanobis distance. K grows by delta; while the frames ahead are more of the
// same behaviour H stays low, it rises as a new behaviour enters the window and falls again once the model has
// absorbed it, so a cut goes at a peak of H that rises at least R above its valley. Then it starts again from
// the cut.
//
// Linear time: the model's and the window's first and second moments are running sums, updated by delta frames
// per test (O(delta D^2)); a test then costs one D x D eigen-decomposition and O(D^2) for H with
// C^-1, independent of K.

// GCC 12 at -O2 reports Eigen 3.4's tridiagonalisation as reading an uninitialised temporary (a false positive
// inside Eigen's headers, at the lines the pragma covers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Eigenvalues>
#pragma GCC diagnostic pop
#include <algorithm>
#include <cmath>
#include <limits>

#include "segment/impl/detectors.h"

namespace mw::impl {
namespace {

struct Moments {
  Eigen::VectorXd sum;
  Eigen::MatrixXd sum_outer;  // lower triangle only, filled column by column (Eigen stores columns)
  int count = 0;

  explicit Moments(int dims) : sum(Eigen::VectorXd::Zero(dims)), sum_outer(Eigen::MatrixXd::Zero(dims, dims)) {}
  void add(const float* x, double sign) {
    const int d = static_cast<int>(sum.size());
    for (int j = 0; j < d; ++j) {
      const double xj = sign * x[j];
      sum[j] += xj;
      double* column = &sum_outer(0, j);
      for (int i = j; i < d; ++i) column[i] += xj * x[i];
    }
    count += sign > 0 ? 1 : -1;
  }
  void add_frames(const BodySignals& s, int begin, int end, double sign) {
    for (int f = begin; f < end; ++f) add(s.features(f), sign);
  }
};

struct Test {
  int k;     // frames in the model
  double h;  // H(K) / D
};

// H(K) averages the T frames ahead, so it climbs for T frames as the new behaviour fills the window, and on these
// features the peak often lies at the end of a long plateau, late. The cut goes at the first test at which H has
// covered `rise_fraction` of its rise from the valley (1: at the peak, as in the paper).
int cut_frame(const std::vector<Test>& tests, size_t valley, size_t peak, double rise_fraction) {
  const double level = tests[valley].h + rise_fraction * (tests[peak].h - tests[valley].h);
  size_t at = valley;
  while (at < peak && tests[at].h < level) ++at;
  return tests[at].k;
}

// Where in [first, last] the behaviour changes: the frame at which the mean of the `half` frames before it (not
// before `start`) and the mean of the `half` frames from it differ most, in the model's metric (its eigenvectors
// covariance's inverse). The least-squares change point of a shift in mean (Truong, Oudre and Vayatis 2020,
// "Selective review of offline change point detection methods", section 5.3, window-based detection), once the
// PPCA test has said that a change happened.
int localise_change(const BodySignals& s, int start, int first, int last, int half, const Eigen::MatrixXd& precision) {
  const int n = s.frame_count;
  const int d = s.feature_count;
  Eigen::VectorXd left = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd right = Eigen::VectorXd::Zero(d);
  auto add = [&](Eigen::VectorXd& sum, int f, double sign) {
    const float* x = s.features(f);
    for (int j = 0; j < d; ++j) sum[j] += sign * x[j];
  };
  int left_begin = std::max(start, first - half);
  int right_end = std::min(n, first + half);
  for (int f = left_begin; f < first; ++f) add(left, f, 1.0);
  for (int f = first; f < right_end; ++f) add(right, f, 1.0);
  int best = first;
  double best_distance = -1.0;
  for (int c = first; c <= last; ++c) {
    const int left_count = c - left_begin;
    const int right_count = right_end - c;
    if (left_count > 0 && right_count > 0) {
      const Eigen::VectorXd difference = left / left_count - right / right_count;
      const double distance = difference.dot(precision * difference);
      if (distance > best_distance) {
        best_distance = distance;
        best = c;
      }
    }
    if (c >= n - 1) break;
    add(left, c, 1.0);
    add(right, c, -1.0);
    if (c - half >= left_begin) add(left, left_begin++, -1.0);
    if (right_end < n) add(right, right_end++, 1.0);
  }
  return best;
}

}  // namespace

std::vector<float> ppca_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                  std::vector<float>& curve) {
  const PpcaOptions& p = options.ppca;
  const int n = signals.frame_count;
  const int d = signals.feature_count;
  std::vector<float> costs =
      forced_cut_costs(smooth_gaussian_box(signals.energy, options.energy.smoothing_s * signals.frame_rate));
  curve.assign(n, 0.0f);
  const int window = frames_from_seconds(p.window_s, signals.frame_rate, 2);
  const int step = frames_from_seconds(p.step_s, signals.frame_rate, 1);
  const int min_frames = unit_length_frames(options, signals.frame_rate).min_frames;
  const double floor_variance = p.noise_floor * p.noise_floor;

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(d);
  Eigen::MatrixXd covariance(d, d);
  Eigen::MatrixXd scatter(d, d);
  Eigen::VectorXd inverse_variances(d);
  Eigen::MatrixXd precision(d, d);  // C^-1
  std::vector<Test> tests;          // since the cut
  int start = 0;
  while (start + 2 * window <= n) {
    // Step 1: the first model is the T frames after the cut; the following window the T after those.
    Moments model(d);
    Moments ahead(d);
    model.add_frames(signals, start, start + window, 1.0);
    ahead.add_frames(signals, start + window, start + 2 * window, 1.0);
    int kept = -1;  // r, fixed from the first model so that H stays comparable as K grows
    tests.clear();
    size_t valley = 0;  // index in tests of the lowest H since the cut (or since the last bump)
    size_t peak = 0;    // index of the highest H after the valley
    int cut = -1;
    double cut_rise = 0.0;
    for (int k = window; start + k + window <= n; k += step) {
      const Eigen::VectorXd mean = model.sum / model.count;
      covariance = model.sum_outer.selfadjointView<Eigen::Lower>();
      covariance = covariance / model.count - mean * mean.transpose();
      solver.compute(covariance);
      const Eigen::VectorXd& eigenvalues = solver.eigenvalues();  // ascending
      if (kept < 0) {
        // Step 2: r is the smallest number of components that keep tau of the variance.
        const double total = std::max(eigenvalues.sum(), 0.0);
        double kept_variance = 0.0;
        kept = 0;
        while (kept < d && kept_variance < p.variance_kept * total) kept_variance += eigenvalues[d - 1 - kept++];
        kept = std::clamp(kept, 1, d);
      }
      // sigma^2: the mean discarded variance (the PPCA maximum-likelihood noise), never below the noise floor.
      double discarded = 0.0;
      for (int i = 0; i < d - kept; ++i) discarded += std::max(eigenvalues[i], 0.0);
      const double sigma2 = std::max(kept < d ? discarded / (d - kept) : 0.0, floor_variance);
      // C = W W^T + sigma^2 I has the kept eigenvalues along their axes and sigma^2 across them.
      for (int i = 0; i < d; ++i)
        inverse_variances[i] = 1.0 / (i >= d - kept ? std::max(eigenvalues[i], sigma2) : sigma2);
      precision = solver.eigenvectors() * inverse_variances.asDiagonal() * solver.eigenvectors().transpose();
      // Step 3: H(K), the mean over the window of (x - mean)^T C^-1 (x - mean) = trace(C^-1 S), S the window's
      // scatter about the model's mean.
      const Eigen::VectorXd ahead_mean = ahead.sum / ahead.count;
      scatter = ahead.sum_outer.selfadjointView<Eigen::Lower>();
      scatter /= ahead.count;
      scatter -= ahead_mean * mean.transpose() + mean * ahead_mean.transpose() - mean * mean.transpose();
      const double h = precision.cwiseProduct(scatter).sum() / d;
      curve[start + k] = static_cast<float>(h);
      tests.push_back({k, h});
      const size_t now = tests.size() - 1;
      if (h < tests[valley].h) valley = peak = now;
      if (h > tests[peak].h) peak = now;
      // Step 4: a peak of H at least R above the valley before it. Barbic et al. take the first test at which H
      // falls; we wait until it has stayed below the peak for T frames (the model has then taken in the new
      // frames), so that a bump on the way up does not pass for the peak.
      const double rise = tests[peak].h - tests[valley].h;
      const bool confirmed = k - tests[peak].k >= window;
      if (confirmed && rise < p.threshold) valley = peak = now;  // a bump, not a new behaviour: start afresh
      if (confirmed && rise >= p.threshold) {
        if (tests[peak].k < min_frames) {
          valley = peak = now;  // a change too soon after the last cut: the minimum length wins; look further
        } else {
          cut = start + std::max(cut_frame(tests, valley, peak, p.rise_fraction), min_frames);
          if (p.localise_s > 0) {
            const int first = start + std::max(tests[valley].k, min_frames);
            const int last = std::min(n - 1, start + tests[peak].k + window / 2);
            cut = localise_change(signals, start, first, std::max(first, last),
                                  frames_from_seconds(p.localise_s, signals.frame_rate, 1), precision);
          }
          cut_rise = rise;
          break;
        }
      }
      // The model takes the next delta frames; the window slides on by as many.
      model.add_frames(signals, start + k, std::min(start + k + step, n), 1.0);
      ahead.add_frames(signals, start + k, std::min(start + k + step, start + k + window), -1.0);
      ahead.add_frames(signals, start + k + window, std::min(start + k + window + step, n), 1.0);
    }
    if (cut < 0) break;
    // The stronger the peak, the more the cut is worth keeping when the lengths force a choice.
    costs[cut] = -static_cast<float>(cut_rise / p.threshold);
    start = cut;
  }
  return costs;
}

}  // namespace mw::impl
