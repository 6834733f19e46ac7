#include "core/perception/feature_tracker.h"

#include <bit>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/perception/grey_image.h"

namespace parallax::perception {

void FeatureTrackerParams::visit(ParamVisitor& v) {
  v.value("max_features", max_features, ParamRange::between(8, 5000));
  v.value("redetect_below", redetect_below, ParamRange::between(0.0, 1.0));
  v.value("min_distance_px", min_distance_px, ParamRange::positive());
  v.value("quality_level", quality_level, ParamRange::between(1e-4, 1.0));
  v.value("window_px", window_px, ParamRange::between(5, 99));
  v.value("pyramid_levels", pyramid_levels, ParamRange::between(0, 8));
  v.value("max_forward_backward_px", max_forward_backward_px, ParamRange::positive());
  v.value("ransac_threshold_px", ransac_threshold_px, ParamRange::positive());
  v.value("border_px", border_px, ParamRange::between(0, 100));
  v.value("descriptor_patch_px", descriptor_patch_px, ParamRange::between(7, 63));
}

void FeatureTrackerParams::validate() const {}

int hammingDistance(const Descriptor& a, const Descriptor& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::popcount(static_cast<unsigned>(a[i] ^ b[i]));
  return d;
}

struct FeatureTracker::Pyramid {
  cv::Mat grey;
  std::vector<cv::Mat> levels;
};

FeatureTracker::FeatureTracker(const FeatureTrackerParams& params) : params_(params) { validateParams(params_); }
FeatureTracker::~FeatureTracker() = default;
FeatureTracker::FeatureTracker(FeatureTracker&&) noexcept = default;
FeatureTracker& FeatureTracker::operator=(FeatureTracker&&) noexcept = default;

namespace {
bool inside(const cv::Point2f& p, const cv::Size& size, int border) {
  return p.x >= border && p.y >= border && p.x < size.width - border && p.y < size.height - border;
}
}  // namespace

const std::vector<FeatureTrack>& FeatureTracker::track(const RgbImage& frame) {
  stats_ = {};
  auto current = std::make_unique<Pyramid>();
  current->grey = greyImage(frame);
  const cv::Size win(params_.window_px, params_.window_px);
  cv::buildOpticalFlowPyramid(current->grey, current->levels, win, params_.pyramid_levels);

  std::vector<FeatureTrack> kept;
  if (previous_ && !tracks_.empty()) {
    std::vector<cv::Point2f> from, to, back;
    for (const FeatureTrack& t : tracks_) from.emplace_back(static_cast<float>(t.pixel.x()), static_cast<float>(t.pixel.y()));
    std::vector<uchar> ok_fwd, ok_bwd;
    std::vector<float> err;
    const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(previous_->levels, current->levels, from, to, ok_fwd, err, win, params_.pyramid_levels, stop);
    back = from;  // the start as the backward guess
    cv::calcOpticalFlowPyrLK(current->levels, previous_->levels, to, back, ok_bwd, err, win, params_.pyramid_levels, stop,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < from.size(); ++i) {
      if (!ok_fwd[i] || !inside(to[i], current->grey.size(), params_.border_px)) {
        ++stats_.lost_klt;
      } else if (!ok_bwd[i] || cv::norm(back[i] - from[i]) > params_.max_forward_backward_px) {
        ++stats_.lost_forward_backward;
      } else {
        candidates.push_back(i);
      }
    }
    // One rigid motion explains every static point: a track on a moving reflection, a
    // repeated pattern or an occlusion edge does not fit the epipolar geometry of the rest.
    std::vector<uchar> inlier(candidates.size(), 1);
    if (candidates.size() >= 16) {
      std::vector<cv::Point2f> a, b;
      for (std::size_t i : candidates) {
        a.push_back(from[i]);
        b.push_back(to[i]);
      }
      const cv::Mat f = cv::findFundamentalMat(a, b, cv::FM_RANSAC, params_.ransac_threshold_px, 0.99, inlier);
      if (f.empty()) inlier.assign(candidates.size(), 1);  // degenerate (no motion): keep them
    }
    for (std::size_t j = 0; j < candidates.size(); ++j) {
      if (!inlier[j]) {
        ++stats_.lost_epipolar;
        continue;
      }
      FeatureTrack t = tracks_[candidates[j]];
      t.pixel = Eigen::Vector2d(to[candidates[j]].x, to[candidates[j]].y);
      ++t.age;
      kept.push_back(t);
    }
    stats_.tracked = static_cast<int>(kept.size());
  }

  const int wanted = params_.max_features - static_cast<int>(kept.size());
  if (static_cast<double>(kept.size()) < params_.redetect_below * params_.max_features && wanted > 0) {
    cv::Mat mask(current->grey.size(), CV_8U, cv::Scalar(0));
    const int b = params_.border_px;
    mask(cv::Rect(b, b, mask.cols - 2 * b, mask.rows - 2 * b)).setTo(255);
    for (const FeatureTrack& t : kept) {
      cv::circle(mask, cv::Point(static_cast<int>(t.pixel.x()), static_cast<int>(t.pixel.y())),
                 static_cast<int>(params_.min_distance_px), cv::Scalar(0), -1);
    }
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(current->grey, corners, wanted, params_.quality_level, params_.min_distance_px, mask);
    for (const cv::Point2f& c : corners) kept.push_back({next_id_++, Eigen::Vector2d(c.x, c.y), 0});
    stats_.detected = static_cast<int>(corners.size());
  }
  tracks_ = std::move(kept);
  previous_ = std::move(current);
  return tracks_;
}

std::vector<std::optional<Descriptor>> FeatureTracker::describe() const {
  std::vector<std::optional<Descriptor>> out(tracks_.size());
  if (!previous_ || tracks_.empty()) return out;
  const int patch = params_.descriptor_patch_px;
  // One pyramid level at the stream's scale: the drone comes back to where it saw the corner, so
  // the scale changes little. Upright patterns reach half the patch (plus the blur) from the centre.
  const int edge = patch / 2 + 4;
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(static_cast<int>(tracks_.size()), 1.2f, 1, edge, 0, 2, cv::ORB::HARRIS_SCORE, patch);
  std::vector<cv::KeyPoint> keypoints;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    cv::KeyPoint k(static_cast<float>(tracks_[i].pixel.x()), static_cast<float>(tracks_[i].pixel.y()), static_cast<float>(patch), 0.0f);
    k.class_id = static_cast<int>(i);  // ORB drops keypoints near the edge: the index survives
    keypoints.push_back(k);
  }
  cv::Mat descriptors;
  orb->compute(previous_->grey, keypoints, descriptors);
  for (int r = 0; r < descriptors.rows; ++r) {
    const int i = keypoints[static_cast<std::size_t>(r)].class_id;
    if (i < 0 || i >= static_cast<int>(out.size())) continue;
    Descriptor d;
    std::copy_n(descriptors.ptr<std::uint8_t>(r), d.size(), d.begin());
    out[static_cast<std::size_t>(i)] = d;
  }
  return out;
}

}  // namespace parallax::perception
