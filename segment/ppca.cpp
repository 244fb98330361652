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
// clang has no such warning (and -Werror refuses an unknown one), so the pragma is GCC's only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Eigenvalues>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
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

struct Cut {
  int frame = -1;     // none when negative
  double rise = 0.0;  // of H from its valley to the peak that made the cut
};

// The search for the cuts: the settings in frames, the work matrices (reused from one test to the next), the tests
// since the last cut and the curve of H it fills in.
class CutSearch {
 public:
  CutSearch(const BodySignals& signals, const SegmentOptions& options, std::vector<float>& curve)
      : signals_(signals),
        p_(options.ppca),
        n_(signals.frame_count),
        d_(signals.feature_count),
        curve_(curve),
        window_(frames_from_seconds(p_.window_s, signals.frame_rate, 2)),
        step_(frames_from_seconds(p_.step_s, signals.frame_rate, 1)),
        min_frames_(unit_length_frames(options, signals.frame_rate).min_frames),
        floor_variance_(p_.noise_floor * p_.noise_floor),
        solver_(d_),
        covariance_(d_, d_),
        scatter_(d_, d_),
        inverse_variances_(d_),
        precision_(d_, d_) {}

  int window() const { return window_; }

  // The first cut after `start`, the model growing from there by delta frames per test.
  Cut next_cut(int start) {
    // Step 1: the first model is the T frames after the cut; the following window the T after those.
    Moments model(d_);
    Moments ahead(d_);
    model.add_frames(signals_, start, start + window_, 1.0);
    ahead.add_frames(signals_, start + window_, start + 2 * window_, 1.0);
    int kept = -1;  // r, fixed from the first model so that H stays comparable as K grows
    tests_.clear();
    size_t valley = 0;  // index in tests_ of the lowest H since the cut (or since the last bump)
    size_t peak = 0;    // index of the highest H after the valley
    for (int k = window_; start + k + window_ <= n_; k += step_) {
      const Eigen::VectorXd mean = model.sum / model.count;
      fit_model(model, mean, kept);
      const double h = window_h(ahead, mean);
      curve_[start + k] = static_cast<float>(h);
      tests_.push_back({k, h});
      const size_t now = tests_.size() - 1;
      if (h < tests_[valley].h) valley = peak = now;
      if (h > tests_[peak].h) peak = now;
      // Step 4: a peak of H at least R above the valley before it. Barbic et al. take the first test at which H
      // falls; we wait until it has stayed below the peak for T frames (the model has then taken in the new
      // frames), so that a bump on the way up does not pass for the peak.
      const double rise = tests_[peak].h - tests_[valley].h;
      const bool confirmed = k - tests_[peak].k >= window_;
      if (confirmed && rise < p_.threshold) valley = peak = now;  // a bump, not a new behaviour: start afresh
      if (confirmed && rise >= p_.threshold) {
        if (tests_[peak].k < min_frames_) {
          valley = peak = now;  // a change too soon after the last cut: the minimum length wins; look further
        } else {
          return {place_cut(start, valley, peak), rise};
        }
      }
      // The model takes the next delta frames; the window slides on by as many.
      model.add_frames(signals_, start + k, std::min(start + k + step_, n_), 1.0);
      ahead.add_frames(signals_, start + k, std::min(start + k + step_, start + k + window_), -1.0);
      ahead.add_frames(signals_, start + k + window_, std::min(start + k + window_ + step_, n_), 1.0);
    }
    return {};
  }

 private:
  // Step 2: r is the smallest number of components that keep tau of the variance.
  int components_kept(const Eigen::VectorXd& eigenvalues) const {
    const double total = std::max(eigenvalues.sum(), 0.0);
    double kept_variance = 0.0;
    int kept = 0;
    while (kept < d_ && kept_variance < p_.variance_kept * total) kept_variance += eigenvalues[d_ - 1 - kept++];
    return std::clamp(kept, 1, d_);
  }

  // The model's covariance C = W W^T + sigma^2 I, decomposed, and its inverse into precision_; r is chosen on the
  // first call (kept < 0) and kept after.
  void fit_model(const Moments& model, const Eigen::VectorXd& mean, int& kept) {
    covariance_ = model.sum_outer.selfadjointView<Eigen::Lower>();
    covariance_ = covariance_ / model.count - mean * mean.transpose();
    solver_.compute(covariance_);
    const Eigen::VectorXd& eigenvalues = solver_.eigenvalues();  // ascending
    if (kept < 0) kept = components_kept(eigenvalues);
    // sigma^2: the mean discarded variance (the PPCA maximum-likelihood noise), never below the noise floor.
    double discarded = 0.0;
    for (int i = 0; i < d_ - kept; ++i) discarded += std::max(eigenvalues[i], 0.0);
    const double sigma2 = std::max(kept < d_ ? discarded / (d_ - kept) : 0.0, floor_variance_);
    // C = W W^T + sigma^2 I has the kept eigenvalues along their axes and sigma^2 across them.
    for (int i = 0; i < d_; ++i)
      inverse_variances_[i] = 1.0 / (i >= d_ - kept ? std::max(eigenvalues[i], sigma2) : sigma2);
    precision_ = solver_.eigenvectors() * inverse_variances_.asDiagonal() * solver_.eigenvectors().transpose();
  }

  // Step 3: H(K) / D, H the mean over the window of (x - mean)^T C^-1 (x - mean) = trace(C^-1 S), S the window's
  // scatter about the model's mean.
  double window_h(const Moments& ahead, const Eigen::VectorXd& mean) {
    const Eigen::VectorXd ahead_mean = ahead.sum / ahead.count;
    scatter_ = ahead.sum_outer.selfadjointView<Eigen::Lower>();
    scatter_ /= ahead.count;
    scatter_ -= ahead_mean * mean.transpose() + mean * ahead_mean.transpose() - mean * mean.transpose();
    return precision_.cwiseProduct(scatter_).sum() / d_;
  }

  // The cut for a confirmed rise from tests_[valley] to tests_[peak]: rise_fraction of the way up, or where the
  // means before and after differ most within the rise.
  int place_cut(int start, size_t valley, size_t peak) const {
    int cut = start + std::max(cut_frame(tests_, valley, peak, p_.rise_fraction), min_frames_);
    if (p_.localise_s > 0) {
      const int first = start + std::max(tests_[valley].k, min_frames_);
      const int last = std::min(n_ - 1, start + tests_[peak].k + window_ / 2);
      cut = localise_change(signals_, start, first, std::max(first, last),
                            frames_from_seconds(p_.localise_s, signals_.frame_rate, 1), precision_);
    }
    return cut;
  }

  const BodySignals& signals_;
  const PpcaOptions& p_;
  const int n_;
  const int d_;
  std::vector<float>& curve_;
  const int window_;
  const int step_;
  const int min_frames_;
  const double floor_variance_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd scatter_;
  Eigen::VectorXd inverse_variances_;
  Eigen::MatrixXd precision_;  // C^-1
  std::vector<Test> tests_;    // since the cut
};

}  // namespace

std::vector<float> ppca_cut_costs(const BodySignals& signals, const SegmentOptions& options,
                                  std::vector<float>& curve) {
  const int n = signals.frame_count;
  std::vector<float> costs =
      forced_cut_costs(smooth_gaussian_box(signals.energy, options.energy.smoothing_s * signals.frame_rate));
  curve.assign(n, 0.0f);
  CutSearch search(signals, options, curve);
  int start = 0;
  while (start + 2 * search.window() <= n) {
    const Cut cut = search.next_cut(start);
    if (cut.frame < 0) break;
    // The stronger the peak, the more the cut is worth keeping when the lengths force a choice.
    costs[cut.frame] = -static_cast<float>(cut.rise / options.ppca.threshold);
    start = cut.frame;
  }
  return costs;
}

}  // namespace mw::impl
