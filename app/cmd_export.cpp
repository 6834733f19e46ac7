// parallax export LOG.mcap --out DIR: a mission's log as the files other tools open (TUM for
// evo, CSV with fixed headers, the map as OctoMap .bt and PLY, summary.json, config.yaml). A
// log cut by a kill or a full disk exports up to its last whole chunk, and says so.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "app/app_context.h"
#include "app/colmap_export.h"
#include "app/log_messages.h"
#include "core/record/output_files.h"
#include "core/record/trajectory_files.h"
#include "core/common/errors.h"
#include "core/map/point_cloud_ply.h"
#include "core/mission/fleet_log_line.h"
#include "core/recording/base64.h"
#include "core/recording/mcap_reader.h"

namespace parallax::app {
namespace {

struct ExportedLog {
  std::map<std::string, std::vector<eval::StampedPose>> trajectories;  // file name -> poses
  std::map<std::string, std::vector<mission::PlanningStep>> planning;  // file name -> steps
  std::vector<std::array<double, 3>> explored;                         // t, known m^3, explored fraction
  std::vector<std::tuple<double, int, std::string>> log_lines;        // time, drone (-1: base), line
  std::map<std::string, std::vector<std::string>> telemetry;           // file name -> CSV rows
  double occupied_t_s = -1.0;  // the latest /map/occupied: a cut log's map
  std::string occupied_cloud;
  LoggedPairs pairs;
  std::map<std::pair<int, std::uint64_t>, std::size_t> pair_of_request;  // (uav, request id) -> index in pairs
  std::map<int, std::size_t> last_answered;  // uav -> the pair of its latest /pair/depth (its points follow it)
  std::vector<std::string> skipped_topics;
};

eval::StampedPose stampedPoseOf(const nlohmann::json& m) { return {secondsOf(m.at("timestamp")), poseOf(m.at("pose"))}; }

std::string suffixOf(int uav) { return uav == 0 ? "" : "_uav" + std::to_string(uav); }

// A text field of a CSV row (RFC 4180): quoted, inner quotes doubled.
std::string csvText(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A parallax.Telemetry message as a row of kTelemetryHeader's columns.
std::string telemetryRow(const nlohmann::json& m) {
  std::ostringstream f;
  f.precision(9);
  f << m.at("sim_time_s").get<double>() << ',' << csvText(m.at("phase").get<std::string>()) << ','
    << csvText(m.at("task").get<std::string>()) << ',' << csvText(m.at("link").get<std::string>()) << ','
    << csvText(m.at("odometry").get<std::string>()) << ',' << (m.at("paused").get<bool>() ? 1 : 0) << ','
    << m.at("height_m").get<double>() << ',' << m.at("battery_percent").get<double>() << ',' << m.at("speed_mps").get<double>() << ','
    << m.at("target_frontier").get<int>() << ',' << m.at("pairs_completed").get<int>() << ',' << m.at("explored_m3").get<double>();
  return f.str();
}

void collectPair(const std::string& rest, int uav, const recording::McapMessage& message, const nlohmann::json& m, ExportedLog& out) {
  if (rest == "pair/still") {
    if (m.at("format").get<std::string>() != "jpeg") throw InputError("a still that is not a JPEG");
    out.pairs.stills[{uav, message.sequence}] = {secondsOf(m.at("timestamp")), bytesOf(m)};
  } else if (rest == "pair/request") {
    LoggedPair p = depthRequestOf(m, uav, logTimeOf(message));
    out.pair_of_request[{uav, p.request_id}] = out.pairs.pairs.size();
    out.pairs.pairs.push_back(std::move(p));
  } else if (rest == "pair/depth") {
    const auto it = out.pair_of_request.find({uav, m.at("request_id").get<std::uint64_t>()});
    if (it == out.pair_of_request.end()) return;  // its request is before a cut we started after (never, from the front)
    LoggedPair& p = out.pairs.pairs[it->second];
    p.answered = true;
    p.status = m.at("status").get<std::string>();
    p.valid_fraction = m.at("valid_fraction").get<double>();
    out.last_answered[uav] = it->second;
  } else if (rest == "pair/points") {
    const auto it = out.last_answered.find(uav);
    if (it == out.last_answered.end()) return;
    // The cloud's points back in the reference camera's frame.
    const Pose T_C_W = poseOf(m.at("pose")).inverse();
    std::vector<Vec3>& points = out.pairs.pairs[it->second].points_C;
    points.clear();
    for (const Vec3& p_W : pointsOf(m).points) points.push_back(T_C_W * p_W);
    out.last_answered.erase(it);
  }
}

void collect(const recording::McapMessage& message, ExportedLog& out) {
  const std::string& topic = message.channel->topic;
  const nlohmann::json m = nlohmann::json::parse(message.data);
  std::string rest;
  const int uav = droneOfTopic(topic, &rest);
  if (uav >= 0 && rest == "pose/estimate") {
    out.trajectories["estimate" + suffixOf(uav) + ".tum"].push_back(stampedPoseOf(m));
  } else if (uav >= 0 && rest == "pose/truth") {
    out.trajectories["groundtruth" + suffixOf(uav) + ".tum"].push_back(stampedPoseOf(m));
  } else if ((uav >= 0 && rest == "log") || topic == "/base/log") {
    out.log_lines.emplace_back(secondsOf(m.at("timestamp")), uav, m.at("message").get<std::string>());
  } else if (uav >= 0 && rest == "planning") {
    mission::PlanningStep step;
    step.sim_time_s = m.at("sim_time_s").get<double>();
    const std::string outcome = m.at("outcome").get<std::string>();
    const auto value = enumValue<planning::PlanningOutcome>(outcome, planning::kPlanningOutcomeNames);
    if (!value) throw InputError("a planning step of unknown outcome '" + outcome + "'");
    step.outcome = *value;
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
  } else if (topic == "/map/occupied") {
    const double t = logTimeOf(message);
    if (t >= out.occupied_t_s) {
      out.occupied_t_s = t;
      out.occupied_cloud = std::string(message.data);
    }
  } else if (uav >= 0 && rest == "telemetry") {
    out.telemetry["telemetry" + suffixOf(uav) + ".csv"].push_back(telemetryRow(m));
  } else if (uav >= 0 && rest.rfind("pair/", 0) == 0) {
    collectPair(rest, uav, message, m, out);
  } else if (topic == "/mission/explored") {
    out.explored.push_back({{m.at("sim_time_s").get<double>(), m.at("known_volume_m3").get<double>(),
                             m.at("explored_fraction").get<double>()}});
  } else if (std::find(out.skipped_topics.begin(), out.skipped_topics.end(), topic) == out.skipped_topics.end()) {
    out.skipped_topics.push_back(topic);
  }
}


constexpr std::string_view kTelemetryHeader =
    "sim_time_s,phase,task,link,odometry,paused,height_m,battery_percent,speed_mps,target_frontier,pairs_completed,explored_m3";

void writeTelemetryCsv(const std::vector<std::string>& rows, const std::filesystem::path& path) {
  record::writeText(path, [&](std::ostream& f) {
    f << kTelemetryHeader << '\n';
    for (const std::string& row : rows) f << row << '\n';
  });
}

}  // namespace

void addExportCommand(CLI::App& app) {
  struct Options {
    std::string log;
    std::string out;
    bool force = false;
    int points_per_depth = 200;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Write a mission's log (mission.mcap) as TUM, CSV, PLY, .bt, JSON and a COLMAP model of its pairs");
  cmd->add_option("log", opts->log, "The mission's log (mission.mcap)")->required();
  cmd->add_option("--out", opts->out, "Output folder (created; must be empty unless --force)")->required();
  cmd->add_flag("--force", opts->force, "Empty a non-empty --out folder first");
  cmd->add_option("--colmap-points", opts->points_per_depth, "3D points of COLMAP's model per depth image")
      ->check(CLI::Range(1, 100000));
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
        if (bad_message.empty()) bad_message = m.channel->topic + " at t = " + std::to_string(logTimeOf(m)) + " s: " + e.what();
      }
    });
    for (const auto& [name, poses] : exported.trajectories) {
      const std::string_view what = name.rfind("groundtruth", 0) == 0 ? "ground truth body pose" : "estimated body pose";
      record::writeAtomically(out / name, [&](const auto& p) { record::writePoseTum(poses, p, what); });
    }
    for (const auto& [name, steps] : exported.planning) {
      record::writeAtomically(out / name, [&](const auto& p) { record::writePlanningSteps(steps, p); });
    }
    if (!exported.explored.empty()) {
      record::writeText(out / "explored.csv", [&](std::ostream& f) {  // the header and format of `run`'s explored.csv
        f << "sim_time_s,known_volume_m3,explored_fraction\n";
        for (const auto& c : exported.explored) f << c[0] << ',' << c[1] << ',' << c[2] << '\n';
      });
    }
    std::stable_sort(exported.log_lines.begin(), exported.log_lines.end(),
                     [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
    // A fleet's lines name their source, as `run`'s log.txt does.
    bool fleet = false;
    for (const auto& [name, entries] : reader.metadata()) {
      if (const auto it = entries.find("uavs"); name == "mission" && it != entries.end()) fleet = it->second != "1";
    }
    record::writeText(out / "log.txt", [&](std::ostream& f) {
      for (const auto& [t, uav, line] : exported.log_lines) f << (fleet ? mission::fleetLogLine(line, uav) : line) << '\n';
    });
    for (const auto& [name, rows] : exported.telemetry) writeTelemetryCsv(rows, out / name);
    if (!exported.pairs.pairs.empty()) {
      writePairsCsv(exported.pairs, out / "pairs.csv");
    }
    if (exported.pairs.stills.empty() && !exported.pairs.pairs.empty()) {
      std::printf("colmap: not written: the log holds no views (a mission on the oracle's depth renders none)\n");
    } else if (!exported.pairs.pairs.empty()) {
      const ColmapExportStats colmap = writeColmapModel(exported.pairs, out / "colmap", opts->points_per_depth);
      std::printf("colmap: %zu images, %zu points, %zu observations", colmap.images, colmap.points, colmap.observations);
      if (colmap.views_without_image > 0) std::printf(" (%zu views without their image in the log)", colmap.views_without_image);
      std::printf("\n");
    }
    for (const recording::McapAttachment& a : reader.attachments()) {
      if (a.name.find('/') != std::string::npos || a.name.empty() || a.name[0] == '.') continue;  // never outside --out
      record::writeText(out / a.name, [&](std::ostream& f) { f.write(a.data.data(), static_cast<std::streamsize>(a.data.size())); });
    }
    std::printf("%s: %llu messages in %llu chunks%s\n", opts->log.c_str(), static_cast<unsigned long long>(report.messages),
                static_cast<unsigned long long>(report.chunks), report.complete ? ", complete" : "");
    if (!report.complete) {
      std::printf("the log is incomplete: %s; exported what it holds up to byte %llu of %llu\n", report.stopped_because.c_str(),
                  static_cast<unsigned long long>(report.readable_bytes), static_cast<unsigned long long>(report.file_bytes));
    }
    const bool has_map = std::any_of(reader.attachments().begin(), reader.attachments().end(),
                                     [](const recording::McapAttachment& a) { return a.name == "map.ply"; });
    if (!has_map && exported.occupied_t_s >= 0.0) {
      // A log cut before its final map: the occupied voxels it last recorded (every
      // recording.map_period_s).
      const std::vector<Vec3> voxels = pointsOf(nlohmann::json::parse(exported.occupied_cloud)).points;
      double z_low = 0.0, z_high = 1.0;
      for (const Vec3& p : voxels) {
        z_low = std::min(z_low, p.z());
        z_high = std::max(z_high, p.z());
      }
      char comment[96];
      std::snprintf(comment, sizeof comment, "occupied voxel centres at t = %.1f s (the log ends before the final map)", exported.occupied_t_s);
      record::writeAtomically(out / "map.ply", [&](const auto& p) { map::writePointCloudPly(p, voxels, comment, z_low, z_high); });
      std::printf("map.ply: the %zu occupied voxels recorded at t = %.1f s (the log ends before the final map)\n", voxels.size(),
                  exported.occupied_t_s);
    }
    for (const auto& topic : exported.skipped_topics) std::printf("not exported: %s (no file format for it yet)\n", topic.c_str());
    if (!bad_message.empty()) std::printf("a message that could not be read was left out: %s\n", bad_message.c_str());
    std::printf("-> %s\n", out.string().c_str());
    if (report.messages == 0 && reader.attachments().empty()) throw FileError(opts->log + ": nothing in the log could be read (" + report.stopped_because + ")");
  });
}

}  // namespace parallax::app
