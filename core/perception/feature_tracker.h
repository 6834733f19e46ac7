#pragma once
// Sparse feature tracks for visual odometry: Shi–Tomasi corners tracked frame to frame with
// pyramidal Lucas–Kanade (KLT), kept only when the backward track returns to the start and
// the tracks agree with one epipolar geometry (RANSAC on the fundamental matrix). New corners
// fill the gaps, at least `min_distance_px` from every live track, so tracks spread over the
// image instead of bunching on the richest texture.
//
// Thread contract: thread-compatible (one owner).

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::perception {

struct FeatureTrackerParams {
  // Defaults for the 320 x 240 live stream (sim.sensors.stream_scale 0.5).
  int max_features = 150;
  // Corner detection costs more than tracking: fill the gaps only when fewer than this share
  // of max_features is left.
  double redetect_below = 0.8;
  double min_distance_px = 12.0;
  double quality_level = 0.01;          // Shi–Tomasi: relative to the strongest corner
  int window_px = 15;                   // KLT window
  int pyramid_levels = 3;
  double max_forward_backward_px = 1.0; // a track must come back this close
  double ransac_threshold_px = 1.0;     // epipolar distance of an inlier
  int border_px = 5;                    // tracks this close to the edge are dropped
  int descriptor_patch_px = 25;         // describe(): the ORB patch (tracks nearer the edge get none)

  void visit(ParamVisitor& v);
  void validate() const;
};

struct FeatureTrack {
  std::uint64_t id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  int age = 0;  // frames tracked so far (0: detected in this frame)
};

/// A binary (ORB) descriptor of the patch around a track: how a corner is recognised after its
/// track was lost (256 bits, compared by Hamming distance).
using Descriptor = std::array<std::uint8_t, 32>;
int hammingDistance(const Descriptor& a, const Descriptor& b);

struct TrackerStats {
  int tracked = 0;            // survived from the previous frame
  int lost_klt = 0;           // KLT failed or left the image
  int lost_forward_backward = 0;
  int lost_epipolar = 0;
  int detected = 0;           // new corners
};

class FeatureTracker {
 public:
  explicit FeatureTracker(const FeatureTrackerParams& params);
  ~FeatureTracker();
  FeatureTracker(FeatureTracker&&) noexcept;
  FeatureTracker& operator=(FeatureTracker&&) noexcept;

  /// Tracks the live features into `frame` and detects new ones; returns every live track.
  const std::vector<FeatureTrack>& track(const RgbImage& frame);
  const std::vector<FeatureTrack>& tracks() const { return tracks_; }
  /// Descriptors of the live tracks in the last frame, in the order of tracks(); none for a
  /// track too close to the image edge. The camera does not roll (stabilised gimbal), so the
  /// descriptors are upright: no orientation to estimate, and more distinctive.
  std::vector<std::optional<Descriptor>> describe() const;
  const TrackerStats& stats() const { return stats_; }

 private:
  struct Pyramid;  // OpenCV stays out of the header
  FeatureTrackerParams params_;
  std::unique_ptr<Pyramid> previous_;
  std::vector<FeatureTrack> tracks_;
  TrackerStats stats_;
  std::uint64_t next_id_ = 0;
};

}  // namespace parallax::perception
