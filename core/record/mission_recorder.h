#pragma once
// Keeps a running mission's log (mission.mcap, core/record/mission_log.h) up with it, whatever flies
// the mission: the simulator or a real drone. At most once per pose period it writes what the
// drones and the base node did since the last time (estimated poses on the log's period grid,
// log lines, planning steps), the operator's view every scene period (with the map every map
// period), and what the depth estimators were asked and answered. What only a simulator knows
// (true poses, the explored share) comes through `RecordedTruth`.
//
// A write that fails (a full disk) stops the log; the mission flies on (a drone in the air is
// not left to a failed write) and recordingError() says why.
//
// Thread contract: thread-compatible; the mission's thread calls record().

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/record/depth_tap.h"
#include "core/record/mission_log.h"
#include "core/mission/mission.h"

namespace parallax::record {

/// What a simulator adds to the log beside the mission: each drone's true poses, and its
/// explored curve (written after the rest of each record).
struct RecordedTruth {
  std::function<std::size_t(int uav)> pose_count;                        // true poses so far
  std::function<std::pair<double, Pose>(int uav, std::size_t i)> pose;   // the i-th: time [s], T_W_B
  std::function<void(MissionLog&)> extras;
};

class MissionRecorder {
 public:
  using Snapshot = std::function<std::shared_ptr<const mission::MissionSnapshot>(bool with_map)>;
  /// `snapshot`: the operator's view as the log keeps it (the mission's, or the simulator's with
  /// the truth). The periods and the stills' quality are the log's parameters. Everything
  /// passed must outlive the recorder.
  MissionRecorder(std::unique_ptr<MissionLog> log, const mission::Mission& mission, DepthTap& tap, Snapshot snapshot,
                  RecordedTruth truth = {});

  /// Brings the log up to mission time `t` (on the pose period; flushes in between).
  void record(double t);
  /// The mission's last record, whatever the period says.
  void recordFinal(double t);
  /// The log, while it is written (nullptr once stopped by a failed write).
  MissionLog* log() { return log_.get(); }
  /// Closes the log after attaching the outputs: each of `files` (name, bytes) and the summary.
  /// A write that fails is kept in recordingError(); the log is then gone.
  void close(const std::vector<std::pair<std::string, std::string>>& files, const std::string& summary_json, double t);
  /// Why the log stopped; empty when it did not.
  const std::string& recordingError() const { return recording_error_; }

 private:
  void guarded(double t, bool final_record);
  void write(double t, bool final_record);

  // How far each drone's records have been written.
  struct Cursor {
    std::size_t estimate = 0, truth = 0, log = 0, planning = 0;
    double next_estimate_s = 0.0, next_truth_s = 0.0;  // on the log's period grid
  };
  std::unique_ptr<MissionLog> log_;
  const mission::Mission& mission_;
  DepthTap& tap_;
  Snapshot snapshot_;
  RecordedTruth truth_;
  std::vector<Cursor> cursors_;
  std::size_t logged_base_lines_ = 0, logged_actions_ = 0;
  double next_log_s_ = 0.0, next_scene_s_ = 0.0, next_map_s_ = 0.0;
  std::string recording_error_;
};

}  // namespace parallax::record
