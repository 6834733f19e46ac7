#pragma once
// Recognising places the camera saw before (the visual-inertial odometry's; see
// visual_inertial_odometry.h): landmarks that left the window keep their ORB descriptors
// (dormant), and the young tracks of a new keyframe are matched against them by descriptor
// near their projections.
// - Relocalisation: a landmark recognised again near the prediction becomes that landmark
//   again (a dormant one comes back as a fixed point), so the drift since is taken out.
// - Loop closure: a place seen long ago, with more drift than relocalisation's search and gate
//   allow, is searched in a wide radius; the matches must agree on one camera centre, and the
//   estimate jumps there (LoopClosure).
//
// Thread contract: thread-compatible; the odometry owns it.

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/common/params.h"
#include "core/geometry/camera_model.h"
#include "core/perception/feature_tracker.h"
#include "core/perception/odometry.h"
#include "core/perception/vio_window.h"

namespace parallax::perception {

/// Recognising landmarks again when the camera looks back at them (after a turn, or on the way
/// back past a place): a landmark whose track was lost keeps its ORB descriptor and, when it
/// projects into a new keyframe near a young track with a matching descriptor, that track
/// becomes the landmark again. A landmark that had left the window comes back as a fixed point,
/// so the drift accumulated while it was out of sight is taken out (a local loop closure).
struct RelocalisationParams {
  bool enabled = true;
  double search_radius_px = 12.0;     // around the landmark's projection (pose error at 3 m: ~10 px)
  int max_hamming = 50;               // of 256 bits
  double ratio = 0.8;                 // best against the second best candidate track
  int min_matches = 4;                // fewer in one keyframe: coincidences, not a place seen before
  double max_view_angle_deg = 30.0;   // between the rays now and when the descriptor was taken
  double max_distance_ratio = 1.5;    // distance now against then (one pyramid level)
  int max_dormant = 3000;             // landmarks that left the window, kept for recognition (0: none)
  // Only a landmark seen under at least this angle (between its first and last keyframe rays)
  // is kept: a short baseline leaves a depth error that, fixed, would pull the pose.
  double min_dormant_parallax_deg = 5.0;
  bool anchor_recovered = true;       // a recovered landmark stays fixed (else the window refines it)

  void visit(ParamVisitor& v);
  void validate() const;
};

/// Recognising a place seen long ago, after the drift has grown past what relocalisation's
/// search radius and innovation gate allow: the landmarks kept outside the window are searched
/// in a wide radius, the matches must agree on one camera centre (a hypothesis from every two,
/// the yaw known), and the estimate jumps to that centre. The drift since the landmarks were
/// mapped is spread over the estimates in between (LoopClosure), so that a map built with
/// them can be rebuilt in the corrected frame.
struct LoopClosureParams {
  // Off by default: on identical flights it made the estimate worse (docs/perception.md).
  bool enabled = false;
  // Landmarks out of the window for less than this are relocalisation's (within its gate):
  // a loop is a return to a place, with the drift of the flight away from it.
  double min_age_s = 30.0;
  double search_radius_px = 60.0;  // 0.6 m of drift at 3 m in the 320 x 240 stream
  int min_inliers = 12;            // agreeing on one centre within max_reprojection_px
  double min_inlier_share = 0.5;   // of the descriptor matches
  double min_shift_m = 0.05;       // a smaller correction is left to the window solve
  double max_shift_m = 2.0;        // more than the drift a flight can have: a wrong place
  double min_interval_s = 5.0;     // between two closures

  void visit(ParamVisitor& v);
  void validate() const;
};

/// What the matches may be: the odometry's depth range and reprojection bound (VioParams).
struct MatchLimits {
  double min_depth_m = 0.3;
  double max_depth_m = 40.0;
  double max_reprojection_px = 3.0;
};

/// The places recognised so far.
struct RecognitionCounts {
  std::size_t relocated = 0;      // landmarks recognised again by their descriptors
  std::size_t recovered = 0;      // ... of them from the dormant store (out of the window)
  std::size_t loops_refused = 0;  // places recognised whose centre was too far from the estimate
};

class PlaceRecognition {
 public:
  PlaceRecognition(const RelocalisationParams& relocalisation, const LoopClosureParams& loop_closure, const MatchLimits& limits,
                   const geometry::CameraIntrinsics& intrinsics, const GimbalCamera& camera);

  /// The tracker's tracks under the odometry's ids: a track recognised as an older landmark
  /// carries that landmark's id.
  std::vector<FeatureTrack> relabel(const std::vector<FeatureTrack>& raw);
  /// Relocalisation at the newest keyframe of `window`: the landmarks recognised near their
  /// projections become the young tracks' landmarks when at least min_matches agree on a camera
  /// centre within `gate_m` of the estimate. `tracks` (the tracker's `raw`, relabelled) get the
  /// landmarks' ids. Returns how many were recognised.
  int relocate(VioWindow& window, VioLandmarks& landmarks, std::vector<FeatureTrack>& tracks, const std::vector<FeatureTrack>& raw,
               const std::vector<std::optional<Descriptor>>& descriptors, double gate_m);
  /// A place seen more than min_age_s ago: `apply` moves the estimate by the loop's correction
  /// (after the last loop closed at `last_loop_to`), then the matches are adopted. Returns the
  /// jump applied (0: none).
  double closeLoop(VioWindow& window, VioLandmarks& landmarks, std::vector<FeatureTrack>& tracks,
                   const std::vector<FeatureTrack>& raw, const std::vector<std::optional<Descriptor>>& descriptors,
                   std::optional<TimePoint> last_loop_to, const std::function<void(const LoopClosure&)>& apply);
  /// The newest keyframe's descriptors become the window landmarks' appearance.
  void rememberAppearance(const VioWindow& window, VioLandmarks& landmarks, const std::vector<FeatureTrack>& tracks,
                          const std::vector<std::optional<Descriptor>>& descriptors);
  /// A landmark leaving the window is kept for recognition (mature, described, with parallax).
  void keepDormant(std::uint64_t id, const VioLandmark& l, const VioWindow& window);
  /// The loop's correction applied to the dormant landmarks.
  void shiftDormant(const LoopClosure& loop);
  int dormantCount() const { return static_cast<int>(dormant_.size()); }
  const RecognitionCounts& counts() const { return counts_; }

 private:
  // A landmark whose descriptor matches a young track near its projection.
  struct Match {
    std::uint64_t landmark;
    std::size_t track;
    int distance;
  };
  /// Matches of young tracks to landmarks by descriptor within `radius_px` of the landmarks'
  /// projections into the newest keyframe: the window's (when `window_too`) and the dormant
  /// ones that left before `dormant_before`. One landmark per track, the closest first.
  std::vector<Match> matchLandmarks(const VioWindow& window, const VioLandmarks& landmarks, const std::vector<FeatureTrack>& tracks,
                                    const std::vector<std::optional<Descriptor>>& descriptors, double radius_px, bool window_too,
                                    TimePoint dormant_before) const;
  const VioLandmark& landmarkOf(const VioLandmarks& landmarks, std::uint64_t id) const;  // in the window or dormant
  /// The matches that agree on one camera centre (consensusByCentre), and that centre.
  std::pair<std::vector<Match>, Vec3> agreeOnCentre(const VioWindow& window, const VioLandmarks& landmarks,
                                                    const std::vector<Match>& matches, const std::vector<FeatureTrack>& tracks) const;
  /// The young tracks become the landmarks they matched (a dormant one comes back anchored).
  void adopt(VioWindow& window, VioLandmarks& landmarks, const std::vector<Match>& matches, std::vector<FeatureTrack>& tracks,
             const std::vector<FeatureTrack>& raw);

  RelocalisationParams relocalisation_;
  LoopClosureParams loop_closure_;
  MatchLimits limits_;
  geometry::CameraIntrinsics k_;
  GimbalCamera camera_;
  std::unordered_map<std::uint64_t, std::uint64_t> alias_;  // tracker id -> landmark id (relocalised)
  VioLandmarks dormant_;                                    // out of the window, kept for recognition
  std::deque<std::uint64_t> dormant_order_;                 // oldest first, for eviction
  RecognitionCounts counts_;
};

}  // namespace parallax::perception
