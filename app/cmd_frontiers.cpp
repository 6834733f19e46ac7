// parallax frontiers: a scripted flight with rendered (oracle) depth that builds the map, the
// ESDF, the hgrid and the frontier structure, and writes them out for inspection.

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "app/app_config.h"
#include "app/app_context.h"
#include "app/frontier_report.h"
#include "app/scripted_flight.h"
#include "core/common/errors.h"
#include "core/mission/lockstep_executor.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {
namespace {

// Integrates the oracle depth of drone 0 at a fixed rate while it flies.
class OracleMapping final : public Component {
 public:
  OracleMapping(const sim::SimWorld& world, exploration::ExplorationMap& map) : world_(world), map_(map) {}
  std::string_view name() const override { return "mapping"; }
  void tick(TimePoint) override {
    if (world_.droneState(0).mode != FlightMode::kFlying) return;
    const Pose T_W_C = world_.cameraPose(0);
    const DepthImage depth = world_.renderDepth(T_W_C);
    timings.push_back(map_.integrateDepth(depth, T_W_C, world_.cameraIntrinsics()));
  }
  std::vector<exploration::IntegrationTiming> timings;

 private:
  const sim::SimWorld& world_;
  exploration::ExplorationMap& map_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

void addFrontiersCommand(CLI::App& app) {
  struct Options {
    FlightOptions flight;
    double rate_hz = 5.0;
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  opts->flight.side_m = 3.5;  // a square that stays clear of the industrial crates
  CLI::App* cmd = app.add_subcommand("frontiers", "Map a scripted flight with rendered depth and write the frontiers and pairs");
  opts->flight.addTo(*cmd);
  cmd->add_option("--depth-rate", opts->rate_hz, "Depth images integrated per second")->capture_default_str()->check(finiteNumberIn(0.5, 30.0));
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    AppConfig config = readParams<AppConfig>(opts->config.load());
    config.sim.sensors.stream_images = false;
    const auto legs = scriptedPath(opts->flight.path, opts->flight.side_m, opts->flight.speed_mps);
    sim::Scene scene = sim::loadScene(sim::resolveScenePath(opts->flight.scene, resourceDir()));
    const std::filesystem::path out(opts->out);
    makeOutputDir(out);
    const Vec3 box_min = scene.box.min, box_max = scene.box.max;
    sim::SimWorld world(std::move(scene), config.sim, 1);
    exploration::ExplorationMap map(box_min, box_max, world.cameraIntrinsics(), world.gimbalPitchDownRad(),
                                    config.exploration);
    sim::SimLink link(world, 0);
    ScriptPilot pilot(link, legs, opts->flight.path == "circle");
    pilot.setStartYaw(world.droneState(0).yaw_rad);
    OracleMapping mapping(world, map);
    SimClock clock;
    const Duration step = fromSeconds(1.0 / config.sim.physics_rate_hz);
    mission::LockstepExecutor executor(clock, step);
    executor.add(world, step);
    executor.add(pilot, fromSeconds(0.1));
    const auto mapping_period = std::max<Duration>(step, (fromSeconds(1.0 / opts->rate_hz) / step.count()) * step.count());
    executor.add(mapping, mapping_period);
    executor.runUntil([&] { return pilot.done(); }, timeFromSeconds(600.0));
    if (pilot.collisions > 0) throw InputError("the drone collided with the scene");

    map.map().tree().saveBinary(out / "map.bt");
    map::saveOccupiedPly(map.map(), out / "map.ply");
    writeFrontiersJson(map, out / "frontiers.json");
    writeOverviewPng(map, out / "overview.png");
    std::vector<double> insert, esdf, frontier;
    for (const auto& t : mapping.timings) {
      insert.push_back(t.insert_ms);
      esdf.push_back(t.esdf_ms);
      frontier.push_back(t.frontier_ms);
    }
    std::printf("%zu depth images integrated; known %.1f m^3; %zu active and %zu dormant frontiers\n"
                "median per image: insertion %.1f ms, ESDF %.1f ms, frontiers + pairs %.1f ms -> %s\n",
                mapping.timings.size(), map.map().knownVolume(), map.frontiers().active().size(),
                map.frontiers().dormant().size(), median(insert), median(esdf), median(frontier), out.string().c_str());
  });
}

}  // namespace parallax::app
