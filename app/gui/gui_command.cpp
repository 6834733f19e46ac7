#include "app/gui/gui_command.h"

#include <QApplication>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <memory>

#include "app/app_context.h"
#include "app/gui/latency_probe.h"
#include "app/gui/main_window.h"
#include "app/recorded_mission.h"
#include "widgets/map_view.h"

namespace parallax::app {

namespace {

struct GuiCommandOptions {
  ConfigOptions config;
  MissionOptions mission;
  double speed = 1.0;
  bool start = true;
  std::string screenshot;
  double screenshot_at_s = 60.0;
  double quit_at_s = 0.0;  // > 0: quit when the mission reaches this time
  bool report_latency = false;
  std::string missions_dir;  // empty: the user's data folder (QStandardPaths::AppDataLocation)/missions
  bool record = true;
};

// Before the QApplication: the map view's OpenGL 3.3 core context, and the names QSettings and
// QStandardPaths file things under.
void prepareQt() {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication::setOrganizationName("Parallax");
  QApplication::setApplicationName("Parallax");
}

int runGui(int argc, char** argv, const GuiCommandOptions& opts) {
  prepareQt();
  QApplication qt(argc, argv);
  GuiOptions options;
  options.config = readParams<AppConfig>(opts.config.load());
  options.mission = opts.mission;
  options.speed = opts.speed;
  if (opts.record) {
    options.missions_dir = opts.missions_dir.empty()
                               ? std::filesystem::path(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString()) / "missions"
                               : std::filesystem::path(opts.missions_dir);
  }
  MainWindow window(options);
  window.show();
  if (opts.start || !opts.screenshot.empty()) window.startMission();
  int status = 0;
  LatencyProbe probe;
  if (opts.report_latency) probe.start();
  if (opts.quit_at_s > 0.0) {
    QObject::connect(&window, &MainWindow::snapshotShown, &window, [&](double t) {
      if (t >= opts.quit_at_s || (window.lastSnapshot() && window.lastSnapshot()->finished)) QApplication::quit();
    });
  }
  if (!opts.screenshot.empty()) {
    // Saves the whole window once the mission reaches the requested time, then quits.
    QObject::connect(&window, &MainWindow::snapshotShown, &window, [&](double t) {
      if (t < opts.screenshot_at_s && !(window.lastSnapshot() && window.lastSnapshot()->finished)) return;
      window.mapView()->update();
      QApplication::processEvents();
      if (!window.grab().save(QString::fromStdString(opts.screenshot))) {
        std::fprintf(stderr, "parallax: error: cannot write %s\n", opts.screenshot.c_str());
        status = 1;
      }
      QApplication::quit();
    });
  }
  const int rc = QApplication::exec();
  if (opts.report_latency) {
    std::printf("GUI event loop lateness over %zu ticks of %d ms: median %.1f ms, p99 %.1f ms, max %.1f ms\n",
                probe.samples(), LatencyProbe::kPeriodMs, probe.quantile(0.5), probe.quantile(0.99), probe.quantile(1.0));
  }
  return status != 0 ? status : rc;
}

}  // namespace

void addGuiCommand(CLI::App& app, int argc, char** argv, int* exit_code) {
  auto opts = std::make_shared<GuiCommandOptions>();
  CLI::App* cmd = app.add_subcommand("gui", "Open the desktop app on the built-in simulator");
  addMissionOptions(*cmd, opts->mission);
  cmd->add_option("--speed", opts->speed, "Simulation speed: 1, 2, 5 or 10")->check(CLI::IsMember({1.0, 2.0, 5.0, 10.0}));
  cmd->add_flag("!--no-start", opts->start, "Open without starting a mission");
  cmd->add_option("--screenshot", opts->screenshot, "Save a screenshot of the window to this PNG and quit");
  cmd->add_option("--screenshot-at", opts->screenshot_at_s, "Simulated time of the screenshot (s)")
      ->capture_default_str()->check(positiveFiniteNumber());
  cmd->add_option("--quit-at", opts->quit_at_s, "Quit when the mission reaches this simulated time (s)")
      ->check(positiveFiniteNumber());
  cmd->add_option("--missions-dir", opts->missions_dir,
                  "Each mission is recorded (outputs and mission.mcap) in a new folder here (default: ~/.local/share/Parallax/missions)");
  cmd->add_flag("!--no-record", opts->record, "Do not record the missions");
  cmd->add_flag("--report-latency", opts->report_latency, "Print the GUI event loop's lateness on exit");
  opts->config.addTo(*cmd);
  cmd->callback([opts, argc, argv, exit_code] { *exit_code = runGui(argc, argv, *opts); });
}

void addReplayCommand(CLI::App& app, int argc, char** argv, int* exit_code) {
  struct Options {
    std::string log;
    double at_s = 0.0;
    bool play = false;
    double speed = 1.0;
    std::string screenshot;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("replay", "Open the desktop app on a recorded mission (mission.mcap)");
  cmd->add_option("log", opts->log, "The mission's log (mission.mcap; a cut one replays up to its cut)")->required();
  cmd->add_option("--at", opts->at_s, "Start at this simulated time (s)")->check(finiteNumberIn(0.0, 1e9));
  cmd->add_flag("--play", opts->play, "Start playing at once");
  cmd->add_option("--speed", opts->speed, "Replay speed: 1, 2, 5 or 10")->check(CLI::IsMember({1.0, 2.0, 5.0, 10.0}));
  cmd->add_option("--screenshot", opts->screenshot, "Save a screenshot of the window at --at to this PNG and quit");
  cmd->callback([opts, argc, argv, exit_code] {
    const auto replay = RecordedMission::load(opts->log);  // bad files fail here, before any window
    if (!replay->report().complete) {
      std::fprintf(stderr, "parallax: %s is incomplete (%s): replaying up to t = %.1f s\n", opts->log.c_str(),
                   replay->report().stopped_because.c_str(), replay->endTime());
    }
    prepareQt();
    int qt_argc = argc;
    QApplication qt(qt_argc, argv);
    GuiOptions options;
    options.speed = opts->speed;
    MainWindow window(options);
    window.show();
    window.openReplay(replay);
    window.seekReplay(opts->at_s);
    int status = 0;
    if (!opts->screenshot.empty()) {
      // After the window is on screen and the map view has drawn once.
      constexpr int kFirstFrameMs = 500;
      QTimer::singleShot(kFirstFrameMs, &window, [&] {
        window.mapView()->update();
        QApplication::processEvents();
        if (!window.grab().save(QString::fromStdString(opts->screenshot))) {
          std::fprintf(stderr, "parallax: error: cannot write %s\n", opts->screenshot.c_str());
          status = 1;
        }
        QApplication::quit();
      });
    } else if (opts->play) {
      window.setReplayPlaying(true);
    }
    const int rc = QApplication::exec();
    *exit_code = status != 0 ? status : rc;
  });
}

int runGuiDefault(int argc, char** argv) { return runGui(argc, argv, GuiCommandOptions{}); }

}  // namespace parallax::app
