#include "core/record/trajectory_files.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>

#include "core/common/errors.h"

namespace parallax::record {
namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Flushes and closes: a full disk shows when the buffer is written.
void finish(File f, const std::filesystem::path& path) {
  const bool ok = std::fflush(f.get()) == 0 && std::ferror(f.get()) == 0;
  const bool closed = std::fclose(f.release()) == 0;
  if (!ok || !closed) throw FileError(path.string() + ": write failed (disk full?)");
}

File openForWrite(const std::filesystem::path& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f) throw FileError(path.string() + ": cannot write file");
  return f;
}

const char* modeName(FlightMode m) {
  switch (m) {
    case FlightMode::kLanded: return "landed";
    case FlightMode::kTakingOff: return "taking_off";
    case FlightMode::kFlying: return "flying";
    case FlightMode::kLanding: return "landing";
    case FlightMode::kCrashed: return "crashed";
  }
  return "?";
}
}  // namespace

namespace {
void writeTumLines(std::FILE* f, double t, const Pose& T) {
  const Quat q(T.linear());
  const Vec3& p = T.translation();
  std::fprintf(f, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
}
}  // namespace

void writeEstimateTum(std::span<const eval::StampedPose> poses, const std::filesystem::path& path) {
  writePoseTum(poses, path, "estimated body pose");
}

void writePoseTum(std::span<const eval::StampedPose> poses, const std::filesystem::path& path, std::string_view what) {
  File f = openForWrite(path);
  std::fprintf(f.get(), "# %.*s T_W_B, world frame z up; t x y z qx qy qz qw\n", static_cast<int>(what.size()), what.data());
  for (const auto& p : poses) writeTumLines(f.get(), p.t_s, p.T_W_B);
  finish(std::move(f), path);
}

void writeTelemetryCsv(const std::vector<Telemetry>& samples, const std::filesystem::path& path) {
  File f = openForWrite(path);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::fprintf(f.get(),
               "t_s,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,height_m,battery_pct,"
               "gimbal_pitch_down_deg,mode\n");
  for (const auto& t : samples) {
    std::fprintf(f.get(), "%.3f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.0f,%.1f,%s\n", toSeconds(t.stamp),
                 t.velocity_W_mps.x(), t.velocity_W_mps.y(), t.velocity_W_mps.z(), t.roll_rad * kDeg,
                 t.pitch_rad * kDeg, t.yaw_rad * kDeg, t.height_m, t.battery_percent,
                 t.gimbal_pitch_down_rad * kDeg, modeName(t.mode));
  }
  finish(std::move(f), path);
}

// One row per planning step: where a slow step's time went and what it tried (docs/metrics.md).
void writePlanningSteps(const std::vector<mission::PlanningStep>& steps, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw FileError(path.string() + ": cannot write file");
  f << "sim_time_s,total_ms,tour_ms,refine_ms,search_ms,optimise_ms,check_ms,plans,expansions,outcome,frontier\n";
  for (const auto& s : steps) {
    const planning::PlanningTiming& t = s.timing;
    f << s.sim_time_s << ',' << t.total_ms << ',' << t.tour_ms << ',' << t.refine_ms << ',' << t.search_ms << ','
      << t.optimise_ms << ',' << t.check_ms << ',' << t.plans << ',' << t.expansions << ',' << enumName<planning::PlanningOutcome>(s.outcome, planning::kPlanningOutcomeNames) << ','
      << s.frontier_id << '\n';
  }
  f.close();
  if (!f) throw FileError(path.string() + ": write failed (disk full?)");
}


}  // namespace parallax::record
