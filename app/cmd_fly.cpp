// parallax fly: a scripted flight with velocity commands in lockstep, writing the ground truth
// (TUM) and the telemetry the drone reported (CSV).

#include <unistd.h>

#include <chrono>
#include <thread>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "app/app_config.h"
#include "app/app_context.h"
#include "core/record/image_io.h"
#include "app/scripted_flight.h"
#include "app/trajectory_io.h"
#include "core/record/trajectory_files.h"
#include "core/common/errors.h"
#include "core/mission/lockstep_executor.h"
#include "core/mission/threaded_executor.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {

void addFlyCommand(CLI::App& app) {
  struct Options {
    FlightOptions flight;
    double max_sim_time_s = 600.0;
    bool save_frames = false;
    double realtime_speed = 0.0;
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("fly", "Fly a scripted path in the simulator (lockstep)");
  opts->flight.addTo(*cmd);
  cmd->add_option("--max-sim-time", opts->max_sim_time_s, "Stop after this much simulated time (s)")
      ->capture_default_str()->check(positiveFiniteNumber());
  cmd->add_option("--realtime", opts->realtime_speed,
                  "Run against the wall clock at this speed (1 = real time) on a worker thread instead of lockstep")
      ->check(finiteNumberIn(0.1, 100.0));
  cmd->add_flag("--save-frames", opts->save_frames, "Render the camera frames and write them as PNG");
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    AppConfig config = readParams<AppConfig>(opts->config.load());
    config.sim.sensors.stream_images = opts->save_frames;
    const auto legs = scriptedPath(opts->flight.path, opts->flight.side_m, opts->flight.speed_mps);
    sim::Scene scene = sim::loadScene(sim::resolveScenePath(opts->flight.scene, resourceDir()));
    const std::filesystem::path out(opts->out);
    makeOutputDir(out);

    sim::SimWorld world(std::move(scene), config.sim, 1);
    sim::SimLink link(world, 0);
    ScriptPilot pilot(link, legs, opts->flight.path == "circle");
    pilot.setStartYaw(world.droneState(0).yaw_rad);
    SimClock clock;
    mission::LockstepExecutor executor(clock, fromSeconds(1.0 / config.sim.physics_rate_hz));
    executor.add(world, executor.stepSize());
    executor.add(pilot, fromSeconds(0.1));  // commands at 10 Hz

    const auto wall_start = std::chrono::steady_clock::now();
    const bool tty = isatty(fileno(stdout));
    double next_report = 0.0;
    if (opts->realtime_speed > 0.0) {
      // The same components against the wall clock: the simulator and the pilot share one worker
      // thread (they talk through the SimLink, which is thread-compatible, not thread-safe).
      WallClock wall_clock(opts->realtime_speed);
      mission::ThreadedExecutor threaded(wall_clock);
      threaded.add(world, fromSeconds(1.0 / config.sim.physics_rate_hz), "sim");
      threaded.add(pilot, fromSeconds(0.1), "sim");
      threaded.start();
      while (!pilot.done() && toSeconds(wall_clock.now()) < opts->max_sim_time_s) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      threaded.stop();
      clock.advanceTo(wall_clock.now());
    } else {
      executor.runUntil([&] {
        const double t = toSeconds(clock.now());
        if (t >= next_report) {
          const auto& s = world.droneState(0);
          std::printf("%s  t = %6.1f s  pos (%5.2f, %5.2f, %4.2f)  yaw %+5.2f%s", tty ? "\r" : "", t,
                      s.position_W.x(), s.position_W.y(), s.position_W.z(), s.yaw_rad, tty ? "" : "\n");
          std::fflush(stdout);
          next_report += tty ? 1.0 : 10.0;
        }
        return pilot.done();
      }, timeFromSeconds(opts->max_sim_time_s));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (tty) std::printf("\n");

    writeGroundTruthTum(world.groundTruth(0), out / "groundtruth.tum");
    record::writeTelemetryCsv(pilot.telemetry, out / "telemetry.csv");
    if (opts->save_frames) {
      makeOutputDir(out / "frames");
      for (const auto& f : pilot.frames) {
        char name[32];
        std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(f.sequence));
        if (f.rgb) record::writeRgbPng(*f.rgb, out / "frames" / name);
      }
    }
    const double sim_s = toSeconds(clock.now());
    std::printf("flew '%s' in %s: %.1f s simulated in %.2f s wall (x%.0f), %zu telemetry samples, "
                "%d collision(s) -> %s\n",
                opts->flight.path.c_str(), world.scene().name.c_str(), sim_s, wall, sim_s / std::max(wall, 1e-9),
                pilot.telemetry.size(), pilot.collisions, out.string().c_str());
    if (!pilot.done()) throw InputError("flight did not finish within --max-sim-time");
    if (pilot.collisions > 0) throw InputError("the drone collided with the scene");
  });
}

}  // namespace parallax::app
