#include "app/app_context.h"

#include <vector>

#include <fstream>

#include <unistd.h>

#include <cstdlib>
#include <cmath>
#include <optional>
#include <sstream>

#include "app/sim_mission.h"
#include "core/common/errors.h"

#ifndef PARALLAX_SOURCE_RESOURCE_DIR
#error "PARALLAX_SOURCE_RESOURCE_DIR must be defined by the build"
#endif

namespace parallax::app {

void addMissionOptions(CLI::App& cmd, MissionOptions& mission) {
  cmd.add_option("--scene", mission.scene, "Built-in scene name or scene YAML")->capture_default_str();
  cmd.add_option("--uavs", mission.uavs, "Number of drones (1-3 on the built-in scenes)")->capture_default_str()->check(CLI::Range(1, 16));
  addEnumOption<mission::FleetScheme>(cmd, "--fleet", mission.fleet, mission::kFleetSchemeNames,
                                      "Fleet coordination with several drones: base (the paper's base node) or racer "
                                      "(distributed baseline)");
  addEnumOption<mission::DepthSource>(cmd, "--depth", mission.depth, mission::kDepthSourceNames,
                                      "Depth source: oracle (rendered depth at the pairs), pairs (DIS flow + triangulation "
                                      "from the pair's images), or shadow (the oracle flies, the pairs' depth on the estimated "
                                      "poses builds a second map that is scored: map_shadow in summary.json)");
  addEnumOption<mission::OdometrySource>(cmd, "--odometry", mission.odometry, mission::kOdometrySourceNames,
                                         "Odometry source: oracle (ground truth), vio (KLT tracks + sliding-window BA with the "
                                         "DJI readings), or shadow (the oracle flies, the VIO estimates beside it from the same "
                                         "inputs and is scored: odometry.shadow_vio in summary.json)");
  cmd.add_option("--max-sim-time", mission.max_sim_time_s, "Stop after this much simulated time (s)")
      ->capture_default_str()->check(positiveFiniteNumber());
}

namespace {
// Parses a command-line value as a finite double; an empty optional when it is not one.
std::optional<double> finiteValue(const std::string& text) {
  double value = 0.0;
  if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value)) return std::nullopt;
  return value;
}
}  // namespace

CLI::Validator finiteNumberIn(double min, double max) {
  std::ostringstream range;
  range << "a finite number in [" << min << ", " << max << "]";
  const std::string wanted = range.str();
  return CLI::Validator(
      [min, max, wanted](std::string& text) -> std::string {
        const std::optional<double> value = finiteValue(text);
        if (value && *value >= min && *value <= max) return {};
        return "'" + text + "' is not " + wanted;
      },
      "FINITE in [" + std::to_string(min) + "," + std::to_string(max) + "]");
}

CLI::Validator positiveFiniteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> value = finiteValue(text);
        if (value && *value > 0.0) return {};
        return "'" + text + "' is not a finite positive number";
      },
      "POSITIVE");
}

std::filesystem::path resourceDir() {
  if (const char* env = std::getenv("PARALLAX_RESOURCE_DIR"); env && *env) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "parallax" / "resources";
    if (std::filesystem::exists(installed / "scenes")) return installed;
  }
  return PARALLAX_SOURCE_RESOURCE_DIR;
}

void ConfigOptions::addTo(CLI::App& cmd) {
  cmd.add_option("--config", config_file, "YAML file overriding the default configuration")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", overrides, "Override one key, e.g. --set sim.drone.body_radius_m=0.25")
      ->take_all();
  seed_option = cmd.add_option("--seed", seed, "Random seed (sim.seed); the same seed gives the same run");
}

ParamDocument ConfigOptions::load() const {
  const auto default_file = resourceDir() / "config" / "default.yaml";
  ParamDocument doc = config_file.empty() ? ParamDocument::fromFile(default_file)
                                          : ParamDocument::fromFile(config_file);
  if (seed_option != nullptr && seed_option->count() > 0) doc.set("sim.seed=" + std::to_string(seed));
  for (const auto& o : overrides) doc.set(o);
  return doc;
}

std::pair<Vec3, double> parsePose(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(option + " '" + text + "': '" + item + "' is not a number");
    }
    if (!std::isfinite(values.back())) throw InputError(option + " '" + text + "': '" + item + "' is not a finite number");
  }
  if (values.size() != 4) {
    throw InputError(option + " '" + text + "': expected four numbers X,Y,Z,YAW");
  }
  return {Vec3(values[0], values[1], values[2]), values[3]};
}

void prepareOutputDir(const std::filesystem::path& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw FileError(dir.string() + ": --out exists and is not a folder");
  if (fs::is_directory(dir, ec)) {
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
    if (ec) throw FileError(dir.string() + ": cannot read the output folder: " + ec.message());
    if (!entries.empty() && !force) {
      throw InputError(dir.string() + ": the output folder is not empty (" + std::to_string(entries.size()) + " entries, e.g. " +
                       entries.front().filename().string() + "); give --force to replace its contents");
    }
    for (const fs::path& e : entries) {
      fs::remove_all(e, ec);
      if (ec) throw FileError(e.string() + ": cannot remove: " + ec.message());
    }
  }
  makeOutputDir(dir);
  // Writable now, not after the mission.
  const fs::path probe = dir / ".parallax-write-test";
  {
    std::ofstream f(probe);
    f << "ok\n";
    f.close();
    if (!f) throw FileError(dir.string() + ": the output folder cannot be written");
  }
  fs::remove(probe, ec);
}

void makeOutputDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw FileError(dir.string() + ": cannot create output folder: " + ec.message());
  }
}

}  // namespace parallax::app
