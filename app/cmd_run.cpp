// parallax run: a whole exploration mission in the simulator, headless and in lockstep, with a
// progress line; writes the summary and the trajectories and map to --out.

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "app/app_context.h"
#include "app/sim_mission.h"
#include "core/common/errors.h"

namespace parallax::app {
namespace {
// The one piece of state a signal handler may touch: which signal asked the mission to stop.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void requestStop(int signal) { g_stop_signal.store(signal); }

// SIGINT and SIGTERM stop the mission between steps, for as long as it runs.
class StopOnSignals {
 public:
  StopOnSignals() {
    g_stop_signal.store(0);
    previous_int_ = std::signal(SIGINT, requestStop);
    previous_term_ = std::signal(SIGTERM, requestStop);
  }
  ~StopOnSignals() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  int signal() const { return g_stop_signal.load(); }

 private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};
}  // namespace

void addRunCommand(CLI::App& app) {
  struct Options {
    MissionOptions mission;
    std::string out;
    std::string sampling, pair_eval, trajectory;
    bool force = false;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Run an exploration mission in the simulator (headless, lockstep)");
  addMissionOptions(*cmd, opts->mission);
  cmd->add_option("--sampling", opts->sampling, "Viewpoint-pair sampling: uniform, line, combined (exploration.pairs.mode)");
  cmd->add_option("--pair-eval", opts->pair_eval,
                  "Pair evaluation: heuristic, overlap, none (exploration.pairs.evaluation; none also forms pairs every 0.5 m)");
  cmd->add_option("--trajectory", opts->trajectory, "Trajectory mode: astar, constrained, baseline (agent.planner.trajectory.mode)");
  cmd->add_option("--out", opts->out, "Output folder (created; must be empty unless --force)")->required();
  cmd->add_flag("--force", opts->force, "Empty a non-empty --out folder first");
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    ParamDocument doc = opts->config.load();
    if (!opts->sampling.empty()) doc.set("exploration.pairs.mode=" + opts->sampling);
    if (!opts->pair_eval.empty()) {
      doc.set("exploration.pairs.evaluation=" + opts->pair_eval);
      // The paper's `none` ablation: single viewpoints, and consecutive frames 0.5 m apart as pairs.
      if (opts->pair_eval == "none" && !doc.has("agent.periodic_pair_spacing_m")) doc.set("agent.periodic_pair_spacing_m=0.5");
    }
    if (!opts->trajectory.empty()) doc.set("agent.planner.trajectory.mode=" + opts->trajectory);
    const AppConfig config = readParams<AppConfig>(doc);
    SimMission mission(config, opts->mission);
    const std::filesystem::path out(opts->out);
    prepareOutputDir(out, opts->force);
    mission.recordTo(out / "mission.mcap");
    const bool tty = isatty(fileno(stdout));
    const StopOnSignals signals;
    mission.run([tty](const MissionProgress& p) {
      std::printf("%st = %6.1f s  %-11.*s known %6.1f m^3  explored %5.1f %%  frontiers %3zu  pairs %3d%s", tty ? "\r" : "",
                  p.sim_time_s, int(p.phase.size()), p.phase.data(), p.known_volume_m3, 100.0 * p.explored_fraction,
                  p.active_frontiers, p.pairs, tty ? "" : "\n");
      std::fflush(stdout);
    }, [&signals] { return signals.signal() != 0; });
    if (tty) std::printf("\n");
    if (mission.interrupted()) std::printf("interrupted: writing what the mission has so far\n");
    mission.writeOutputs(out);
    const auto& s = mission.summary();
    std::printf("%s: completed %s, %.1f s simulated in %.1f s wall (x%.0f), explored %.1f %%, path %.1f m, "
                "collisions %d, FoV violation %.1f s, planning median %.1f ms p95 %.1f ms -> %s\n",
                s["scene"].get<std::string>().c_str(), s["completed"].get<bool>() ? "yes" : "NO", s["sim_time_s"].get<double>(),
                s["wall_time_s"].get<double>(), s["realtime_factor"].get<double>(), 100.0 * s["explored_fraction"].get<double>(),
                s["path_length_m"].get<double>(), s["collisions"].get<int>(), s["fov_violation_s"].get<double>(),
                s["planning_ms"]["median"].get<double>(), s["planning_ms"]["p95"].get<double>(), out.string().c_str());
    std::printf("end: %s: %s\n", s["end_reason"].get<std::string>().c_str(), s["end_detail"].get<std::string>().c_str());
    if (mission.interrupted()) throw Interrupted{signals.signal()};
    if (!mission.recordingError().empty()) throw FileError("the mission's log is incomplete: " + mission.recordingError());
  });
}

}  // namespace parallax::app
