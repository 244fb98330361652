#include "markers/gap_fill.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

namespace mw {
namespace {

constexpr int kSplineKnotsEachSide = 3;  // measured samples on each side of a gap the spline passes through
constexpr int kMinClusterMarkers = 3;    // other markers of the segment, measured in the frame and the reference
// A cluster nearly on a line leaves the rotation about that line to the noise: its RMS distance from its best-fit
// line must be at least 5 mm and 8% of the filled marker's distance from the cluster's centre (a 1 mm error across
// the spread then moves the marker by at most about 12 mm).
constexpr double kMinClusterSpreadM = 0.005;
constexpr double kMinClusterSpreadRatio = 0.08;

Eigen::Vector3d position_of(const MarkerCapture& capture, int frame, int marker) {
  const float* p = capture.position(frame, marker);
  return {p[0], p[1], p[2]};
}

void set_filled(MarkerCapture& capture, int frame, int marker, const Eigen::Vector3d& value) {
  float* p = capture.position(frame, marker);
  for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(value[k]);
  capture.sample(frame, marker) = MarkerSample::Filled;
}

// A natural cubic spline (zero second derivative at the first and last knot) through points at times t.
class NaturalSpline {
 public:
  NaturalSpline(std::vector<double> t, std::vector<Eigen::Vector3d> y) : t_(std::move(t)), y_(std::move(y)) {
    const size_t n = t_.size();
    m_.assign(n, Eigen::Vector3d::Zero());
    if (n < 3) return;
    // The tridiagonal system for the inner second derivatives, by the Thomas algorithm.
    std::vector<double> diagonal(n), upper(n);
    std::vector<Eigen::Vector3d> rhs(n, Eigen::Vector3d::Zero());
    for (size_t i = 1; i + 1 < n; ++i) {
      const double before = t_[i] - t_[i - 1], after = t_[i + 1] - t_[i];
      diagonal[i] = 2.0 * (before + after);
      upper[i] = after;
      rhs[i] = 6.0 * ((y_[i + 1] - y_[i]) / after - (y_[i] - y_[i - 1]) / before);
      if (i > 1) {
        const double factor = before / diagonal[i - 1];
        diagonal[i] -= factor * upper[i - 1];
        rhs[i] -= factor * rhs[i - 1];
      }
    }
    for (size_t i = n - 2; i >= 1; --i) {
      m_[i] = (rhs[i] - upper[i] * m_[i + 1]) / diagonal[i];
      if (i == 1) break;
    }
  }

  Eigen::Vector3d operator()(double time) const {
    size_t i = 0;
    while (i + 2 < t_.size() && time > t_[i + 1]) ++i;
    const double h = t_[i + 1] - t_[i], a = t_[i + 1] - time, b = time - t_[i];
    return m_[i] * (a * a * a) / (6 * h) + m_[i + 1] * (b * b * b) / (6 * h) + (y_[i] / h - m_[i] * h / 6) * a +
           (y_[i + 1] / h - m_[i + 1] * h / 6) * b;
  }

 private:
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> y_;
  std::vector<Eigen::Vector3d> m_;
};

// Fills the gap by the spline through up to three measured samples on each side, if there is one on each side.
bool fill_by_spline(MarkerCapture& capture, const MarkerGap& gap) {
  std::vector<double> times;
  std::vector<Eigen::Vector3d> points;
  for (int f = gap.begin - 1; f >= 0 && f >= gap.begin - kSplineKnotsEachSide; --f) {
    if (capture.sample(f, gap.marker) != MarkerSample::Measured) break;
    times.insert(times.begin(), f);
    points.insert(points.begin(), position_of(capture, f, gap.marker));
  }
  const size_t before = times.size();
  for (int f = gap.end; f < capture.frame_count && f < gap.end + kSplineKnotsEachSide; ++f) {
    if (capture.sample(f, gap.marker) != MarkerSample::Measured) break;
    times.push_back(f);
    points.push_back(position_of(capture, f, gap.marker));
  }
  if (before == 0 || times.size() == before) return false;
  const NaturalSpline spline(std::move(times), std::move(points));
  for (int f = gap.begin; f < gap.end; ++f) set_filled(capture, f, gap.marker, spline(f));
  return true;
}

// The markers sharing each capture marker's segment, from the match (empty for a marker the set does not know).
std::vector<std::vector<int>> cluster_partners(const MarkerCapture& capture, const MarkerSetMatch& match) {
  std::vector<int> segment(static_cast<size_t>(capture.marker_count()), -1);
  for (size_t d = 0; d < match.capture_marker.size() && d < match.set->markers.size(); ++d) {
    const int marker = match.capture_marker[d];
    if (marker >= 0 && marker < capture.marker_count()) segment[marker] = match.set->markers[d].segment;
  }
  std::vector<std::vector<int>> partners(segment.size());
  for (size_t a = 0; a < segment.size(); ++a) {
    for (size_t b = 0; b < segment.size() && segment[a] >= 0; ++b) {
      if (a != b && segment[b] == segment[a]) partners[a].push_back(static_cast<int>(b));
    }
  }
  return partners;
}

// The rigid motion (rotation and translation, no scale: Kabsch) taking `from` onto `to`, applied to `point`;
// nothing when the points are too close to a line for the rotation about it to be known (kMinClusterSpreadRatio).
std::optional<Eigen::Vector3d> carry_rigidly(const std::vector<Eigen::Vector3d>& from,
                                             const std::vector<Eigen::Vector3d>& to, const Eigen::Vector3d& point) {
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d from_centre = Eigen::Vector3d::Zero(), to_centre = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < from.size(); ++k) {
    from_centre += from[k] / n;
    to_centre += to[k] / n;
  }
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero(), spread = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < from.size(); ++k) {
    covariance += (from[k] - from_centre) * (to[k] - to_centre).transpose();
    spread += (from[k] - from_centre) * (from[k] - from_centre).transpose();
  }
  // The second largest principal variance is the mean squared distance from the best-fit line, and more.
  const Eigen::Vector3d variances = Eigen::JacobiSVD<Eigen::Matrix3d>(spread).singularValues();
  const double off_line = std::sqrt(std::max(0.0, variances[1]) / n);
  if (off_line < std::max(kMinClusterSpreadM, kMinClusterSpreadRatio * (point - from_centre).norm())) {
    return std::nullopt;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) sign(2, 2) = -1.0;
  const Eigen::Matrix3d rotation = svd.matrixV() * sign * svd.matrixU().transpose();
  return Eigen::Vector3d(rotation * (point - from_centre) + to_centre);
}

struct ClusterGap {
  const MarkerCapture& capture;
  const MarkerGap& gap;
  const std::vector<int>& partners;
  std::vector<int> references;  // frames with the marker and at least three partners measured, ascending

  bool measured(int frame, int marker) const { return capture.sample(frame, marker) == MarkerSample::Measured; }

  // The position from reference frame `reference`. Not found when fewer than three partners are measured in both
  // frames (a farther reference may have them); OnALine when they are too close to a line (a farther reference
  // would carry the same partners, as rigid, as nearly on their line).
  enum class Outcome { Found, NotFound, OnALine };
  Outcome from_reference(int frame, int reference, Eigen::Vector3d& position) const {
    std::vector<Eigen::Vector3d> from, to;
    for (int partner : partners) {
      if (!measured(frame, partner) || !measured(reference, partner)) continue;
      from.push_back(position_of(capture, reference, partner));
      to.push_back(position_of(capture, frame, partner));
    }
    if (static_cast<int>(from.size()) < kMinClusterMarkers) return Outcome::NotFound;
    const auto carried = carry_rigidly(from, to, position_of(capture, reference, gap.marker));
    if (!carried) return Outcome::OnALine;
    position = *carried;
    return Outcome::Found;
  }

  // From the nearest reference frame that shares three measured partners with `frame`.
  std::optional<Eigen::Vector3d> fill(int frame) const {
    int partners_here = 0;
    for (int partner : partners) partners_here += measured(frame, partner) ? 1 : 0;
    if (partners_here < kMinClusterMarkers) return std::nullopt;
    auto after = std::lower_bound(references.begin(), references.end(), frame);
    auto before = after;
    Eigen::Vector3d position;
    while (before != references.begin() || after != references.end()) {
      const bool take_before =
          after == references.end() || (before != references.begin() && frame - *(before - 1) <= *after - frame);
      const int reference = take_before ? *--before : *after++;
      const Outcome outcome = from_reference(frame, reference, position);
      if (outcome == Outcome::Found) return position;
      if (outcome == Outcome::OnALine) return std::nullopt;
    }
    return std::nullopt;
  }
};

int fill_by_cluster(MarkerCapture& capture, const MarkerGap& gap, const std::vector<int>& partners) {
  if (static_cast<int>(partners.size()) < kMinClusterMarkers) return 0;
  ClusterGap cluster{capture, gap, partners, {}};
  for (int f = 0; f < capture.frame_count; ++f) {
    if (!cluster.measured(f, gap.marker)) continue;
    int measured = 0;
    for (int partner : partners) measured += cluster.measured(f, partner) ? 1 : 0;
    if (measured >= kMinClusterMarkers) cluster.references.push_back(f);
  }
  if (cluster.references.empty()) return 0;
  // Computed for the whole gap first: a filled sample is never used as a reference or a partner.
  std::vector<std::optional<Eigen::Vector3d>> filled;
  for (int f = gap.begin; f < gap.end; ++f) filled.push_back(cluster.fill(f));
  int count = 0;
  for (int f = gap.begin; f < gap.end; ++f) {
    if (const auto& position = filled[static_cast<size_t>(f - gap.begin)]) {
      set_filled(capture, f, gap.marker, *position);
      ++count;
    }
  }
  return count;
}

}  // namespace

std::vector<MarkerGap> find_marker_gaps(const MarkerCapture& capture) {
  std::vector<MarkerGap> gaps;
  for (int marker = 0; marker < capture.marker_count(); ++marker) {
    int begin = -1;
    for (int frame = 0; frame <= capture.frame_count; ++frame) {
      const bool missing = frame < capture.frame_count && capture.sample(frame, marker) == MarkerSample::Missing;
      if (missing && begin < 0) begin = frame;
      if (!missing && begin >= 0) {
        gaps.push_back({marker, begin, frame});
        begin = -1;
      }
    }
  }
  return gaps;
}

GapFillReport fill_marker_gaps(MarkerCapture& capture, const GapFillOptions& options, const MarkerSetMatch* match) {
  GapFillReport report;
  const double spline_frames = options.max_spline_gap_s * capture.frame_rate;
  const int max_spline_frames = spline_frames > 0 ? static_cast<int>(std::floor(spline_frames + 1e-6)) : 0;
  std::vector<std::vector<int>> partners;
  if (options.use_clusters && match != nullptr && match->set != nullptr) partners = cluster_partners(capture, *match);
  for (const MarkerGap& gap : find_marker_gaps(capture)) {
    const bool inside = gap.begin > 0 && gap.end < capture.frame_count;
    if (!inside) continue;  // at an end of the take: nothing to hold it on one side
    if (gap.end - gap.begin <= max_spline_frames && fill_by_spline(capture, gap)) {
      report.spline_samples += gap.end - gap.begin;
    } else if (!partners.empty()) {
      report.cluster_samples += fill_by_cluster(capture, gap, partners[static_cast<size_t>(gap.marker)]);
    }
  }
  report.unfilled = find_marker_gaps(capture);  // what is still missing, the ends and the parts no method took
  return report;
}

}  // namespace mw
