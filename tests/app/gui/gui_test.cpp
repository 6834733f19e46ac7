// GUI tests: run under Xvfb with the xcb platform (the map view needs an OpenGL context).
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>
#include <memory>
#include <set>

#include <QTemporaryDir>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/gui/main_window.h"
#include "app/recorded_mission.h"
#include "core/recording/mcap_reader.h"
#include "widgets/chart_panel.h"
#include "widgets/fleet_panel.h"
#include "widgets/map_view.h"
#include "widgets/pair_inspector.h"

namespace parallax::app {

// A main window on the industrial scene with a started mission that the test steps itself.
std::unique_ptr<MainWindow> startedWindow(double max_sim_time_s, int uavs = 1, std::filesystem::path missions_dir = {}) {
  GuiOptions options;
  options.missions_dir = std::move(missions_dir);
  options.mission.scene = "industrial";
  options.mission.max_sim_time_s = max_sim_time_s;
  options.mission.uavs = uavs;
  options.threaded = false;  // the test steps the simulated clock itself
  auto window = std::make_unique<MainWindow>(options);
  window->resize(1280, 800);
  window->show();
  window->startMission();
  return window;
}

class GuiTest : public QObject {
  Q_OBJECT
 private slots:
  void fleetPanelShowsTheSnapshotAndRequestsPause();
  void mapViewDrawsVoxelsInTheirHeightColour();
  void pausingADroneFromTheFleetPanelMakesItHover();
  void clickingAPairShowsItsFactorsAndTheChartGrows();
  void aRegionDrawnOnTheMapReachesTheDroneUntilCleared();
  void returnHomeAfterConfirmationLandsAtTheStart();
  void aFleetShowsEveryDroneItsCellsAndPausesOne();
  void aFlownPairShowsItsImagesCorrespondencesAndDepth();
  void aMissionStoppedByTheOperatorKeepsItsRecord();
  void aRecordedMissionReplaysAndSeeksBothWays();
};

void GuiTest::aRecordedMissionReplaysAndSeeksBothWays() {
  // A full-pipeline mission recorded by the app, watched at 20 s, stopped at 30 s.
  QTemporaryDir missions;
  GuiOptions options;
  options.mission.scene = "industrial";
  options.mission.max_sim_time_s = 600;
  options.mission.depth = mission::DepthSource::kPairs;
  options.mission.odometry = mission::OdometrySource::kVio;
  options.threaded = false;
  options.missions_dir = missions.path().toStdString();
  SnapshotPtr live_at_20;
  std::filesystem::path log;
  {
    MainWindow live(options);
    live.startMission();
    log = std::filesystem::path(live.recordingDir().toStdString()) / "mission.mcap";
    live.worker()->step(20.0);
    live_at_20 = live.lastSnapshot();
    live.worker()->step(10.0);
    live.stopMission();
  }
  const auto replay = RecordedMission::load(log);
  QVERIFY(replay->report().complete);
  QVERIFY2(replay->endTime() >= 29.9, qPrintable(QString("the log ends at %1 s").arg(replay->endTime())));

  MainWindow window(GuiOptions{});
  window.resize(1280, 800);
  window.show();
  window.openReplay(replay);
  window.seekReplay(20.0);
  const SnapshotPtr at_20 = window.lastSnapshot();
  QCOMPARE(at_20->sim_time_s, 20.0);
  // The drone where it was (poses at 25 Hz: within one period of flight), the map and the log.
  const double moved = (at_20->drones[0].T_W_B.translation() - live_at_20->drones[0].T_W_B.translation()).norm();
  QVERIFY2(moved < 0.05, qPrintable(QString("the replayed drone is %1 m from where it flew").arg(moved)));
  QVERIFY2(at_20->occupiedVoxels().size() > live_at_20->occupiedVoxels().size() / 2, "the map at 20 s is missing");  // recorded every 10 s
  QVERIFY(!at_20->frontiers.empty());
  QCOMPARE(at_20->drones[0].phase, live_at_20->drones[0].phase);
  QVERIFY(at_20->log.size() <= live_at_20->log.size() && at_20->log.size() + 3 >= live_at_20->log.size());
  // Back to 5 s: the log and the chart start over from there.
  const int samples_at_20 = window.chartPanel()->sampleCount();
  window.seekReplay(5.0);
  QCOMPARE(window.lastSnapshot()->sim_time_s, 5.0);
  QVERIFY(window.chartPanel()->sampleCount() < samples_at_20);
  for (const std::string& line : window.lastSnapshot()->log) QVERIFY2(line.find("[  2") == std::string::npos, line.c_str());
  // Playing moves the timeline on by the speed: ten ticks of 50 ms at x1.
  window.setReplayPlaying(true);
  QVERIFY(window.replayPlaying());
  for (int i = 0; i < 10; ++i) window.advanceReplay();
  QCOMPARE(window.replayTime(), 5.5);
  window.setReplayPlaying(false);
  QVERIFY(!window.replayPlaying());
  // A recorded pair in the inspector: its two views from the log and its depth.
  window.seekReplay(30.0);
  widgets::PairInspector* inspector = window.pairInspector();
  int index = -1;
  const SnapshotPtr s = window.lastSnapshot();
  for (int i = 0; i < static_cast<int>(s->flown_pairs.size()); ++i)
    if (s->flown_pairs[i]->depth_ok && s->flown_pairs[i]->surface_points > 100) index = i;
  QVERIFY2(index >= 0, "no recorded pair with depth");
  inspector->selectFlown(index);
  const QImage picture = inspector->flownPicture();
  QVERIFY(!picture.isNull());
  int coloured = 0;
  for (int y = 0; y < picture.height(); ++y)
    for (int x = 0; x < picture.width(); ++x) coloured += picture.pixelColor(x, y).saturation() > 150 ? 1 : 0;
  QVERIFY2(coloured > 500, qPrintable(QString("coloured pixels: %1").arg(coloured)));
}

void GuiTest::aMissionStoppedByTheOperatorKeepsItsRecord() {
  QTemporaryDir missions;
  QVERIFY(missions.isValid());
  const auto owned = startedWindow(600, 1, missions.path().toStdString());
  MainWindow& window = *owned;
  QVERIFY2(!window.recordingDir().isEmpty(), "the mission is not recorded");
  const std::filesystem::path dir = window.recordingDir().toStdString();
  QCOMPARE(QString::fromStdString(dir.parent_path().string()), missions.path());
  window.worker()->step(20.0);
  QVERIFY(std::filesystem::exists(dir / "mission.mcap"));
  QVERIFY(!std::filesystem::exists(dir / "summary.json"));
  window.stopMission();  // the operator ends it early: everything so far is written
  std::ifstream f(dir / "summary.json");
  QVERIFY2(f.good(), "no summary after the operator stopped the mission");
  const nlohmann::json summary = nlohmann::json::parse(f);
  QCOMPARE(QString::fromStdString(summary.at("end_reason").get<std::string>()), QString("interrupted"));
  QVERIFY(std::filesystem::exists(dir / "groundtruth.tum"));
  recording::McapReader reader(dir / "mission.mcap");
  std::size_t poses = 0;
  const recording::McapReadReport report = reader.read([&](const recording::McapMessage& m) { poses += m.channel->topic == "/uav0/pose/truth"; });
  QVERIFY2(report.complete, qPrintable(QString::fromStdString(report.stopped_because)));
  QVERIFY2(poses >= 400, qPrintable(QString("%1 true poses in 20 s").arg(poses)));  // 25 Hz
}

void GuiTest::fleetPanelShowsTheSnapshotAndRequestsPause() {
  widgets::FleetPanel panel;
  mission::MissionSnapshot s;
  mission::DroneSnapshot d;
  d.id = 0;
  d.phase = mission::AgentPhase::kExploring;
  d.task = "to the first viewpoint";
  d.velocity_W = Vec3(0.3, 0.4, 0.0);
  d.height_m = 1.2;
  d.battery_percent = 87;
  d.odometry = "vio: degraded";
  s.drones.push_back(d);
  panel.showSnapshot(s);
  QCOMPARE(panel.cellText(0, widgets::FleetPanel::kPose), QString("vio: degraded"));
  QCOMPARE(panel.cellText(0, widgets::FleetPanel::kPhase), QString("exploring"));
  QCOMPARE(panel.cellText(0, widgets::FleetPanel::kSpeed), QString("0.50 m/s"));
  QCOMPARE(panel.cellText(0, widgets::FleetPanel::kBattery), QString("87 %"));
  QSignalSpy spy(&panel, &widgets::FleetPanel::pauseRequested);
  panel.findChild<QPushButton*>("pause")->click();
  QCOMPARE(spy.count(), 1);
  QCOMPARE(spy.at(0).at(0).toInt(), 0);
  QCOMPARE(spy.at(0).at(1).toBool(), true);
  s.drones[0].paused = true;
  panel.showSnapshot(s);
  QCOMPARE(panel.cellText(0, widgets::FleetPanel::kPhase), QString("paused"));
}

void GuiTest::mapViewDrawsVoxelsInTheirHeightColour() {
  // A 4 x 4 m floor of voxels at the bottom of a 3 m box, seen from the top.
  auto s = std::make_shared<mission::MissionSnapshot>();
  s->box_min = Vec3(0, 0, 0);
  s->box_max = Vec3(4, 4, 3);
  s->voxel_size_m = 0.1;
  std::vector<Vec3> floor;
  for (double x = 0.05; x < 4; x += 0.1)
    for (double y = 0.05; y < 4; y += 0.1) floor.emplace_back(x, y, 0.05);
  s->occupied = std::make_shared<const std::vector<Vec3>>(std::move(floor));
  widgets::MapView view;
  view.resize(400, 300);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  view.showSnapshot(s);
  view.topView();
  const QImage image = view.grabFramebuffer();
  QVERIFY(!image.isNull());
  const QColor expected = [] {
    const QVector3D c = widgets::MapView::heightColour(0.05, 0.0, 3.0);
    return QColor::fromRgbF(c.x(), c.y(), c.z());
  }();
  const QColor background = QColor::fromRgbF(widgets::MapView::kBackground[0], widgets::MapView::kBackground[1],
                                             widgets::MapView::kBackground[2]);
  int lit = 0, voxel_hue = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (std::abs(c.red() - background.red()) + std::abs(c.green() - background.green()) + std::abs(c.blue() - background.blue()) < 12) continue;
      ++lit;
      if (c.hsvSaturation() > 100 && std::abs(c.hsvHue() - expected.hsvHue()) <= 8) ++voxel_hue;
    }
  }
  // The floor fills much of the view from above, in the floor's colour (shading changes only
  // the brightness).
  QVERIFY2(lit > image.width() * image.height() / 5, qPrintable(QString("lit pixels: %1").arg(lit)));
  QVERIFY2(voxel_hue > lit / 2, qPrintable(QString("floor-coloured pixels: %1 of %2").arg(voxel_hue).arg(lit)));
}

void GuiTest::pausingADroneFromTheFleetPanelMakesItHover() {
  const auto owned = startedWindow(120);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  MissionWorker* worker = window.worker();
  QVERIFY(worker);
  // Fly until the drone is under way.
  for (int i = 0; i < 200 && !(window.lastSnapshot() && window.lastSnapshot()->drones[0].velocity_W.norm() > 0.15); ++i)
    worker->step(0.5);
  QVERIFY2(window.lastSnapshot()->drones[0].velocity_W.norm() > 0.15, "the drone never got going");
  window.fleetPanel()->findChild<QPushButton*>("pause")->click();
  QVERIFY(window.lastSnapshot()->drones[0].paused);
  QCOMPARE(window.fleetPanel()->cellText(0, widgets::FleetPanel::kPhase), QString("paused"));
  worker->step(3.0);  // braking, then hovering
  const mission::DroneSnapshot hovering = window.lastSnapshot()->drones[0];
  QVERIFY2(hovering.velocity_W.norm() < 0.1, qPrintable(QString("speed %1 m/s").arg(hovering.velocity_W.norm())));
  worker->step(2.0);
  const Vec3 drift = window.lastSnapshot()->drones[0].T_W_B.translation() - hovering.T_W_B.translation();
  QVERIFY2(drift.norm() < 0.1, qPrintable(QString("drifted %1 m while paused").arg(drift.norm())));
  window.fleetPanel()->findChild<QPushButton*>("resume")->click();
  QVERIFY(!window.lastSnapshot()->drones[0].paused);
  double moved = 0.0;
  for (int i = 0; i < 40 && moved < 0.3; ++i) {
    worker->step(0.5);
    moved = (window.lastSnapshot()->drones[0].T_W_B.translation() - hovering.T_W_B.translation()).norm();
  }
  QVERIFY2(moved >= 0.3, "the drone did not carry on after Resume");
}

void GuiTest::clickingAPairShowsItsFactorsAndTheChartGrows() {
  const auto owned = startedWindow(60);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  for (int i = 0; i < 30; ++i) window.worker()->step(1.0);
  const SnapshotPtr s = window.lastSnapshot();
  QVERIFY(s && !s->pairs.empty());
  QVERIFY2(window.chartPanel()->sampleCount() >= 10, "one chart sample per simulated second");
  const mission::PairSnapshot& pair = s->pairs.front();
  const auto pixel = window.mapView()->toScreen(0.5 * (pair.pair.first.position + pair.pair.second.position));
  QVERIFY(pixel);
  QTest::mouseClick(window.mapView(), Qt::LeftButton, {}, pixel->toPoint());
  const QString text = window.pairInspector()->text();
  QVERIFY2(text.contains("score h = "), qPrintable(text));
  QVERIFY2(text.contains("w4 = "), qPrintable(text));
  // The pair under the click (nearest segment) is a real pair of the snapshot.
  bool matches = false;
  for (const auto& p : s->pairs) matches |= text.startsWith(QString("frontier %1,").arg(p.frontier_id));
  QVERIFY2(matches, qPrintable(text));
}

void GuiTest::aRegionDrawnOnTheMapReachesTheDroneUntilCleared() {
  const auto owned = startedWindow(200);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  for (int i = 0; i < 20; ++i) window.worker()->step(1.0);
  widgets::MapView* view = window.mapView();
  view->topView();
  // Shift + drag from (0, 1.5) to (2.5, 6) on the ground: north of the start, where the drone
  // would not go next on its own (its tour heads east, to x > 3.5).
  const auto a = view->toScreen(Vec3(0.0, 1.5, 0.0)), b = view->toScreen(Vec3(2.5, 6.0, 0.0));
  QVERIFY(a && b);
  QTest::mousePress(view, Qt::LeftButton, Qt::ShiftModifier, a->toPoint());
  QTest::mouseRelease(view, Qt::LeftButton, Qt::ShiftModifier, b->toPoint());
  const mission::DroneSnapshot d = window.lastSnapshot()->drones[0];
  QVERIFY2(d.has_region, "the drawn region did not reach the drone");
  QVERIFY(std::abs(d.region_min.x() - 0.0) < 0.2 && std::abs(d.region_max.y() - 6.0) < 0.2);
  window.worker()->step(0.5);
  bool logged = false;
  for (const auto& line : window.lastSnapshot()->log) logged |= line.find("region x -0.0..2.5, y 1.5..6.0 assigned") != std::string::npos ||
                                                          line.find("region x 0.0..2.5, y 1.5..6.0 assigned") != std::string::npos;
  QVERIFY2(logged, "the drone's log does not record the region");
  window.fleetPanel()->findChild<QPushButton*>("clear_region")->click();
  QVERIFY(!window.lastSnapshot()->drones[0].has_region);
}

void GuiTest::returnHomeAfterConfirmationLandsAtTheStart() {
  const auto owned = startedWindow(300);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  for (int i = 0; i < 30; ++i) window.worker()->step(1.0);
  QString asked;
  window.fleetPanel()->confirm = [&](const QString& q) {
    asked = q;
    return false;  // the operator says no: nothing happens
  };
  window.fleetPanel()->findChild<QPushButton*>("return_home")->click();
  QVERIFY(asked.contains("fly back"));
  QCOMPARE(window.lastSnapshot()->drones[0].phase, mission::AgentPhase::kExploring);
  window.fleetPanel()->confirm = [](const QString&) { return true; };
  window.fleetPanel()->findChild<QPushButton*>("return_home")->click();
  QCOMPARE(window.lastSnapshot()->drones[0].phase, mission::AgentPhase::kReturning);
  for (int i = 0; i < 120 && !window.lastSnapshot()->finished; ++i) window.worker()->step(1.0);
  const mission::DroneSnapshot d = window.lastSnapshot()->drones[0];
  QCOMPARE(d.phase, mission::AgentPhase::kDone);
  // Landed where it took off (the first point of its track).
  QVERIFY(!d.track.empty());
  QVERIFY2((d.T_W_B.translation() - d.track.front()).norm() < 0.3, "landed away from the start");
}

void GuiTest::aFleetShowsEveryDroneItsCellsAndPausesOne() {
  const auto owned = startedWindow(120, 3);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  for (int i = 0; i < 40; ++i) {
    window.worker()->step(1.0);
    window.mapView()->repaint();  // paint now (uploads what changed), as the 30 Hz timer would
  }
  // Three drones' depth grows the map every few seconds: most uploads write the changed slots only.
  const widgets::VoxelBufferStats& gpu = window.mapView()->voxelBufferStats();
  QVERIFY2(gpu.partial_writes > gpu.reallocations,
           qPrintable(QString("voxel buffer: %1 partial writes, %2 reallocations").arg(gpu.partial_writes).arg(gpu.reallocations)));
  const SnapshotPtr s = window.lastSnapshot();
  QCOMPARE(static_cast<int>(s->drones.size()), 3);
  for (int row = 0; row < 3; ++row) QVERIFY(!window.fleetPanel()->cellText(row, widgets::FleetPanel::kPhase).isEmpty());
  std::set<int> owners;
  for (const auto& c : s->hgrid_cells)
    if (c.drone >= 0) owners.insert(c.drone);
  QVERIFY2(owners.size() >= 2, "the base node's cells are shown per drone");
  QCOMPARE(window.chartPanel()->droneSeries(), 3);
  double sum = 0.0;
  for (const auto& d : s->drones) sum += d.explored_m3;
  QVERIFY2(sum > 0.5 * s->known_volume_m3 && sum <= s->known_volume_m3 + 1e-6,
           qPrintable(QString("per-drone explored %1 m3 of %2 m3 known").arg(sum).arg(s->known_volume_m3)));
  // Drone 2 selected in the fleet panel, then Pause: only drone 2 holds.
  window.fleetPanel()->findChild<QTableWidget*>()->selectRow(2);
  QCOMPARE(window.fleetPanel()->selectedDrone(), 2);
  window.fleetPanel()->findChild<QPushButton*>("pause")->click();
  window.worker()->step(3.0);
  const SnapshotPtr p = window.lastSnapshot();
  QVERIFY(p->drones[2].paused && !p->drones[0].paused && !p->drones[1].paused);
  QVERIFY2(p->drones[2].velocity_W.norm() < 0.1, "the paused drone hovers");
}

void GuiTest::aFlownPairShowsItsImagesCorrespondencesAndDepth() {
  const auto owned = startedWindow(120);
  MainWindow& window = *owned;
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  widgets::PairInspector* inspector = window.pairInspector();
  // The take-off pair and the look-around's come first; then the viewpoint pairs.
  auto viewpointPair = [&] {
    const SnapshotPtr s = window.lastSnapshot();
    int index = -1;
    for (int i = 0; s && i < static_cast<int>(s->flown_pairs.size()); ++i)
      if (s->flown_pairs[i]->frontier_id >= 0 && s->flown_pairs[i]->depth_ok) index = i;
    return index;
  };
  for (int i = 0; i < 120 && viewpointPair() < 0; ++i) window.worker()->step(1.0);
  const int index = viewpointPair();
  QVERIFY2(index >= 0, "a viewpoint pair was flown and its depth came back");
  const SnapshotPtr s = window.lastSnapshot();
  QVERIFY(inspector->flownCount() >= 3);
  inspector->selectFlown(index);  // the test's worker runs on this thread: the images are back at once
  const QString text = inspector->flownText();
  QVERIFY2(text.contains("points into the map"), qPrintable(text));
  QVERIFY2(text.contains(QString("frontier %1").arg(s->flown_pairs[index]->frontier_id)), qPrintable(text));
  const QImage picture = inspector->flownPicture();
  QVERIFY(!picture.isNull());
  int green = 0, coloured = 0;
  for (int y = 0; y < picture.height(); ++y) {
    for (int x = 0; x < picture.width(); ++x) {
      const QColor c = picture.pixelColor(x, y);
      green += c == QColor(80, 255, 120) ? 1 : 0;
      coloured += c.saturation() > 150 ? 1 : 0;
    }
  }
  QVERIFY2(green > 100, qPrintable(QString("correspondence pixels: %1").arg(green)));
  QVERIFY2(coloured > picture.width() * picture.height() / 10, "the depth image is drawn");
}

}  // namespace parallax::app

QTEST_MAIN(parallax::app::GuiTest)
#include "gui_test.moc"
