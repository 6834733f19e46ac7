// parallax export LOG.mcap --out DIR: a mission's log as the files other tools open (TUM for
// evo, CSV with fixed headers, the map as OctoMap .bt and PLY, summary.json, config.yaml). A
// log cut by a kill or a full disk exports up to its last whole chunk, and says so.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/app_context.h"
#include "app/output_files.h"
#include "app/trajectory_io.h"
#include "core/common/errors.h"
#include "core/recording/mcap_reader.h"

namespace parallax::app {
namespace {

struct ExportedLog {
  std::map<std::string, std::vector<eval::StampedPose>> trajectories;  // file name -> poses
  std::map<std::string, std::vector<mission::PlanningStep>> planning;  // file name -> steps
  std::vector<std::array<double, 3>> explored;                         // t, known m^3, explored fraction
  std::vector<std::pair<double, std::string>> log_lines;               // merged, by time
  std::vector<std::string> skipped_topics;
};

// "/uav2/pose/truth" -> 2 and "pose/truth"; -1 for other topics.
int droneOf(const std::string& topic, std::string* rest) {
  if (topic.rfind("/uav", 0) != 0) return -1;
  const std::size_t slash = topic.find('/', 4);
  if (slash == std::string::npos) return -1;
  try {
    const int k = std::stoi(topic.substr(4, slash - 4));
    *rest = topic.substr(slash + 1);
    return k;
  } catch (const std::exception&) {
    return -1;
  }
}

std::string suffixOf(int uav) { return uav == 0 ? "" : "_uav" + std::to_string(uav); }

double seconds(const nlohmann::json& stamp) {
  return stamp.at("sec").get<double>() + 1e-9 * stamp.at("nsec").get<double>();
}

eval::StampedPose poseOf(const nlohmann::json& m) {
  const auto& p = m.at("pose").at("position");
  const auto& q = m.at("pose").at("orientation");
  eval::StampedPose out;
  out.t_s = seconds(m.at("timestamp"));
  out.T_W_B = Pose::Identity();
  out.T_W_B.linear() =
      Eigen::Quaterniond(q.at("w").get<double>(), q.at("x").get<double>(), q.at("y").get<double>(), q.at("z").get<double>())
          .normalized()
          .toRotationMatrix();
  out.T_W_B.translation() = Vec3(p.at("x").get<double>(), p.at("y").get<double>(), p.at("z").get<double>());
  return out;
}

void collect(const recording::McapMessage& message, ExportedLog& out) {
  const std::string& topic = message.channel->topic;
  const nlohmann::json m = nlohmann::json::parse(message.data);
  std::string rest;
  const int uav = droneOf(topic, &rest);
  if (uav >= 0 && rest == "pose/estimate") {
    out.trajectories["estimate" + suffixOf(uav) + ".tum"].push_back(poseOf(m));
  } else if (uav >= 0 && rest == "pose/truth") {
    out.trajectories["groundtruth" + suffixOf(uav) + ".tum"].push_back(poseOf(m));
  } else if ((uav >= 0 && rest == "log") || topic == "/base/log") {
    out.log_lines.emplace_back(seconds(m.at("timestamp")), m.at("message").get<std::string>());
  } else if (uav >= 0 && rest == "planning") {
    mission::PlanningStep step;
    step.sim_time_s = m.at("sim_time_s").get<double>();
    step.outcome = m.at("outcome").get<std::string>();
    step.frontier_id = m.at("frontier_id").get<int>();
    planning::PlanningTiming& t = step.timing;
    t.total_ms = m.at("total_ms").get<double>();
    t.tour_ms = m.at("tour_ms").get<double>();
    t.refine_ms = m.at("refine_ms").get<double>();
    t.search_ms = m.at("search_ms").get<double>();
    t.optimise_ms = m.at("optimise_ms").get<double>();
    t.check_ms = m.at("check_ms").get<double>();
    t.plans = m.at("plans").get<int>();
    t.expansions = m.at("expansions").get<int>();
    out.planning["planning" + suffixOf(uav) + ".csv"].push_back(step);
  } else if (topic == "/mission/explored") {
    out.explored.push_back({{m.at("sim_time_s").get<double>(), m.at("known_volume_m3").get<double>(),
                             m.at("explored_fraction").get<double>()}});
  } else if (std::find(out.skipped_topics.begin(), out.skipped_topics.end(), topic) == out.skipped_topics.end()) {
    out.skipped_topics.push_back(topic);
  }
}

}  // namespace

void addExportCommand(CLI::App& app) {
  struct Options {
    std::string log;
    std::string out;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Write a mission's log (mission.mcap) as TUM, CSV, PLY, .bt and JSON files");
  cmd->add_option("log", opts->log, "The mission's log (mission.mcap)")->required();
  cmd->add_option("--out", opts->out, "Output folder (created; must be empty unless --force)")->required();
  cmd->add_flag("--force", opts->force, "Empty a non-empty --out folder first");
  cmd->callback([opts] {
    recording::McapReader reader(opts->log);
    const std::filesystem::path out(opts->out);
    prepareOutputDir(out, opts->force);
    ExportedLog exported;
    std::string bad_message;
    const recording::McapReadReport report = reader.read([&](const recording::McapMessage& m) {
      if (m.channel->message_encoding != "json") return;
      try {
        collect(m, exported);
      } catch (const std::exception& e) {  // one bad message is named, the rest still exports
        if (bad_message.empty()) bad_message = m.channel->topic + " at t = " + std::to_string(1e-9 * double(m.log_time_ns)) + " s: " + e.what();
      }
    });
    for (const auto& [name, poses] : exported.trajectories) {
      const std::string_view what = name.rfind("groundtruth", 0) == 0 ? "ground truth body pose" : "estimated body pose";
      writeAtomically(out / name, [&](const auto& p) { writePoseTum(poses, p, what); });
    }
    for (const auto& [name, steps] : exported.planning) {
      writeAtomically(out / name, [&](const auto& p) { writePlanningSteps(steps, p); });
    }
    if (!exported.explored.empty()) {
      writeText(out / "explored.csv", [&](std::ostream& f) {  // the header and format of `run`'s explored.csv
        f << "sim_time_s,known_volume_m3,explored_fraction\n";
        for (const auto& c : exported.explored) f << c[0] << ',' << c[1] << ',' << c[2] << '\n';
      });
    }
    std::stable_sort(exported.log_lines.begin(), exported.log_lines.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    writeText(out / "log.txt", [&](std::ostream& f) {
      for (const auto& [t, line] : exported.log_lines) f << line << '\n';
    });
    for (const recording::McapAttachment& a : reader.attachments()) {
      if (a.name.find('/') != std::string::npos || a.name.empty() || a.name[0] == '.') continue;  // never outside --out
      writeText(out / a.name, [&](std::ostream& f) { f.write(a.data.data(), static_cast<std::streamsize>(a.data.size())); });
    }
    std::printf("%s: %llu messages in %llu chunks%s\n", opts->log.c_str(), static_cast<unsigned long long>(report.messages),
                static_cast<unsigned long long>(report.chunks), report.complete ? ", complete" : "");
    if (!report.complete) {
      std::printf("the log is incomplete: %s; exported what it holds up to byte %llu of %llu\n", report.stopped_because.c_str(),
                  static_cast<unsigned long long>(report.readable_bytes), static_cast<unsigned long long>(report.file_bytes));
    }
    for (const auto& topic : exported.skipped_topics) std::printf("not exported: %s (no file format for it yet)\n", topic.c_str());
    if (!bad_message.empty()) std::printf("a message that could not be read was left out: %s\n", bad_message.c_str());
    std::printf("-> %s\n", out.string().c_str());
    if (report.messages == 0 && reader.attachments().empty()) throw FileError(opts->log + ": nothing in the log could be read (" + report.stopped_because + ")");
  });
}

}  // namespace parallax::app
