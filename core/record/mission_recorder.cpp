#include "core/record/mission_recorder.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/common/errors.h"

namespace parallax::record {

namespace {
// The time a log line was written: its "[    t.tt s] " stamp, or `fallback`.
double lineTime(const std::string& line, double fallback) {
  if (line.size() < 4 || line[0] != '[') return fallback;
  char* end = nullptr;
  const double t = std::strtod(line.c_str() + 1, &end);
  return end != line.c_str() + 1 && std::isfinite(t) ? t : fallback;
}

// Whether a sample at `t` is the first at or after `next` on the `period` grid; if it is,
// `next` moves to the grid point after it.
bool onPeriodGrid(double t, double period, double& next) {
  constexpr double kGridTolerance = 1e-6;  // stamps on the grid, within the clock's rounding
  if (t < next - kGridTolerance) return false;
  next = (std::floor(t / period + kGridTolerance) + 1.0) * period;
  return true;
}
}  // namespace

MissionRecorder::MissionRecorder(std::unique_ptr<MissionLog> log, const mission::Mission& mission, DepthTap& tap,
                                 Snapshot snapshot, RecordedTruth truth)
    : log_(std::move(log)), mission_(mission), tap_(tap), snapshot_(std::move(snapshot)),
      truth_(std::move(truth)) {
  cursors_.assign(static_cast<std::size_t>(mission_.uavs()), Cursor{});
  const MissionLogParams& params = log_->params();
  tap_.enable(params.still_jpeg_quality, params.depth_cloud_stride_px);
}

void MissionRecorder::record(double t) { guarded(t, false); }

void MissionRecorder::recordFinal(double t) { guarded(t, true); }

void MissionRecorder::guarded(double t, bool final_record) {
  if (!log_) return;
  try {
    write(t, final_record);
  } catch (const FileError& e) {
    recording_error_ = e.what();
    log_.reset();  // its destructor closes what it can
    std::fprintf(stderr, "parallax: the mission's log stopped at t = %.1f s: %s\n", t, e.what());
  }
}

void MissionRecorder::write(double t, bool final_record) {
  if (!final_record && t < next_log_s_) {
    log_->flushIfDue();
    return;
  }
  const MissionLogParams& params = log_->params();
  const double period = params.pose_period_s;
  next_log_s_ = t + period;
  for (int k = 0; k < mission_.uavs(); ++k) {
    Cursor& c = cursors_[static_cast<std::size_t>(k)];
    const mission::AgentRecord& record = mission_.agent(k).record();
    // Poses decimated to the log's period.
    for (; c.estimate < record.estimated.size(); ++c.estimate) {
      const eval::StampedPose& e = record.estimated[c.estimate];
      if (onPeriodGrid(e.t_s, period, c.next_estimate_s)) log_->pose(k, MissionLog::PoseSource::kEstimate, e.t_s, e.T_W_B);
    }
    if (truth_.pose_count) {
      for (const std::size_t n = truth_.pose_count(k); c.truth < n; ++c.truth) {
        const auto [ts, T_W_B] = truth_.pose(k, c.truth);
        if (onPeriodGrid(ts, period, c.next_truth_s)) log_->pose(k, MissionLog::PoseSource::kTruth, ts, T_W_B);
      }
    }
    for (; c.log < record.log.size(); ++c.log) log_->logLine(k, lineTime(record.log[c.log], t), record.log[c.log]);
    for (; c.planning < record.planning.size(); ++c.planning) log_->planningStep(k, record.planning[c.planning]);
  }
  if (const fleet::BaseNode* base = mission_.baseNode()) {
    for (; logged_base_lines_ < base->log().size(); ++logged_base_lines_) {
      const std::string& line = base->log()[logged_base_lines_];
      log_->logLine(-1, lineTime(line, t), line);
    }
  }
  for (; logged_actions_ < mission_.operatorActions().size(); ++logged_actions_) {
    log_->operatorAction(mission_.operatorActions()[logged_actions_]);
  }
  if (t >= next_scene_s_ || final_record) {
    const bool with_map = t >= next_map_s_ || final_record;
    log_->scene(*snapshot_(with_map), with_map);
    next_scene_s_ = t + params.scene_period_s;
    if (with_map) next_map_s_ = t + params.map_period_s;
  }
  DepthTapBatch pairs = tap_.take();
  for (const TappedStill& still : pairs.stills) log_->still(still);
  for (const TappedRequest& request : pairs.requests) log_->depthRequest(request);
  for (const TappedResult& result : pairs.results) log_->depthResult(result);
  if (truth_.extras) truth_.extras(*log_);
}

void MissionRecorder::close(const std::vector<std::pair<std::string, std::string>>& files, const std::string& summary_json,
                            double t) {
  if (!log_) return;
  try {
    for (const auto& [name, bytes] : files) log_->attach(name, "application/octet-stream", t, bytes);
    log_->close(summary_json, t);
  } catch (const FileError& e) {
    recording_error_ = e.what();
    log_.reset();
  }
}

}  // namespace parallax::record
