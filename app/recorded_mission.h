#pragma once
// A mission's log (mission.mcap) read back for replay: every message indexed by its time, so
// that the operator's picture of any moment (a MissionSnapshot, as the live mission publishes)
// is rebuilt from the latest recorded state at or before it. The occupied map and the
// frontiers come every recording.map_period_s (10 s), plans, pairs and telemetry every
// recording.scene_period_s (1 s), poses at 25 Hz; a moment shows each at its latest record.
// What the log does not hold is absent from the picture: the pairs' heuristic factors (the
// inspector shows the pair's place only) and hgrid cells.
//
// Thread contract: immutable after load(); snapshotAt() and the accessors may be called from
// any thread.

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/image.h"
#include "core/mission/mission_snapshot.h"
#include "core/recording/mcap_reader.h"

namespace parallax::app {

class RecordedMission {
 public:
  /// Reads the whole log (a cut one up to its last whole chunk). Throws FileError when it is
  /// not an MCAP file or holds no mission.
  static std::shared_ptr<const RecordedMission> load(const std::filesystem::path& path);

  double startTime() const { return start_s_; }
  double endTime() const { return end_s_; }
  int uavs() const { return static_cast<int>(drones_.size()); }
  const recording::McapReadReport& report() const { return report_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }

  /// The mission as the operator saw it at `t_s` (clamped to the log's span).
  std::shared_ptr<const mission::MissionSnapshot> snapshotAt(double t_s) const;
  /// The explored curve up to `t_s`: time and known volume (m^3).
  std::vector<std::pair<double, double>> knownVolumeUntil(double t_s) const;
  /// A flown pair's two views as the estimator saw them (empty images when not in the log).
  std::pair<RgbImage, RgbImage> pairViews(const mission::FlownPair& pair) const;

 private:
  template <class T>
  struct Timed {
    double t_s;
    T value;
  };
  struct Drone {
    std::vector<Timed<Pose>> truth, estimate;
    std::vector<Timed<nlohmann::json>> telemetry;
    std::vector<Timed<std::vector<Vec3>>> planned;
  };
  struct PairViews {
    int uav = 0;
    std::uint64_t reference = 0, other = 0;
  };
  template <class T>
  static const Timed<T>* latest(const std::vector<Timed<T>>& series, double t_s);
  Drone& drone(int uav);

  recording::McapReadReport report_;
  std::map<std::string, std::string> metadata_;
  double start_s_ = 0.0, end_s_ = 0.0;
  std::vector<Drone> drones_;
  std::vector<Timed<std::pair<int, std::string>>> log_;  // every drone's (and the base's: -1) lines, by time
  std::vector<Timed<std::array<double, 2>>> explored_;  // known m^3, explored fraction
  std::vector<Timed<std::string>> occupied_;   // foxglove.PointCloud messages, decoded when shown
  std::vector<Timed<std::string>> frontiers_;
  std::vector<Timed<std::vector<mission::PairSnapshot>>> pairs_;
  std::vector<std::shared_ptr<const mission::FlownPair>> flown_;  // by request time
  std::map<std::pair<int, std::uint64_t>, PairViews> views_of_request_;  // (uav, request) -> frames
  std::map<std::pair<int, std::uint64_t>, std::string> stills_;         // (uav, frame) -> JPEG
  Vec3 box_min_ = Vec3::Zero(), box_max_ = Vec3::Zero();
  double voxel_size_m_ = 0.1;
};

}  // namespace parallax::app
