// parallax experiments: the paper's comparisons from one command. Each study varies one setting
// over several seeds on a scene and reports mean ± std of the mission metrics (docs/metrics.md)
// in DIR/results.md and DIR/results.json; every mission's own outputs go to DIR/<study>/<run>/.

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "app/app_context.h"
#include "app/sim_mission.h"
#include "core/common/errors.h"

namespace parallax::app {
namespace {

struct Study {
  std::string name;
  std::string title;
  std::string key;                  // the configuration key varied, or the mission option
  std::vector<std::string> values;
  mission::DepthSource depth = mission::DepthSource::kOracle;
  bool fleet = false;               // values are "N" drones or "N base|racer"
};

/// A fleet study's value: "1", "3 base", "2 racer".
void applyFleetValue(const std::string& value, MissionOptions& mo) {
  const auto space = value.find(' ');
  mo.uavs = std::stoi(value.substr(0, space));
  if (space == std::string::npos) return;
  const std::string scheme = value.substr(space + 1);
  const auto fleet = enumValue<mission::FleetScheme>(scheme, mission::kFleetSchemeNames);
  if (!fleet) throw InputError("fleet study value '" + value + "': no fleet scheme '" + scheme + "'");
  mo.fleet = *fleet;
}

// The paper's experiments that the built system can run: trajectory generation (FoV
// violations, efficiency) and viewpoint-pair evaluation and sampling.
std::vector<Study> paperStudies() {
  return {
      {"trajectory", "Trajectory generation (paper: baseline vs joint optimisation vs yaw-aware A* initialisation)",
       "agent.planner.trajectory.mode", {"baseline", "constrained", "astar"}},
      {"pair_evaluation", "Viewpoint-pair evaluation (paper Table 1: no / overlap / heuristic)", "exploration.pairs.evaluation",
       {"none", "overlap", "heuristic"}},
      {"sampling", "Viewpoint-pair sampling (uniform / line / combined)", "exploration.pairs.mode", {"uniform", "line", "combined"}},
      {"fleet", "Fleet exploration (paper Table 6: one drone; the base node against the distributed RACER-like baseline)",
       "--uavs --fleet", {"1", "2 base", "3 base", "2 racer", "3 racer"}, mission::DepthSource::kOracle, true},
  };
}

struct Metric {
  const char* label;
  std::vector<const char*> path;
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> m = {
      {"time [s]", {"exploration_time_s"}},
      {"explored", {"explored_fraction"}},
      {"path [m]", {"path_length_m"}},
      {"avg v [m/s]", {"avg_velocity_mps"}},
      {"energy", {"energy"}},
      {"FoV violation [s]", {"fov_violation_s"}},
      {"collisions", {"collisions"}},
      {"min separation [m]", {"min_separation_m"}},
      {"AHD [m]", {"map", "ahd_m"}},
      {"ACC@0.2m", {"map", "acc"}},
      {"COV@0.2m", {"map", "cov"}},
      {"planning median [ms]", {"planning_ms", "median"}},
  };
  return m;
}

double lookup(const nlohmann::json& j, const std::vector<const char*>& path) {
  const nlohmann::json* node = &j;
  for (const char* k : path) {
    if (!node->contains(k)) return std::nan("");  // e.g. min_separation_m of a single drone
    node = &(*node)[k];
  }
  return node->is_number() ? node->get<double>() : std::nan("");
}

}  // namespace

void addExperimentsCommand(CLI::App& app) {
  struct Options {
    std::string scene = "industrial";
    int seeds = 5;
    double max_sim_time_s = MissionOptions{}.max_sim_time_s;
    int jobs = 2;
    std::vector<std::string> only;
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("experiments", "Run the paper's comparisons over several seeds and tabulate them");
  cmd->add_option("--scene", opts->scene, "Scene of every study")->capture_default_str();
  cmd->add_option("--seeds", opts->seeds, "Seeds per setting (1..N)")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--max-sim-time", opts->max_sim_time_s, "Time limit of each mission (s)")->capture_default_str()->check(positiveFiniteNumber());
  cmd->add_option("--jobs", opts->jobs, "Missions run at once")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--study", opts->only, "Run only these studies (trajectory, pair_evaluation, sampling, fleet)");
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    std::vector<Study> studies;
    for (const Study& s : paperStudies()) {
      if (opts->only.empty() || std::find(opts->only.begin(), opts->only.end(), s.name) != opts->only.end()) studies.push_back(s);
    }
    for (const std::string& name : opts->only) {
      if (std::none_of(studies.begin(), studies.end(), [&](const Study& s) { return s.name == name; })) {
        throw InputError("--study " + name + ": expected trajectory, pair_evaluation, sampling or fleet");
      }
    }
    struct Run {
      const Study* study;
      std::string value;
      int seed;
      nlohmann::json summary;
      std::string error;
    };
    std::vector<Run> runs;
    for (const Study& s : studies)
      for (const std::string& v : s.values)
        for (int seed = 1; seed <= opts->seeds; ++seed) runs.push_back({&s, v, seed, {}, {}});
    // Every configuration is built (and rejected, if bad) before any mission flies.
    std::vector<AppConfig> configs;
    for (const Run& r : runs) {
      ParamDocument doc = opts->config.load();
      doc.set("sim.seed=" + std::to_string(r.seed));
      if (!r.study->fleet) doc.set(r.study->key + "=" + r.value);
      if (r.study->name == "pair_evaluation" && r.value == "none") doc.set("agent.periodic_pair_spacing_m=0.5");
      configs.push_back(readParams<AppConfig>(doc));
    }
    const std::filesystem::path out(opts->out);
    makeOutputDir(out);
    std::atomic<std::size_t> next{0};
    std::mutex print;
    auto worker = [&] {
      for (std::size_t i = next++; i < runs.size(); i = next++) {
        Run& r = runs[i];
        try {
          MissionOptions mo;
          mo.scene = opts->scene;
          mo.max_sim_time_s = opts->max_sim_time_s;
          mo.depth = r.study->depth;
          if (r.study->fleet) applyFleetValue(r.value, mo);
          SimMission mission(configs[i], mo);
          std::string folder = r.value;
          std::replace(folder.begin(), folder.end(), ' ', '_');
          const std::filesystem::path run_dir = out / r.study->name / (folder + "_seed" + std::to_string(r.seed));
          std::filesystem::create_directories(run_dir);
          mission.recordTo(run_dir / "mission.mcap");
          mission.run();
          mission.writeOutputs(run_dir);
          r.summary = mission.summary();
        } catch (const std::exception& e) {
          r.error = e.what();
        }
        std::lock_guard lock(print);
        std::printf("[%zu/%zu] %s = %s, seed %d: %s\n", i + 1, runs.size(), r.study->key.c_str(), r.value.c_str(), r.seed,
                    r.error.empty() ? "done" : r.error.c_str());
        std::fflush(stdout);
      }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < opts->jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();

    nlohmann::json results = nlohmann::json::array();
    std::ofstream md(out / "results.md");
    md << "# Experiments\n\nScene `" << opts->scene << "`, seeds 1-" << opts->seeds << ", missions cut at " << opts->max_sim_time_s
       << " s of simulated time; mean ± std over the seeds (docs/metrics.md). Command: `parallax experiments --scene "
       << opts->scene << " --seeds " << opts->seeds << " --max-sim-time " << opts->max_sim_time_s << " --out " << opts->out << "`.\n";
    for (const Study& s : studies) {
      md << "\n## " << s.title << "\n\n| `" << s.key << "` |";
      for (const Metric& m : metrics()) md << ' ' << m.label << " |";
      md << "\n|---|";
      for (std::size_t k = 0; k < metrics().size(); ++k) md << "---|";
      md << '\n';
      for (const std::string& v : s.values) {
        md << "| " << v << " |";
        nlohmann::json row = {{"study", s.name}, {"value", v}};
        for (const Metric& m : metrics()) {
          std::vector<double> xs;
          for (const Run& r : runs) {
            if (r.study != &s || r.value != v || !r.error.empty()) continue;
            const double x = lookup(r.summary, m.path);
            if (!std::isnan(x)) xs.push_back(x);
          }
          double mean = 0.0, var = 0.0;
          for (double x : xs) mean += x / double(xs.size());
          for (double x : xs) var += (x - mean) * (x - mean) / double(std::max<std::size_t>(1, xs.size() - 1));
          char cell[64];
          std::snprintf(cell, sizeof cell, " %.3g ± %.2g |", mean, std::sqrt(var));
          md << (xs.empty() ? std::string(" - |") : std::string(cell));
          row[m.label] = {{"mean", mean}, {"std", std::sqrt(var)}, {"n", xs.size()}};
        }
        md << '\n';
        results.push_back(row);
      }
    }
    std::ofstream(out / "results.json") << results.dump(2) << '\n';
    std::printf("%zu missions -> %s\n", runs.size(), (out / "results.md").string().c_str());
    for (const Run& r : runs) {
      if (!r.error.empty()) throw InputError("a mission failed: " + r.error);
    }
  });
}

}  // namespace parallax::app
