#pragma once
// Visual-inertial odometry for a drone that streams monocular frames and DJI readings
// (ground-frame velocity, attitude, barometric height at 10 Hz, 0.1 m/s / 0.1 deg / 0.1 m
// resolution) but no IMU samples and no depth (perception-and-metrics.md §2).
//
// The camera hangs on a stabilised gimbal: its orientation is the body's yaw and the fixed
// gimbal pitch, so the state of a frame is 4-DoF, (p_W, ψ). The estimator is a keyframe
// sliding-window bundle adjustment (Ceres):
//   - reprojection residuals of KLT feature tracks (FeatureTracker) against landmarks
//     triangulated from two keyframes (Huber loss);
//   - velocity residuals between consecutive keyframes: p_j − p_i − ∫ v_reading dt;
//   - attitude priors (the reading's yaw) and height priors (the barometer) per keyframe.
// The oldest keyframe of the window is held fixed instead of carrying a marginalisation prior
// (the information of dropped keyframes is lost; see docs/perception.md). Every frame between
// keyframes gets a motion-only solve (its pose against the window's landmarks, with the
// velocity-integrated prediction as a prior), so estimates come at frame rate.
//
// The error is not modelled: rotation on the spot and fast yaw lose tracks and leave new ones
// without parallax, so no landmark constrains the translation and the estimate drifts with the
// integrated velocity readings; the quality flag says so (kDegraded, then kLost).
//
// Thread contract: thread-compatible; called from the mission's thread.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/common/params.h"
#include "core/geometry/camera_model.h"
#include "core/perception/dji_readings.h"
#include "core/perception/feature_tracker.h"
#include "core/perception/odometry.h"
#include "core/perception/place_recognition.h"
#include "core/perception/vio_window.h"

namespace parallax::perception {

struct VioParams {
  FeatureTrackerParams tracker;
  RelocalisationParams relocalisation;
  LoopClosureParams loop_closure;
  int window_keyframes = 12;
  double keyframe_parallax_px = 5.0;       // median track displacement since the last keyframe
  // A hovering drone adds no keyframe until this long: keyframes without parallax would push
  // the ones with a baseline out of the window.
  double keyframe_max_interval_s = 3.0;
  double keyframe_min_interval_s = 0.1;
  int keyframe_min_shared_tracks = 50;     // fewer tracks shared with the last keyframe: a new one
  double reprojection_sigma_px = 1.0;
  double robust_loss_px = 2.0;             // Huber threshold on the whitened reprojection error
  // The readings' integrated error over Δt (readingsSigma): each 10 Hz reading is off by its
  // noise and its 0.1 m/s rounding, independently, so the sum grows as a random walk,
  // σ_rw·√Δt, plus what stays correlated (a residual bias of the rounding, σ_b·Δt), plus a
  // floor for interpolating between readings. Sim defaults: 0.03 m/s noise and the rounding
  // give ≈ 0.042 m/s per reading, i.e. σ_rw = 0.042·√0.1 s ≈ 0.013 m/√s; the rounding's bias
  // under that noise is ≤ 0.005 m/s. A real drone: fit them to its readings (docs/perception.md).
  double velocity_random_walk_m_per_sqrt_s = 0.015;
  double velocity_bias_mps = 0.005;
  double displacement_sigma_floor_m = 0.003;
  double yaw_sigma_deg = 0.2;              // 0.1 deg steps plus noise (compass-fused on DJI)
  double height_sigma_m = 0.1;             // barometer: 0.1 m steps plus noise
  double min_triangulation_angle_deg = 1.5;
  double min_depth_m = 0.3;
  double max_depth_m = 40.0;
  double max_reprojection_px = 3.0;        // observations worse than this after a solve are dropped
  int max_iterations = 10;                 // per window solve
  int frame_max_iterations = 5;            // per motion-only solve
  int good_min_landmarks = 25;             // landmarks seen in the latest frame for kGood
  int degraded_min_landmarks = 8;          // ... for any visual correction at all
  double lost_after_s = 2.0;               // no visual correction for this long: kLost
  int mature_observations = 3;
  // A solve that moves the newest pose more than this many σ of the readings' prediction is
  // inconsistent (wrong landmarks agree with each other more often than the readings are that
  // wrong): it is rejected, and the landmarks it made are dropped (an innovation gate).
  double consistency_gate_sigma = 4.0;
  int frame_history = 1024;                // frames whose poses cameraPoseOfFrame() still knows (68 s)
  // Keep a per-frame record of what the estimator did (trace()): for studying where an error
  // came from after a mission; a 2000 s mission keeps 30 000 records (~3 MB).
  bool keep_trace = false;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// Where the drone starts: the operator places it (the mission frame's origin and the
/// compass give the rest).
struct VioStart {
  Vec3 position_W = Vec3::Zero();
};

struct VioStats {
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  std::size_t good_frames = 0, degraded_frames = 0, lost_frames = 0;  // by the quality flag
  std::size_t rejected_solves = 0;  // window or frame solves the consistency gate refused
  std::size_t relocated = 0;        // landmarks recognised again by their descriptors
  std::size_t recovered = 0;        // ... of them from the dormant store (out of the window)
  std::size_t loop_closures = 0;    // applied (LoopClosure)
  std::size_t loops_refused = 0;    // places recognised whose centre was too far from the estimate
  double max_loop_shift_m = 0.0;
  int dormant = 0;                  // landmarks kept for recognition outside the window
  int landmarks = 0;            // in the window
  int visible_landmarks = 0;    // seen in the latest frame
  double last_frame_ms = 0.0;   // tracking + motion-only solve (+ the window solve on keyframes)
  double max_frame_ms = 0.0;
  double total_ms = 0.0;
  double tracking_ms = 0.0;     // totals by stage
  double frame_solve_ms = 0.0;
  double window_solve_ms = 0.0;
};

/// What the estimator did with one frame (VioParams::keep_trace).
struct VioFrameTrace {
  std::uint64_t sequence = 0;
  double stamp_s = 0.0;
  Vec3 predicted = Vec3::Zero();     // from the last frame and the integrated readings
  Vec3 refined = Vec3::Zero();       // after the motion-only solve (= predicted without one)
  Vec3 estimate = Vec3::Zero();      // what the frame reports (after the window solve on keyframes)
  double yaw_rad = 0.0;
  int tracks = 0;
  int visible = 0;                   // tracks with a landmark
  bool keyframe = false;
  bool rejected = false;             // a solve of this frame was refused by the consistency gate
  double window_shift_m = 0.0;       // keyframes: the largest move of a window keyframe by the solve
  int landmarks = 0;
  int relocated = 0;                 // landmarks recognised again in this keyframe
  double loop_shift_m = 0.0;         // a loop closure's jump at this keyframe
};

class VisualInertialOdometry final : public Odometry {
 public:
  VisualInertialOdometry(const geometry::CameraIntrinsics& intrinsics, double gimbal_pitch_down_rad, const VioStart& start,
                         const VioParams& params);

  std::string_view name() const override { return "vio"; }
  void addTelemetry(const Telemetry& telemetry) override;
  void addFrame(const CameraFrame& frame) override;
  std::optional<OdometryEstimate> latest() const override;
  std::optional<OdometryEstimate> predicted(TimePoint now) const override;
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const override;
  /// The landmarks the newest keyframe saw that a solve refined from `mature_observations` views
  /// (or that carry an older pose): new points from two views keep their depth error.
  std::optional<TrackedStructure> trackedStructure() const override { return structure_; }
  std::span<const LoopClosure> loopClosures() const override { return loops_; }

  const VioStats& stats() const { return stats_; }
  const std::vector<VioFrameTrace>& trace() const { return trace_; }

 private:
  using State = VioState;
  using Keyframe = VioKeyframe;
  using Landmark = VioLandmark;
  struct FrameRecord {
    std::uint64_t sequence = 0;
    TimePoint stamp;
    State state;
  };

  State predict(TimePoint stamp) const;
  /// The motion-only solve of a frame between keyframes; false when the consistency gate refused it.
  bool refineFrame(State& s, TimePoint stamp, const std::vector<FeatureTrack>& tracks) const;
  bool wantKeyframe(const State& s, TimePoint stamp, const std::vector<FeatureTrack>& tracks) const;
  // What a keyframe did, for the trace.
  struct KeyframeOutcome {
    int relocated = 0;           // landmarks recognised again
    double loop_shift_m = 0.0;   // a loop closure's jump
    bool rejected = false;       // the window solve was refused by the consistency gate
    double window_shift_m = 0.0; // the largest move of a window keyframe by the solve
  };
  // `tracks` gets the ids of the landmarks recognised again.
  KeyframeOutcome addKeyframe(std::uint64_t sequence, TimePoint stamp, const State& s, std::vector<FeatureTrack>& tracks);
  /// Moves the window, its landmarks and the recent frames by the loop's correction.
  void applyLoop(const LoopClosure& loop);
  /// σ of the readings' prediction at `stamp` flown from the keyframe at `keyframe`, or from the
  /// last frame that saw enough landmarks when that is older: blind stretches make the drift.
  double predictionSigma(TimePoint stamp, TimePoint keyframe) const;
  void triangulateNew();
  void rememberStructure();  // of the newest keyframe, after its window solve
  /// Fills the outcome's `rejected` and `window_shift_m`.
  void solveWindow(KeyframeOutcome& outcome);
  // `alive`: the tracks in the current frame (a mature landmark outlives its views while tracked).
  void pruneOutliers(const std::unordered_set<std::uint64_t>& alive);
  void slideWindow(const std::unordered_set<std::uint64_t>& alive);
  int visibleLandmarks(const std::vector<FeatureTrack>& tracks) const;
  void updateQuality(TimePoint stamp, int visible);

  geometry::CameraIntrinsics k_;
  GimbalCamera camera_;
  VioStart start_;
  VioParams params_;
  FeatureTracker tracker_;
  DjiReadings readings_;
  PlaceRecognition places_;

  VioWindow window_;
  VioLandmarks landmarks_;
  std::vector<std::uint64_t> fresh_;  // landmarks the newest keyframe triangulated
  std::optional<TimePoint> anchor_stamp_;                   // last keyframe with enough landmarks
  std::deque<FrameRecord> frames_;
  std::optional<FrameRecord> last_frame_;
  std::optional<TimePoint> last_visual_;
  OdometryQuality quality_ = OdometryQuality::kDegraded;
  std::optional<TrackedStructure> structure_;
  std::vector<LoopClosure> loops_;
  VioStats stats_;
  std::vector<VioFrameTrace> trace_;
};

}  // namespace parallax::perception
