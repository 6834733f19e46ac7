#include "app/gui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QSettings>
#include <QSignalBlocker>
#include <QSlider>
#include <QTimer>
#include <QShortcut>
#include <QSpinBox>
#include <QStatusBar>
#include <QToolBar>

#include <QListWidget>

#include "widgets/chart_panel.h"
#include "widgets/fleet_panel.h"
#include "widgets/pair_inspector.h"
#include "widgets/map_view.h"
#include "widgets/qt_text.h"

#include <cmath>

namespace parallax::app {

namespace {
constexpr double kSpeeds[] = {1.0, 2.0, 5.0, 10.0};
constexpr int kReplayTickMs = 50;        // wall period of the replay's clock
constexpr double kTimelineStepS = 0.1;   // the timeline slider's resolution
}

MainWindow::MainWindow(GuiOptions options, QWidget* parent) : QMainWindow(parent), options_(std::move(options)) {
  setWindowTitle(tr("Parallax — perception-aware exploration"));
  map_view_ = new widgets::MapView(this);
  setCentralWidget(map_view_);

  // Every panel is a dock the operator can move, close and reopen from the View menu.
  std::vector<QDockWidget*> docks;
  auto dock = [&](const QString& title, const char* name, QWidget* content, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);  // the key of its saved place (QSettings)
    d->setWidget(content);
    addDockWidget(area, d);
    docks.push_back(d);
    return d;
  };
  fleet_ = new widgets::FleetPanel(this);
  dock(tr("Fleet"), "fleet_dock", fleet_, Qt::RightDockWidgetArea);
  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  QDockWidget* log_dock = dock(tr("Mission log"), "log_dock", log_, Qt::BottomDockWidgetArea);
  inspector_ = new widgets::PairInspector(this);
  dock(tr("Viewpoint pair"), "pair_dock", inspector_, Qt::RightDockWidgetArea);
  connect(map_view_, &widgets::MapView::pairPicked, inspector_, &widgets::PairInspector::showPair);
  connect(inspector_, &widgets::PairInspector::flownPairRequested, this,
          [this](std::shared_ptr<const mission::FlownPair> pair) {
            if (replay_) {  // the views as the estimator saw them, from the log
              auto [reference, other] = replay_->pairViews(*pair);
              inspector_->showFlownImages({pair, toQImage(reference), toQImage(other), {}});
              return;
            }
            toWorker([pair](MissionWorker& w) { w.renderFlownPair(pair); });
          });
  chart_ = new widgets::ChartPanel(this);
  dock(tr("Explored"), "chart_dock", chart_, Qt::RightDockWidgetArea);
  alerts_ = new QListWidget(this);
  QDockWidget* alert_dock = dock(tr("Alerts"), "alert_dock", alerts_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(log_dock, alert_dock);
  log_dock->raise();

  auto* bar = addToolBar(tr("Mission"));
  bar->setObjectName("mission_toolbar");
  scene_ = new QComboBox(this);
  scene_->addItems({"industrial", "warehouse", "pillars"});
  if (scene_->findText(QString::fromStdString(options_.mission.scene)) < 0) scene_->addItem(QString::fromStdString(options_.mission.scene));
  scene_->setCurrentText(QString::fromStdString(options_.mission.scene));
  bar->addWidget(new QLabel(tr(" Scene "), this));
  bar->addWidget(scene_);
  drones_ = new QSpinBox(this);
  drones_->setRange(1, 3);  // the built-in scenes have three start poses
  drones_->setValue(options_.mission.uavs);
  drones_->setToolTip(tr("Drones in the next mission (several: the base node shares the work)"));
  bar->addWidget(new QLabel(tr(" Drones "), this));
  bar->addWidget(drones_);
  QAction* start = bar->addAction(tr("Start"), this, &MainWindow::startMission);
  start->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  hold_ = bar->addAction(tr("Hold time"));
  hold_->setCheckable(true);
  connect(hold_, &QAction::toggled, this, [this](bool hold) { toWorker([hold](MissionWorker& w) { w.setRunning(!hold); }); });
  bar->addAction(tr("Stop"), this, &MainWindow::stopMission);
  speed_ = new QComboBox(this);
  for (double s : kSpeeds) speed_->addItem(QString("x%1").arg(s), s);
  bar->addWidget(new QLabel(tr(" Speed "), this));
  bar->addWidget(speed_);
  connect(speed_, &QComboBox::currentIndexChanged, this, [this] {
    const double s = speed_->currentData().toDouble();
    toWorker([s](MissionWorker& w) { w.setSpeed(s); });
  });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  const std::pair<const char*, widgets::MapLayer> layers[] = {{"Voxels", widgets::MapLayer::kVoxels},
                                                              {"Frontiers", widgets::MapLayer::kFrontiers},
                                                              {"Viewpoint pairs", widgets::MapLayer::kPairs},
                                                              {"Trajectories", widgets::MapLayer::kTrajectories},
                                                              {"Exploration box", widgets::MapLayer::kBox},
                                                              {"HGrid cells", widgets::MapLayer::kHGrid}};
  for (const auto& [name, layer] : layers) {
    QAction* a = view->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(true);
    connect(a, &QAction::toggled, this, [this, layer = layer](bool on) { map_view_->setLayerVisible(layer, on); });
  }
  view->addSeparator();
  view->addAction(tr("Top view"), QKeySequence(Qt::Key_T), map_view_, &widgets::MapView::topView);
  for (QDockWidget* d : docks) view->addAction(d->toggleViewAction());

  status_ = new QLabel(tr("No mission"), this);
  statusBar()->addWidget(status_, 1);

  auto* space = new QShortcut(QKeySequence(Qt::Key_Space), this);
  space->setContext(Qt::ApplicationShortcut);
  connect(space, &QShortcut::activated, this, &MainWindow::toggleAllDrones);
  connect(fleet_, &widgets::FleetPanel::pauseRequested, this, &MainWindow::sendPause);
  connect(map_view_, &widgets::MapView::regionDrawn, this, [this](double x0, double y0, double x1, double y1) {
    const int drone = fleet_->selectedDrone();
    if (drone < 0) {
      statusBar()->showMessage(tr("Select a drone in the fleet panel, then Shift + drag its region"), 5000);
      return;
    }
    const planning::GroundRegion region{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
    toWorker([drone, region](MissionWorker& w) { w.setRegion(drone, region); });
  });
  connect(fleet_, &widgets::FleetPanel::returnHomeRequested, this,
          [this](int drone) { toWorker([drone](MissionWorker& w) { w.returnHome(drone); }); });
  connect(fleet_, &widgets::FleetPanel::landRequested, this,
          [this](int drone) { toWorker([drone](MissionWorker& w) { w.landNow(drone); }); });
  connect(fleet_, &widgets::FleetPanel::clearRegionRequested, this,
          [this](int drone) { toWorker([drone](MissionWorker& w) { w.setRegion(drone, std::nullopt); }); });

  QSettings settings;
  restoreGeometry(settings.value("main_window/geometry").toByteArray());
  restoreState(settings.value("main_window/state").toByteArray());
  const int speed_index = speed_->findData(options_.speed);
  speed_->setCurrentIndex(speed_index >= 0 ? speed_index : settings.value("main_window/speed_index", 0).toInt());
  resize(settings.contains("main_window/geometry") ? size() : QSize(1280, 800));
}

MainWindow::~MainWindow() { stopMission(); }

template <class F>
void MainWindow::toWorker(F&& f) {
  MissionWorker* w = worker_.get();
  if (!w) return;
  if (options_.threaded) {
    QMetaObject::invokeMethod(w, [w, f = std::forward<F>(f)] { f(*w); }, Qt::QueuedConnection);
  } else {
    f(*w);
  }
}

void MainWindow::resetMissionViews() {
  log_->clear();
  log_lines_ = 0;
  alerts_->clear();
  chart_->clear();
  drone_alerts_.clear();
}

void MainWindow::openReplay(std::shared_ptr<const RecordedMission> replay) {
  stopMission();
  replay_ = std::move(replay);
  if (!replay_bar_) {
    replay_bar_ = addToolBar(tr("Replay"));
    replay_bar_->setObjectName("replay_toolbar");
    play_ = replay_bar_->addAction(tr("Play"));
    play_->setCheckable(true);
    play_->setShortcut(QKeySequence(Qt::Key_P));
    connect(play_, &QAction::toggled, this, &MainWindow::setReplayPlaying);
    timeline_ = new QSlider(Qt::Horizontal, this);
    timeline_->setObjectName("timeline");
    timeline_->setMinimumWidth(400);
    replay_bar_->addWidget(timeline_);
    connect(timeline_, &QSlider::sliderMoved, this, [this](int v) { seekReplay(v * kTimelineStepS); });
    replay_timer_ = new QTimer(this);
    connect(replay_timer_, &QTimer::timeout, this, &MainWindow::advanceReplay);
  }
  timeline_->setRange(static_cast<int>(replay_->startTime() / kTimelineStepS), static_cast<int>(std::ceil(replay_->endTime() / kTimelineStepS)));
  const auto& meta = replay_->metadata();
  auto value = [&](const char* key) { const auto it = meta.find(key); return it == meta.end() ? QString("?") : QString::fromStdString(it->second); };
  setWindowTitle(tr("Parallax — replay of %1, seed %2").arg(value("scene"), value("seed")));
  replay_t_ = replay_->startTime();
  seekReplay(replay_->startTime());
}

void MainWindow::seekReplay(double t_s) {
  if (!replay_) return;
  const double t = std::clamp(t_s, replay_->startTime(), replay_->endTime());
  // A jump (back, or forward past what play would show) rebuilds the log and the chart.
  resetMissionViews();
  for (const auto& [time, known] : replay_->knownVolumeUntil(t)) chart_->addSample(time, known, {});
  replay_t_ = t;
  showSnapshot(replay_->snapshotAt(t));
}

void MainWindow::setReplayPlaying(bool playing) {
  if (!replay_timer_) return;
  if (playing) {
    replay_timer_->start(kReplayTickMs);
  } else {
    replay_timer_->stop();
  }
  if (play_->isChecked() != playing) play_->setChecked(playing);
}

bool MainWindow::replayPlaying() const { return replay_timer_ && replay_timer_->isActive(); }

void MainWindow::advanceReplay() {
  if (!replay_) return;
  replay_t_ = std::min(replay_->endTime(), replay_t_ + speed_->currentData().toDouble() * kReplayTickMs / 1000.0);
  showSnapshot(replay_->snapshotAt(replay_t_));
  if (replay_t_ >= replay_->endTime()) setReplayPlaying(false);
}

void MainWindow::startMission() {
  stopMission();
  if (replay_) {
    setReplayPlaying(false);
    replay_.reset();
    replay_bar_->hide();
  }
  MissionOptions mission = options_.mission;
  mission.scene = scene_->currentText().toStdString();
  mission.uavs = drones_->value();
  worker_ = std::make_unique<MissionWorker>(options_.config, mission, options_.missions_dir);
  worker_->setSpeed(speed_->currentData().toDouble());
  connect(worker_.get(), &MissionWorker::snapshotReady, this, &MainWindow::showSnapshot);
  connect(worker_.get(), &MissionWorker::flownPairRendered, inspector_, &widgets::PairInspector::showFlownImages);
  connect(worker_.get(), &MissionWorker::failed, this, [this](const QString& m) { statusBar()->showMessage(m); log_->appendPlainText("error: " + m); });
  connect(worker_.get(), &MissionWorker::finished, this, [this] { statusBar()->showMessage(tr("Mission over"), 10000); });
  connect(worker_.get(), &MissionWorker::recording, this, [this](const QString& dir) {
    recording_dir_ = dir;
    log_->appendPlainText(tr("recording to %1").arg(dir));
  });
  resetMissionViews();
  hold_->setChecked(false);
  if (options_.threaded) {
    worker_->moveToThread(&thread_);
    thread_.start();
    QMetaObject::invokeMethod(worker_.get(), [w = worker_.get()] { w->start(); }, Qt::QueuedConnection);
  } else {
    worker_->start(true);
  }
}

void MainWindow::stopMission() {
  if (!worker_) return;
  if (options_.threaded && thread_.isRunning()) {
    // The worker (and the mission it owns) is destroyed on its own thread.
    MissionWorker* w = worker_.release();
    QMetaObject::invokeMethod(w, [w] { w->stop(); delete w; }, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
  } else {
    worker_.reset();
  }
}

void MainWindow::sendPause(int drone, bool paused) {
  toWorker([drone, paused](MissionWorker& w) { w.setPaused(drone, paused); });
}

void MainWindow::toggleAllDrones() {
  if (!last_) return;
  const bool any_flying = std::any_of(last_->drones.begin(), last_->drones.end(), [](const auto& d) { return !d.paused; });
  for (const auto& d : last_->drones) sendPause(d.id, any_flying);
}

void MainWindow::showSnapshot(const SnapshotPtr& s) {
  last_ = s;
  map_view_->showSnapshot(s);
  fleet_->showSnapshot(*s);
  inspector_->showFlownPairs(s->flown_pairs);
  std::vector<double> per_drone;
  for (const auto& d : s->drones) per_drone.push_back(d.explored_m3);
  chart_->addSample(s->sim_time_s, s->known_volume_m3, per_drone);
  raiseAlerts(*s, log_lines_);
  for (; log_lines_ < s->log.size(); ++log_lines_) log_->appendPlainText(QString::fromStdString(s->log[log_lines_]));
  status_->setText(tr("t = %1 s   explored %2 %   known %3 m³   frontiers %4%5")
                       .arg(s->sim_time_s, 0, 'f', 1)
                       .arg(100.0 * s->explored_fraction, 0, 'f', 1)
                       .arg(s->known_volume_m3, 0, 'f', 1)
                       .arg(s->frontiers.size())
                       .arg(s->finished ? tr("   (mission over)") : QString()));
  if (replay_ && timeline_ && !timeline_->isSliderDown()) {
    const QSignalBlocker quiet(timeline_);
    timeline_->setValue(static_cast<int>(std::lround(s->sim_time_s / kTimelineStepS)));
  }
  emit snapshotShown(s->sim_time_s);
}

QStringList MainWindow::alerts() const {
  QStringList out;
  for (int i = 0; i < alerts_->count(); ++i) out << alerts_->item(i)->text();
  return out;
}

void MainWindow::raiseAlerts(const mission::MissionSnapshot& s, std::size_t first_new_log_line) {
  // The mission log is the source of truth; these are the lines an operator must not miss.
  static const char* kAlertWords[] = {"safety", "collision", "crashed", "no reachable", "no way", "lost", "failed"};
  for (std::size_t i = first_new_log_line; i < s.log.size(); ++i) {
    const QString line = QString::fromStdString(s.log[i]);
    for (const char* word : kAlertWords) {
      if (line.contains(QLatin1String(word))) {
        alerts_->insertItem(0, line);
        break;
      }
    }
  }
  constexpr double kLowBatteryPercent = 20.0;
  for (const auto& d : s.drones) {
    DroneAlerts& alerted = drone_alerts_[d.id];
    if (!alerted.low_battery && d.battery_percent > 0.0 && d.battery_percent < kLowBatteryPercent) {
      alerts_->insertItem(0, tr("[%1 s] drone %2: battery low (%3 %)").arg(s.sim_time_s, 0, 'f', 1).arg(d.id).arg(d.battery_percent, 0, 'f', 0));
      alerted.low_battery = true;
    }
    if (d.link != alerted.link) {  // on each change of the link state
      alerts_->insertItem(0, tr("[%1 s] drone %2: link %3").arg(s.sim_time_s, 0, 'f', 1).arg(d.id).arg(widgets::qText(linkStatusName(d.link))));
      alerted.link = d.link;
    }
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  QSettings settings;
  settings.setValue("main_window/geometry", saveGeometry());
  settings.setValue("main_window/state", saveState());
  settings.setValue("main_window/speed_index", speed_->currentIndex());
  stopMission();
  e->accept();
}

}  // namespace parallax::app
