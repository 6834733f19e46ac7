#pragma once
// The mission's log as it happens: `mission.mcap` beside the mission's other outputs, openable
// in Foxglove and read by `@mcap/core`, written a second at a time so that a kill -9 loses at
// most the last second (docs/metrics.md, "mission.mcap"). Poses are foxglove.PoseInFrame and
// the log foxglove.Log (JSON encoding with their JSON schemas); planning steps and the
// explored curve have schemas of our own (parallax.*). The resolved configuration is attached
// at the start and the summary at the end.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/params.h"
#include "core/record/depth_tap.h"
#include "core/common/pose.h"
#include "core/mission/exploration_agent.h"
#include "core/mission/mission.h"
#include "core/mission/mission_snapshot.h"
#include "core/recording/mcap_writer.h"

namespace parallax::record {

struct MissionLogParams {
  recording::McapWriterParams file;
  double pose_period_s = 0.04;  // simulated time between recorded poses of a drone (25 Hz: every other 50 Hz truth sample)
  int still_jpeg_quality = 90;  // [1, 100] the pairs' views, as the depth estimator saw them
  int depth_cloud_stride_px = 8;  // [1, 64] a depth's point cloud keeps every n-th pixel of every n-th row
  double scene_period_s = 1.0;   // simulated time between plans, pairs and telemetry (0.1 .. 60)
  double map_period_s = 10.0;    // simulated time between the occupied voxels and frontier cells (0.1 .. 600): the largest messages
  void visit(ParamVisitor& v);
  void validate() const;
};

class MissionLog {
 public:
  /// Opens `path` and writes the metadata (`mission`: scene, seed, modes) and the resolved
  /// configuration as the attachment `config.yaml`. Throws FileError.
  MissionLog(const std::filesystem::path& path, const MissionLogParams& params, int uavs,
             const std::map<std::string, std::string>& mission_metadata, std::string_view config_yaml);

  enum class PoseSource { kEstimate, kTruth };
  void pose(int uav, PoseSource source, double t_s, const Pose& T_W_B);
  /// A line of a drone's (uav >= 0) or the base node's (uav < 0) log, at the time it was logged.
  void logLine(int uav, double t_s, std::string_view line);
  void planningStep(int uav, const mission::PlanningStep& step);
  void explored(double t_s, double known_volume_m3, double explored_fraction);
  /// A command the operator gave a drone (parallax.OperatorAction on /mission/operator).
  void operatorAction(const mission::OperatorAction& action);
  /// A view of a pair as foxglove.CompressedImage on /uavN/pair/still; the MCAP sequence is the
  /// camera frame's number, which the request names.
  void still(const TappedStill& still);
  /// What the estimator was asked (parallax.DepthRequest on /uavN/pair/request).
  void depthRequest(const TappedRequest& request);
  /// What it answered (parallax.DepthResult on /uavN/pair/depth) and, when it has depth, the
  /// surface as foxglove.PointCloud on /uavN/pair/points (camera frame, with the view's pose).
  void depthResult(const TappedResult& result);
  /// What the operator sees (a snapshot): the planned trajectories and the best pair of each
  /// frontier (foxglove.SceneUpdate on /mission/scene) and each drone's state
  /// (parallax.Telemetry on /uavN/telemetry); with `with_map`, the occupied voxels
  /// (foxglove.PointCloud on /map/occupied) and the frontiers' cells (foxglove.PointCloud on
  /// /map/frontiers with their id and dormancy) too.
  void scene(const mission::MissionSnapshot& snapshot, bool with_map);
  /// A quiet stretch still reaches the disk within the writer's second.
  void flushIfDue() { writer_.flushIfDue(); }
  /// A file of the mission's outputs kept whole in the log (the map at the end).
  void attach(const std::string& name, const std::string& media_type, double t_s, std::string_view bytes);
  /// Attaches `summary.json` and closes the file with its index. Idempotent.
  void close(std::string_view summary_json, double t_s);

  const MissionLogParams& params() const { return params_; }
  const std::filesystem::path& path() const { return writer_.path(); }

 private:
  void writeMap(const mission::MissionSnapshot& snapshot);
  struct DroneChannels {
    recording::McapChannelId estimate, truth, log, planning, still, request, depth, points, telemetry;
  };
  MissionLogParams params_;
  recording::McapWriter writer_;
  std::vector<DroneChannels> drones_;
  recording::McapChannelId base_log_{}, explored_{}, occupied_{}, frontiers_{}, scene_{}, operator_{};
  bool closed_ = false;
};

}  // namespace parallax::record
