// parallax fly: a scripted flight with velocity commands in lockstep, writing the ground truth
// (TUM) and the telemetry the drone reported (CSV).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "app/app_config.h"
#include "app/app_context.h"
#include "app/image_io.h"
#include "app/trajectory_io.h"
#include "core/common/errors.h"
#include "core/mission/lockstep_executor.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {
namespace {

// One leg of a scripted flight: hold a velocity command for a duration.
struct Leg {
  Vec3 velocity;
  double yaw_rate;
  double duration_s;
};

std::vector<Leg> scriptedPath(const std::string& name, double side_m, double speed_mps) {
  const double turn_rate = 0.5;  // rad/s, rotate in place at the corners
  const double turn_s = (std::numbers::pi / 2) / turn_rate;
  std::vector<Leg> legs;
  auto straight = [&](const Vec3& dir) {
    legs.push_back({dir * speed_mps, 0.0, side_m / speed_mps});
    legs.push_back({Vec3::Zero(), 0.0, 1.0});  // settle
  };
  if (name == "square") {
    const Vec3 dirs[] = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(), -Vec3::UnitY()};
    for (const Vec3& d : dirs) {
      straight(d);
      legs.push_back({Vec3::Zero(), turn_rate, turn_s});
    }
  } else if (name == "line") {
    straight(Vec3::UnitX());
  } else if (name == "circle") {
    // Forward by one radius, then a counter-clockwise circle of radius side/2 at constant
    // speed with a matching yaw rate, always looking ahead. It stays in the square
    // [x0, x0 + side] x [y0, y0 + side] ahead-left of the start, like the square path.
    const double r = side_m / 2;
    legs.push_back({Vec3::UnitX() * speed_mps, 0.0, r / speed_mps});
    const double omega = speed_mps / r;
    const int steps = 72;
    for (int i = 0; i < steps; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.5) / steps;
      legs.push_back({Vec3(std::cos(a), std::sin(a), 0) * speed_mps, omega, (2 * std::numbers::pi / steps) / omega});
    }
  } else {
    throw InputError("--path '" + name + "': expected square, line or circle");
  }
  return legs;
}

// Sends the scripted legs at 10 Hz, rotating the ground-frame velocity of each leg with the
// yaw flown so far so that "forward" stays forward for the circle.
class ScriptPilot final : public Component {
 public:
  ScriptPilot(VehicleLink& link, std::vector<Leg> legs, bool rotate_with_yaw)
      : link_(link), legs_(std::move(legs)), rotate_(rotate_with_yaw) {}
  std::string_view name() const override { return "script"; }
  void tick(TimePoint now) override {
    inbox_.clear();
    link_.poll(inbox_);
    for (const auto& t : inbox_.telemetry) telemetry.push_back(t);
    for (const auto& f : inbox_.frames) frames.push_back(f);
    for (const auto& e : inbox_.events) {
      std::fprintf(stderr, "  event at %.2f s: %s\n", toSeconds(e.stamp), e.detail.c_str());
      if (e.kind == VehicleEvent::Kind::kCollision) ++collisions;
    }
    const FlightMode mode = telemetry.empty() ? FlightMode::kLanded : telemetry.back().mode;
    switch (phase_) {
      case Phase::kTakeOff:
        if (!sent_takeoff_) {
          link_.send(VehicleAction::kTakeOff);
          sent_takeoff_ = true;
        } else if (mode == FlightMode::kFlying) {
          phase_ = Phase::kLegs;
          leg_start_ = now;
        }
        break;
      case Phase::kLegs: {
        while (leg_ < legs_.size() && now - leg_start_ >= fromSeconds(legs_[leg_].duration_s)) {
          leg_start_ += fromSeconds(legs_[leg_].duration_s);
          ++leg_;
        }
        if (leg_ == legs_.size()) {
          link_.send(VehicleAction::kLand);
          phase_ = Phase::kLanding;
          break;
        }
        const Leg& leg = legs_[leg_];
        VelocityCommand cmd{now, leg.velocity, leg.yaw_rate};
        if (rotate_ && !telemetry.empty()) cmd.velocity_W_mps = rotationFromYaw(start_yaw_) * leg.velocity;
        link_.send(cmd);
        break;
      }
      case Phase::kLanding:
        if (mode == FlightMode::kLanded || mode == FlightMode::kCrashed) phase_ = Phase::kDone;
        break;
      case Phase::kDone: break;
    }
    if (mode == FlightMode::kCrashed) phase_ = Phase::kDone;
  }
  bool done() const { return phase_ == Phase::kDone; }
  void setStartYaw(double yaw) { start_yaw_ = yaw; }

  std::vector<Telemetry> telemetry;
  std::vector<CameraFrame> frames;
  int collisions = 0;

 private:
  enum class Phase { kTakeOff, kLegs, kLanding, kDone };
  VehicleLink& link_;
  std::vector<Leg> legs_;
  bool rotate_;
  LinkInbox inbox_;
  Phase phase_ = Phase::kTakeOff;
  bool sent_takeoff_ = false;
  std::size_t leg_ = 0;
  TimePoint leg_start_{};
  double start_yaw_ = 0.0;
};

}  // namespace

void addFlyCommand(CLI::App& app) {
  struct Options {
    std::string scene = "industrial";
    std::string path = "square";
    double side_m = 2.5;
    double speed_mps = 0.5;
    double max_sim_time_s = 600.0;
    bool save_frames = false;
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("fly", "Fly a scripted path in the simulator (lockstep)");
  cmd->add_option("--scene", opts->scene, "Built-in scene name or scene YAML path")->capture_default_str();
  cmd->add_option("--path", opts->path, "square, line or circle")->capture_default_str();
  cmd->add_option("--side", opts->side_m, "Side of the square / length of the line / diameter (m)")
      ->capture_default_str()->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--speed", opts->speed_mps, "Flight speed (m/s)")->capture_default_str()->check(CLI::Range(0.05, 5.0));
  cmd->add_option("--max-sim-time", opts->max_sim_time_s, "Stop after this much simulated time (s)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--save-frames", opts->save_frames, "Render the camera frames and write them as PNG");
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    AppConfig config = readParams<AppConfig>(opts->config.load());
    config.sim.sensors.stream_images = opts->save_frames;
    const auto legs = scriptedPath(opts->path, opts->side_m, opts->speed_mps);
    sim::Scene scene = sim::loadScene(sim::resolveScenePath(opts->scene, resourceDir()));
    const std::filesystem::path out(opts->out);
    makeOutputDir(out);

    sim::SimWorld world(std::move(scene), config.sim, 1);
    sim::SimLink link(world, 0);
    ScriptPilot pilot(link, legs, opts->path == "circle");
    pilot.setStartYaw(world.droneState(0).yaw_rad);
    SimClock clock;
    mission::LockstepExecutor executor(clock, fromSeconds(1.0 / config.sim.physics_rate_hz));
    executor.add(world, executor.stepSize());
    executor.add(pilot, fromSeconds(0.1));  // commands at 10 Hz

    const auto wall_start = std::chrono::steady_clock::now();
    const bool tty = isatty(fileno(stdout));
    double next_report = 0.0;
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
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (tty) std::printf("\n");

    writeGroundTruthTum(world.groundTruth(0), out / "groundtruth.tum");
    writeTelemetryCsv(pilot.telemetry, out / "telemetry.csv");
    if (opts->save_frames) {
      makeOutputDir(out / "frames");
      for (const auto& f : pilot.frames) {
        char name[32];
        std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(f.sequence));
        if (f.rgb) writeRgbPng(*f.rgb, out / "frames" / name);
      }
    }
    const double sim_s = toSeconds(clock.now());
    std::printf("flew '%s' in %s: %.1f s simulated in %.2f s wall (x%.0f), %zu telemetry samples, "
                "%d collision(s) -> %s\n",
                opts->path.c_str(), world.scene().name.c_str(), sim_s, wall, sim_s / std::max(wall, 1e-9),
                pilot.telemetry.size(), pilot.collisions, out.string().c_str());
    if (!pilot.done()) throw InputError("flight did not finish within --max-sim-time");
    if (pilot.collisions > 0) throw InputError("the drone collided with the scene");
  });
}

}  // namespace parallax::app
