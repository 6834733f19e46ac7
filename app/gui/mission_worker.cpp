#include "app/gui/mission_worker.h"

#include <cstring>

#include <QDateTime>
#include <algorithm>

#include "app/app_context.h"
#include "core/common/errors.h"

namespace parallax::app {

namespace {
constexpr int kTickMs = 50;             // wall period of the simulation timer
constexpr qint64 kPublishEveryMs = 100;  // snapshots at most 10 times a second
}  // namespace

MissionWorker::MissionWorker(AppConfig config, MissionOptions options, std::filesystem::path missions_dir)
    : config_(std::move(config)), options_(std::move(options)), missions_dir_(std::move(missions_dir)) {
  qRegisterMetaType<SnapshotPtr>();
  qRegisterMetaType<widgets::FlownPairImages>();
  qRegisterMetaType<std::shared_ptr<const mission::FlownPair>>();
}

MissionWorker::~MissionWorker() { stop(); }

namespace {
// "20261222-041500-industrial-seed1", and "-2", "-3" … when a folder of that name exists.
std::filesystem::path newMissionDir(const std::filesystem::path& parent, const MissionOptions& options, std::uint64_t seed) {
  std::string scene = std::filesystem::path(options.scene).stem().string();
  if (scene.empty()) scene = "mission";
  const std::string base = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss").toStdString() + "-" + scene + "-seed" + std::to_string(seed);
  std::filesystem::path dir = parent / base;
  for (int k = 2; std::filesystem::exists(dir); ++k) dir = parent / (base + "-" + std::to_string(k));
  return dir;
}
}  // namespace

void MissionWorker::start(bool manual) {
  try {
    mission_ = std::make_unique<SimMission>(config_, options_);
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
    return;
  }
  out_dir_.clear();
  outputs_written_ = false;
  if (!missions_dir_.empty()) {
    try {
      const std::filesystem::path dir = newMissionDir(missions_dir_, options_, config_.sim.seed);
      prepareOutputDir(dir, false);
      mission_->recordTo(dir / "mission.mcap");
      out_dir_ = dir;
      emit recording(QString::fromStdString(dir.string()));
    } catch (const std::exception& e) {  // the mission flies; the operator is told it is not recorded
      emit failed(QString::fromStdString(std::string("the mission is not recorded: ") + e.what()));
    }
  }
  finished_sent_ = false;
  publish();
  if (manual) return;
  if (!timer_) {
    timer_ = new QTimer(this);
    connect(timer_, &QTimer::timeout, this, [this] { step(speed_ * kTickMs / 1000.0); });
  }
  timer_->start(kTickMs);
}

void MissionWorker::setSpeed(double factor) { speed_ = std::clamp(factor, 0.1, 100.0); }

void MissionWorker::setRunning(bool running) {
  if (!timer_) return;
  if (running) {
    timer_->start(kTickMs);
  } else {
    timer_->stop();
  }
}

template <class F>
void MissionWorker::command(F&& f) {
  if (!mission_) return;
  try {
    f(*mission_);
  } catch (const InputError& e) {
    emit failed(QString::fromStdString(e.what()));
    return;
  }
  last_publish_ms_ = -1;  // show the operator's command at once
  publish();
}

void MissionWorker::setPaused(int drone, bool paused) {
  command([drone, paused](SimMission& m) { m.setPaused(drone, paused); });
}

void MissionWorker::setRegion(int drone, std::optional<planning::GroundRegion> region) {
  command([drone, region](SimMission& m) { m.setRegion(drone, region); });
}

void MissionWorker::returnHome(int drone) {
  command([drone](SimMission& m) { m.returnHome(drone); });
}

void MissionWorker::landNow(int drone) {
  command([drone](SimMission& m) { m.landNow(drone); });
}

void MissionWorker::writeOutputs() {
  if (!mission_ || out_dir_.empty() || outputs_written_) return;
  outputs_written_ = true;
  try {
    mission_->writeOutputs(out_dir_);
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
  }
}

void MissionWorker::stop() {
  if (timer_) timer_->stop();
  if (mission_ && !out_dir_.empty() && !outputs_written_) {
    if (!mission_->over()) mission_->interrupt("the operator stopped the mission");
    writeOutputs();
  }
  mission_.reset();
}

void MissionWorker::step(double sim_seconds) {
  if (!mission_) return;
  const bool recording = !out_dir_.empty() && mission_->recordingError().empty();
  const bool running = mission_->advance(sim_seconds);
  if (recording && !mission_->recordingError().empty()) {
    emit failed(QString::fromStdString("the mission is no longer recorded: " + mission_->recordingError()));
  }
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  if (!running || last_publish_ms_ < 0 || now - last_publish_ms_ >= kPublishEveryMs || !timer_) publish();
  if (!running && !finished_sent_) {
    finished_sent_ = true;
    if (timer_) timer_->stop();
    writeOutputs();
    emit finished();
  }
}

QImage toQImage(const RgbImage& rgb) {
  if (rgb.empty()) return {};
  QImage img(rgb.width(), rgb.height(), QImage::Format_RGB888);
  for (int y = 0; y < rgb.height(); ++y) std::memcpy(img.scanLine(y), rgb.row(y), std::size_t(rgb.width()) * 3);
  return img;
}

void MissionWorker::renderFlownPair(std::shared_ptr<const mission::FlownPair> pair) {
  if (!mission_ || !pair) return;
  const FlownPairViews views = mission_->renderFlownPair(*pair);
  emit flownPairRendered({pair, toQImage(views.reference), toQImage(views.other), views.matches});
}

void MissionWorker::publish() {
  if (!mission_) return;
  last_publish_ms_ = QDateTime::currentMSecsSinceEpoch();
  emit snapshotReady(mission_->snapshot());
}

}  // namespace parallax::app
