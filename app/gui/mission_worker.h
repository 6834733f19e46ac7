#pragma once
// Runs a simulated mission off the GUI thread: a QObject moved to a worker QThread whose timer
// advances the lockstep mission by (wall period x speed) and publishes an immutable snapshot
// at most 10 times a second. Operator commands arrive as queued calls. The GUI never touches
// the mission itself, only the snapshots.

#include <QObject>
#include <QTimer>
#include <memory>

#include "app/sim_mission.h"
#include "core/mission/mission_snapshot.h"
#include "widgets/pair_inspector.h"

namespace parallax::app {

using SnapshotPtr = std::shared_ptr<const mission::MissionSnapshot>;

/// An RGB image as Qt shows it (a copy; null for an empty image).
QImage toQImage(const RgbImage& rgb);

class MissionWorker : public QObject {
  Q_OBJECT
 public:
  /// `missions_dir`: each mission is recorded in a new folder there (outputs and mission.mcap,
  /// as `parallax run --out` writes them); empty: not recorded.
  MissionWorker(AppConfig config, MissionOptions options, std::filesystem::path missions_dir = {});
  ~MissionWorker() override;
  double speed() const { return speed_; }

 public slots:
  /// Builds the mission (bad input -> failed()) and starts the clock unless `manual`.
  void start(bool manual = false);
  void setSpeed(double factor);
  /// Simulated time runs (true) or holds (false); drones are not touched.
  void setRunning(bool running);
  void setPaused(int drone, bool paused);
  void setRegion(int drone, std::optional<parallax::planning::GroundRegion> region);
  void returnHome(int drone);
  void landNow(int drone);
  /// Ends the mission: a recorded one that is not over is interrupted and its outputs written.
  void stop();
  /// Runs `sim_seconds` now and publishes a snapshot (the timer's work; tests call it directly).
  void step(double sim_seconds);
  /// Renders a flown pair's two views (the inspector asked) -> flownPairRendered().
  void renderFlownPair(std::shared_ptr<const parallax::mission::FlownPair> pair);

 signals:
  void snapshotReady(parallax::app::SnapshotPtr snapshot);
  void flownPairRendered(parallax::widgets::FlownPairImages images);
  void failed(QString message);
  /// The mission is recorded in this folder.
  void recording(QString dir);
  void finished();

 private:
  void publish();
  /// The recorded mission's outputs beside its log, once (errors -> failed()).
  void writeOutputs();
  template <class F>
  void command(F&& f);
  AppConfig config_;
  MissionOptions options_;
  std::unique_ptr<SimMission> mission_;
  std::filesystem::path missions_dir_;
  std::filesystem::path out_dir_;  // this mission's folder (empty: not recorded)
  bool outputs_written_ = false;
  QTimer* timer_ = nullptr;
  double speed_ = 1.0;
  qint64 last_publish_ms_ = -1;
  bool finished_sent_ = false;
};

}  // namespace parallax::app

Q_DECLARE_METATYPE(parallax::app::SnapshotPtr)
