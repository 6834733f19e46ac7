#pragma once
// Shared pieces of the `parallax` subcommands: resource lookup, parameter loading with
// --config/--set, and output folders.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/common/yaml_params.h"

namespace parallax::app {

/// Where resources/ lives: $PARALLAX_RESOURCE_DIR, next to an installed binary
/// (../share/parallax/resources), or the source tree this binary was built from.
std::filesystem::path resourceDir();

/// Options every mission-like command takes.
struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;
  std::uint64_t seed = 1;
  CLI::Option* seed_option = nullptr;
  void addTo(CLI::App& cmd);
  /// The default config (resources/config/default.yaml), then --config, then --seed and --set.
  ParamDocument load() const;
};

struct MissionOptions;
/// The options `run` and `gui` share: --scene, --uavs, --fleet, --depth, --odometry, --max-sim-time.
void addMissionOptions(CLI::App& cmd, MissionOptions& mission);

/// A command-line number in [min, max] that must be finite: CLI11's ranges let NaN through (every
/// comparison with it is false). One message names the option's value and the range.
CLI::Validator finiteNumberIn(double min, double max);
/// A finite number greater than zero (a time limit, a duration).
CLI::Validator positiveFiniteNumber();

/// An option whose value is one of an enumeration's names (its table: params.h). An unknown
/// name is a usage error that lists the accepted ones; the help shows the default's name.
template <class E>
CLI::Option* addEnumOption(CLI::App& cmd, const std::string& flag, E& value, EnumNames<E> names, const std::string& help) {
  std::string accepted;
  for (const auto& [name, e] : names) accepted += (accepted.empty() ? "'" : " '") + std::string(name) + "'";
  return cmd
      .add_option_function<std::string>(
          flag, [&value, names](const std::string& text) { value = *enumValue<E>(text, names); }, help)
      ->check(CLI::Validator(
          [names, accepted](std::string& text) -> std::string {
            return enumValue<E>(text, names) ? std::string() : "'" + text + "': expected one of " + accepted;
          },
          "ENUM"))
      ->default_str(std::string(enumName<E>(value, names)));
}

/// Parses "x,y,z,yaw". Throws InputError naming the option.
std::pair<Vec3, double> parsePose(const std::string& text, const std::string& option);

/// Creates the output folder (and parents). Throws FileError.
void makeOutputDir(const std::filesystem::path& dir);
/// A mission's output folder, checked before anything flies: created when missing; a file in
/// its place, or a folder that cannot be written, is a FileError; a folder that holds files is
/// an InputError unless `force`, and then it is emptied (a reused folder would mix two runs'
/// files).
void prepareOutputDir(const std::filesystem::path& dir, bool force);

/// A command stopped by SIGINT or SIGTERM after it wrote what it had; main exits 128 + signal.
struct Interrupted {
  int signal = 0;
};

void addRenderCommand(CLI::App& app);
void addPairCommand(CLI::App& app);
void addFlyCommand(CLI::App& app);
void addMakeScenesCommand(CLI::App& app);
void addFrontiersCommand(CLI::App& app);
void addRunCommand(CLI::App& app);
void addExperimentsCommand(CLI::App& app);
void addExportCommand(CLI::App& app);

}  // namespace parallax::app
