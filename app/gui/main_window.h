#pragma once
// The operator's main window: the 3-D map in the centre, the fleet panel and the mission log
// as dock panels, a toolbar to choose the scene, start / hold / stop the mission and set the
// simulation speed (x1, x2, x5, x10), and a status bar with mission time and explored
// fraction. Space pauses (or resumes) every drone. Layout and preferences persist (QSettings).

#include <QMainWindow>
#include <filesystem>
#include <QThread>
#include <map>
#include <memory>
#include <string>

#include "app/gui/mission_worker.h"
#include "app/recorded_mission.h"

class QComboBox;
class QSpinBox;
class QLabel;
class QPlainTextEdit;
class QAction;
class QListWidget;
class QSlider;
class QTimer;
class QToolBar;

namespace parallax::widgets {
class MapView;
class FleetPanel;
class PairInspector;
class ChartPanel;
}  // namespace parallax::widgets

namespace parallax::app {

struct GuiOptions {
  AppConfig config;
  MissionOptions mission;
  double speed = 1.0;
  bool threaded = true;  // false: the worker lives on the GUI thread and tests step it
  // Each mission writes its outputs and mission.mcap into a folder of its own here (named by
  // its start time, scene and seed); empty: missions are not recorded.
  std::filesystem::path missions_dir;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(GuiOptions options, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Starts a mission on the scene chosen in the toolbar.
  void startMission();
  void stopMission();
  /// Shows a recorded mission instead of a live one: a timeline with play, pause and the speed
  /// control; the map, drones, pairs and log as they were at the timeline's moment.
  void openReplay(std::shared_ptr<const RecordedMission> replay);
  /// The replay's moment (simulated s); a seek back starts the log and chart over.
  void seekReplay(double t_s);
  void setReplayPlaying(bool playing);
  double replayTime() const { return replay_t_; }
  /// One tick of the replay's clock (its timer's work; tests call it): speed x 50 ms on.
  void advanceReplay();
  bool replayPlaying() const;
  MissionWorker* worker() const { return worker_.get(); }
  widgets::MapView* mapView() const { return map_view_; }
  widgets::FleetPanel* fleetPanel() const { return fleet_; }
  widgets::PairInspector* pairInspector() const { return inspector_; }
  widgets::ChartPanel* chartPanel() const { return chart_; }
  /// Alerts raised so far (collision risk, failed planning, low battery, lost link).
  QStringList alerts() const;
  const SnapshotPtr& lastSnapshot() const { return last_; }
  /// The folder the current mission is recorded in (empty: not recorded).
  const QString& recordingDir() const { return recording_dir_; }

 signals:
  void snapshotShown(double sim_time_s);

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  QString recording_dir_;
  void resetMissionViews();
  std::shared_ptr<const RecordedMission> replay_;
  QToolBar* replay_bar_ = nullptr;
  QSlider* timeline_ = nullptr;
  QAction* play_ = nullptr;
  QTimer* replay_timer_ = nullptr;
  double replay_t_ = 0.0;
  void showSnapshot(const SnapshotPtr& s);
  void toggleAllDrones();
  void sendPause(int drone, bool paused);
  template <class F>
  void toWorker(F&& f);

  GuiOptions options_;
  std::unique_ptr<MissionWorker> worker_;
  QThread thread_;
  widgets::MapView* map_view_ = nullptr;
  widgets::FleetPanel* fleet_ = nullptr;
  widgets::PairInspector* inspector_ = nullptr;
  widgets::ChartPanel* chart_ = nullptr;
  QListWidget* alerts_ = nullptr;
  void raiseAlerts(const mission::MissionSnapshot& s, std::size_t first_new_log_line);
  // What has been alerted per drone, so that a state raises one alert, not one per snapshot.
  struct DroneAlerts {
    bool low_battery = false;
    LinkStatus link = LinkStatus::kConnected;
  };
  std::map<int, DroneAlerts> drone_alerts_;
  QPlainTextEdit* log_ = nullptr;
  QComboBox* scene_ = nullptr;
  QSpinBox* drones_ = nullptr;
  QComboBox* speed_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* hold_ = nullptr;
  SnapshotPtr last_;
  std::size_t log_lines_ = 0;
};

}  // namespace parallax::app
