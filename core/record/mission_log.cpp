#include "core/record/mission_log.h"

#include <nlohmann/json.hpp>

#include <bit>
#include <array>
#include <cmath>
#include <cstring>

#include "core/recording/base64.h"

namespace parallax::record {
namespace {

using recording::McapChannelId;
using recording::McapSchemaId;

// Foxglove's well-known schemas (https://docs.foxglove.dev/docs/sdk/schemas), as JSON schemas.
constexpr std::string_view kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";

std::string poseInFrameSchema() {
  return std::string(R"({"title":"foxglove.PoseInFrame","description":"A timestamped pose for an object or reference frame in 3D space","type":"object","properties":{"timestamp":)") +
         std::string(kTimeSchema) +
         R"(,"frame_id":{"type":"string"},"pose":{"type":"object","properties":{"position":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}})";
}

std::string logSchema() {
  return std::string(R"({"title":"foxglove.Log","description":"A log message","type":"object","properties":{"timestamp":)") +
         std::string(kTimeSchema) +
         R"(,"level":{"type":"integer","description":"0 unknown, 1 debug, 2 info, 3 warning, 4 error, 5 fatal"},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer","minimum":0}}})";
}

std::string compressedImageSchema() {
  return std::string(R"({"title":"foxglove.CompressedImage","description":"A compressed image","type":"object","properties":{"timestamp":)") +
         std::string(kTimeSchema) +
         R"(,"frame_id":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"},"format":{"type":"string","description":"Image format: jpeg, png, webp or avif"}}})";
}

constexpr std::string_view kPoseSchema =
    R"({"type":"object","properties":{"position":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";

std::string pointCloudSchema() {
  return std::string(R"({"title":"foxglove.PointCloud","description":"A collection of N-dimensional points, which may contain additional fields with information like normals, intensity, etc.","type":"object","properties":{"timestamp":)") +
         std::string(kTimeSchema) + R"(,"frame_id":{"type":"string"},"pose":)" + std::string(kPoseSchema) +
         R"(,"point_stride":{"type":"integer","minimum":0},"fields":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"offset":{"type":"integer","minimum":0},"type":{"type":"integer","description":"foxglove.NumericType: 7 FLOAT32"}}}},"data":{"type":"string","contentEncoding":"base64"}}})";
}

// A JSON schema's "enum" list: the names of an enumeration's table.
template <class E>
std::string enumList(EnumNames<E> names) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [name, value] : names) list.push_back(std::string(name));
  return list.dump();
}

std::string operatorActionSchema() {
  return std::string(R"json({"title":"parallax.OperatorAction","description":"A command the operator gave a drone","type":"object","properties":{"sim_time_s":{"type":"number"},"uav":{"type":"integer"},"command":{"type":"string","enum":)json") +
         enumList<mission::OperatorCommand>(mission::kOperatorCommandNames) +
         R"json(},"region_min":{"type":"array","items":{"type":"number"},"description":"set_region: the ground region's corner (x, y) [m]"},"region_max":{"type":"array","items":{"type":"number"}}},"required":["sim_time_s","uav","command"]})json";
}

std::string depthRequestSchema() {
  return std::string(R"json({"title":"parallax.DepthRequest","description":"A viewpoint pair (or a single view) sent to the depth estimator: its views' frames and the odometry's camera poses (optical frame: x right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel)","type":"object","properties":{"request_id":{"type":"integer"},"reference":{"type":"object","properties":{"sequence":{"type":"integer"},"timestamp":)json") +
         std::string(kTimeSchema) + R"(,"T_W_C":)" + std::string(kPoseSchema) +
         R"json(}},"other":{"type":"object","properties":{"sequence":{"type":"integer"},"timestamp":)json" + std::string(kTimeSchema) +
         R"(,"T_W_C":)" + std::string(kPoseSchema) +
         R"json(}},"camera":{"type":"object","properties":{"width":{"type":"integer"},"height":{"type":"integer"},"fx":{"type":"number"},"fy":{"type":"number"},"cx":{"type":"number"},"cy":{"type":"number"}}},"kind":{"type":"string","enum":)json" + enumList<perception::PairKind>(perception::kPairKindNames) +
         R"json(,"description":"why the drone asked for depth"},"frontier_id":{"type":"integer","description":"the planned pair's frontier; -1: not at a frontier"}}})json";
}

std::string depthResultSchema() {
  return std::string(R"json({"title":"parallax.DepthResult","description":"The depth estimator's answer to a request","type":"object","properties":{"request_id":{"type":"integer"},"timestamp":)json") +
         std::string(kTimeSchema) +
         R"json(,"status":{"type":"string","enum":)json" + enumList<perception::DepthStatus>(perception::kDepthStatusNames) + R"json(},"detail":{"type":"string"},"valid_fraction":{"type":"number"},"surface_points":{"type":"integer","description":"points in the decimated cloud on /uavN/pair/points"},"cloud_stride_px":{"type":"integer","description":"the cloud holds every n-th pixel of every n-th row, from n/2"}}})json";
}

std::string sceneUpdateSchema() {
  // The parts of foxglove.SceneUpdate this log uses (entities with lines and spheres); the
  // well-known name is what Foxglove's 3D panel reads.
  const std::string vec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
  const std::string color = R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
  return std::string(R"({"title":"foxglove.SceneUpdate","description":"An update to the entities displayed in a 3D scene","type":"object","properties":{"deletions":{"type":"array","items":{"type":"object","properties":{"timestamp":)") +
         std::string(kTimeSchema) + R"(,"type":{"type":"integer","description":"0 MATCHING_ID, 1 ALL"},"id":{"type":"string"}}}},"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)" +
         std::string(kTimeSchema) + R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + std::string(kTimeSchema) +
         R"(,"frame_locked":{"type":"boolean"},"lines":{"type":"array","items":{"type":"object","properties":{"type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},"pose":)" +
         std::string(kPoseSchema) + R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" + vec3 +
         R"(},"color":)" + color + R"(}}},"spheres":{"type":"array","items":{"type":"object","properties":{"pose":)" + std::string(kPoseSchema) +
         R"(,"size":)" + vec3 + R"(,"color":)" + color + R"(}}}}}}}})";
}

constexpr std::string_view kTelemetrySchema =
    R"json({"title":"parallax.Telemetry","description":"A drone's state as the operator sees it","type":"object","properties":{"sim_time_s":{"type":"number"},"phase":{"type":"string"},"task":{"type":"string"},"link":{"type":"string"},"odometry":{"type":"string"},"paused":{"type":"boolean"},"height_m":{"type":"number"},"battery_percent":{"type":"number"},"speed_mps":{"type":"number"},"target_frontier":{"type":"integer"},"pairs_completed":{"type":"integer"},"explored_m3":{"type":"number"}}})json";

constexpr std::string_view kPlanningSchema =
    R"json({"title":"parallax.PlanningStep","description":"One planning step of a drone's agent (planning.csv)","type":"object","properties":{"sim_time_s":{"type":"number"},"outcome":{"type":"string"},"frontier_id":{"type":"integer"},"total_ms":{"type":"number","description":"wall time of the step"},"tour_ms":{"type":"number"},"refine_ms":{"type":"number"},"search_ms":{"type":"number"},"optimise_ms":{"type":"number"},"check_ms":{"type":"number"},"plans":{"type":"integer"},"expansions":{"type":"integer"}}})json";
constexpr std::string_view kExploredSchema =
    R"json({"title":"parallax.Explored","description":"The explored curve (explored.csv)","type":"object","properties":{"sim_time_s":{"type":"number"},"known_volume_m3":{"type":"number"},"explored_fraction":{"type":"number","minimum":0,"maximum":1}}})json";

std::uint64_t nanoseconds(double t_s) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, t_s) * 1e9)); }

nlohmann::json stamp(double t_s) {
  const std::uint64_t ns = nanoseconds(t_s);
  return {{"sec", ns / 1'000'000'000ULL}, {"nsec", ns % 1'000'000'000ULL}};
}

nlohmann::json poseJson(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Vec3 p = T.translation();
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

template <class T>
void appendLittleEndian(std::string& out, T value) {
  static_assert(std::endian::native == std::endian::little, "the clouds' bytes are the host's");
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof value);
}

// foxglove.PointCloud: float32 x y z per point in the frame of `T_W_F`, then (when `ids` is
// given) uint32 id and uint8 flag.
struct PointTags {
  const std::vector<std::uint32_t>* ids = nullptr;
  const std::vector<std::uint8_t>* flags = nullptr;
  const char* id_name = "id";
  const char* flag_name = "flag";
};

nlohmann::json pointCloud(double t_s, const Pose& T_W_F, const std::vector<Vec3>& points, const PointTags& tags) {
  constexpr int kUint8 = 1, kUint32 = 5, kFloat32 = 7;  // foxglove.NumericType
  const bool tagged = tags.ids && tags.flags;
  const int stride = tagged ? 17 : 12;
  std::string data;
  data.reserve(points.size() * static_cast<std::size_t>(stride));
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) appendLittleEndian(data, static_cast<float>(points[i][k]));
    if (tagged) {
      appendLittleEndian(data, (*tags.ids)[i]);
      appendLittleEndian(data, (*tags.flags)[i]);
    }
  }
  nlohmann::json fields = {{{"name", "x"}, {"offset", 0}, {"type", kFloat32}},
                           {{"name", "y"}, {"offset", 4}, {"type", kFloat32}},
                           {{"name", "z"}, {"offset", 8}, {"type", kFloat32}}};
  if (tagged) {
    fields.push_back({{"name", tags.id_name}, {"offset", 12}, {"type", kUint32}});
    fields.push_back({{"name", tags.flag_name}, {"offset", 16}, {"type", kUint8}});
  }
  return {{"timestamp", stamp(t_s)}, {"frame_id", "world"}, {"pose", poseJson(T_W_F)},
          {"point_stride", stride}, {"fields", std::move(fields)}, {"data", recording::base64Encode(data)}};
}

nlohmann::json point(const Vec3& p) { return {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}; }

// The drones' colours in the 3D panel (as the desktop app's fleet: blue, orange, green, red, …).
nlohmann::json droneColour(int uav) {
  static constexpr std::array<std::array<double, 3>, 6> kColours{{{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17},
                                                                 {0.84, 0.15, 0.16}, {0.58, 0.4, 0.74}, {0.55, 0.34, 0.29}}};
  const auto& c = kColours[static_cast<std::size_t>(uav) % kColours.size()];
  return {{"r", c[0]}, {"g", c[1]}, {"b", c[2]}, {"a", 1.0}};
}

std::string droneName(int uav) { return uav < 0 ? "base" : "uav" + std::to_string(uav); }

// foxglove.Log's level INFO: the agents' and the base node's log lines carry no level yet.
constexpr int kInfoLevel = 2;

}  // namespace

void MissionLogParams::visit(ParamVisitor& v) {
  visitGroup(v, "file", file);
  v.value("pose_period_s", pose_period_s, ParamRange::between(0.005, 10.0));
  v.value("still_jpeg_quality", still_jpeg_quality, ParamRange::between(1, 100));
  v.value("depth_cloud_stride_px", depth_cloud_stride_px, ParamRange::between(1, 64));
  v.value("scene_period_s", scene_period_s, ParamRange::between(0.1, 60.0));
  v.value("map_period_s", map_period_s, ParamRange::between(0.1, 600.0));
}

void MissionLogParams::validate() const {
  validateGroup("file", file);
}

MissionLog::MissionLog(const std::filesystem::path& path, const MissionLogParams& params, int uavs,
                       const std::map<std::string, std::string>& mission_metadata, std::string_view config_yaml)
    : params_(params), writer_(path, params.file, "", "parallax") {
  const McapSchemaId pose = writer_.addSchema("foxglove.PoseInFrame", "jsonschema", poseInFrameSchema());
  const McapSchemaId log = writer_.addSchema("foxglove.Log", "jsonschema", logSchema());
  const McapSchemaId planning = writer_.addSchema("parallax.PlanningStep", "jsonschema", std::string(kPlanningSchema));
  const McapSchemaId explored = writer_.addSchema("parallax.Explored", "jsonschema", std::string(kExploredSchema));
  const McapSchemaId image = writer_.addSchema("foxglove.CompressedImage", "jsonschema", compressedImageSchema());
  const McapSchemaId request = writer_.addSchema("parallax.DepthRequest", "jsonschema", depthRequestSchema());
  const McapSchemaId result = writer_.addSchema("parallax.DepthResult", "jsonschema", depthResultSchema());
  const McapSchemaId cloud = writer_.addSchema("foxglove.PointCloud", "jsonschema", pointCloudSchema());
  const McapSchemaId scene = writer_.addSchema("foxglove.SceneUpdate", "jsonschema", sceneUpdateSchema());
  const McapSchemaId telemetry = writer_.addSchema("parallax.Telemetry", "jsonschema", std::string(kTelemetrySchema));
  const McapSchemaId operator_action = writer_.addSchema("parallax.OperatorAction", "jsonschema", operatorActionSchema());
  for (int k = 0; k < uavs; ++k) {
    const std::string prefix = "/" + droneName(k);
    drones_.push_back({writer_.addChannel(prefix + "/pose/estimate", "json", pose),
                       writer_.addChannel(prefix + "/pose/truth", "json", pose),
                       writer_.addChannel(prefix + "/log", "json", log),
                       writer_.addChannel(prefix + "/planning", "json", planning),
                       writer_.addChannel(prefix + "/pair/still", "json", image),
                       writer_.addChannel(prefix + "/pair/request", "json", request),
                       writer_.addChannel(prefix + "/pair/depth", "json", result),
                       writer_.addChannel(prefix + "/pair/points", "json", cloud),
                       writer_.addChannel(prefix + "/telemetry", "json", telemetry)});
  }
  occupied_ = writer_.addChannel("/map/occupied", "json", cloud);
  frontiers_ = writer_.addChannel("/map/frontiers", "json", cloud);
  scene_ = writer_.addChannel("/mission/scene", "json", scene);
  base_log_ = writer_.addChannel("/base/log", "json", log);
  explored_ = writer_.addChannel("/mission/explored", "json", explored);
  operator_ = writer_.addChannel("/mission/operator", "json", operator_action);
  writer_.addMetadata("mission", mission_metadata);
  writer_.attach("config.yaml", "application/yaml", 0, config_yaml);
}

void MissionLog::pose(int uav, PoseSource source, double t_s, const Pose& T_W_B) {
  const DroneChannels& d = drones_.at(static_cast<std::size_t>(uav));
  const nlohmann::json message = {{"timestamp", stamp(t_s)}, {"frame_id", "world"}, {"pose", poseJson(T_W_B)}};
  writer_.write(source == PoseSource::kTruth ? d.truth : d.estimate, nanoseconds(t_s), message.dump());
}

void MissionLog::logLine(int uav, double t_s, std::string_view line) {
  const McapChannelId channel = uav < 0 ? base_log_ : drones_.at(static_cast<std::size_t>(uav)).log;
  const nlohmann::json message = {{"timestamp", stamp(t_s)}, {"level", kInfoLevel}, {"message", line},
                                  {"name", droneName(uav)},  {"file", ""},                   {"line", 0}};
  writer_.write(channel, nanoseconds(t_s), message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

void MissionLog::planningStep(int uav, const mission::PlanningStep& step) {
  const planning::PlanningTiming& t = step.timing;
  const nlohmann::json message = {{"sim_time_s", step.sim_time_s}, {"outcome", std::string(enumName<planning::PlanningOutcome>(step.outcome, planning::kPlanningOutcomeNames))}, {"frontier_id", step.frontier_id},
                                  {"total_ms", t.total_ms},        {"tour_ms", t.tour_ms},   {"refine_ms", t.refine_ms},
                                  {"search_ms", t.search_ms},      {"optimise_ms", t.optimise_ms}, {"check_ms", t.check_ms},
                                  {"plans", t.plans},              {"expansions", t.expansions}};
  writer_.write(drones_.at(static_cast<std::size_t>(uav)).planning, nanoseconds(step.sim_time_s), message.dump());
}

void MissionLog::explored(double t_s, double known_volume_m3, double explored_fraction) {
  const nlohmann::json message = {{"sim_time_s", t_s}, {"known_volume_m3", known_volume_m3}, {"explored_fraction", explored_fraction}};
  writer_.write(explored_, nanoseconds(t_s), message.dump());
}

void MissionLog::operatorAction(const mission::OperatorAction& a) {
  nlohmann::json message = {{"sim_time_s", a.t_s},
                            {"uav", a.uav},
                            {"command", enumName<mission::OperatorCommand>(a.command, mission::kOperatorCommandNames)}};
  if (a.region) {
    message["region_min"] = {a.region->min.x(), a.region->min.y()};
    message["region_max"] = {a.region->max.x(), a.region->max.y()};
  }
  writer_.write(operator_, nanoseconds(a.t_s), message.dump());
}

void MissionLog::still(const TappedStill& still) {
  const double t = toSeconds(still.stamp);
  const nlohmann::json message = {{"timestamp", stamp(t)},
                                  {"frame_id", droneName(static_cast<int>(still.uav)) + "_camera"},
                                  {"data", recording::base64Encode(still.jpeg)},
                                  {"format", "jpeg"}};
  // MCAP's sequence is 32 bits: a 15 Hz camera reaches it after 9 years.
  writer_.write(drones_.at(still.uav).still, nanoseconds(t), message.dump(), static_cast<std::uint32_t>(still.sequence));
}

void MissionLog::depthRequest(const TappedRequest& r) {
  const geometry::CameraIntrinsics& k = r.intrinsics;
  const nlohmann::json message = {
      {"request_id", r.request_id},
      {"reference", {{"sequence", r.reference_sequence}, {"timestamp", stamp(toSeconds(r.reference_stamp))}, {"T_W_C", poseJson(r.T_W_C_reference)}}},
      {"other", {{"sequence", r.other_sequence}, {"timestamp", stamp(toSeconds(r.other_stamp))}, {"T_W_C", poseJson(r.T_W_C_other)}}},
      {"camera", {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
      {"kind", std::string(enumName<perception::PairKind>(r.kind, perception::kPairKindNames))},
      {"frontier_id", r.frontier_id}};
  const double t = std::max(toSeconds(r.reference_stamp), toSeconds(r.other_stamp));
  writer_.write(drones_.at(r.uav).request, nanoseconds(t), message.dump());
}

void MissionLog::depthResult(const TappedResult& r) {
  const double t = toSeconds(r.reference_stamp);
  const DroneChannels& d = drones_.at(r.uav);
  const nlohmann::json message = {{"request_id", r.request_id},
                                  {"timestamp", stamp(t)},
                                  {"status", std::string(enumName<perception::DepthStatus>(r.status, perception::kDepthStatusNames))},
                                  {"detail", r.detail},
                                  {"valid_fraction", r.valid_fraction},
                                  {"surface_points", r.points_C.size()},
                                  {"cloud_stride_px", r.cloud_stride_px}};
  writer_.write(d.depth, nanoseconds(t), message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (r.points_C.empty()) return;
  writer_.write(d.points, nanoseconds(t), pointCloud(t, r.T_W_C, r.points_C, {}).dump());
}

void MissionLog::scene(const mission::MissionSnapshot& snapshot, bool with_map) {
  const double t = snapshot.sim_time_s;
  const std::uint64_t ns = nanoseconds(t);
  if (with_map) writeMap(snapshot);

  // The planned trajectories, and each frontier's best pair as a line between its viewpoints
  // with a sphere on each. An entity lives until the next update replaces it.
  const nlohmann::json identity = poseJson(Pose::Identity());
  const nlohmann::json lifetime = {{"sec", 0}, {"nsec", 0}};
  nlohmann::json entities = nlohmann::json::array();
  for (const mission::DroneSnapshot& d : snapshot.drones) {
    nlohmann::json line_points = nlohmann::json::array();
    for (const Vec3& p : d.planned) line_points.push_back(point(p));
    nlohmann::json lines = nlohmann::json::array();
    if (line_points.size() >= 2) {
      lines.push_back({{"type", 0}, {"pose", identity}, {"thickness", 0.05}, {"scale_invariant", false},
                       {"points", std::move(line_points)}, {"color", droneColour(d.id)}});
    }
    entities.push_back({{"timestamp", stamp(t)}, {"frame_id", "world"}, {"id", droneName(d.id) + "/planned"},
                        {"lifetime", lifetime}, {"frame_locked", false}, {"lines", std::move(lines)},
                        {"spheres", nlohmann::json::array()}});
    const nlohmann::json telemetry = {{"sim_time_s", t}, {"phase", mission::phaseName(d.phase)}, {"task", d.task},
                                      {"link", linkStatusName(d.link)},
                                      {"odometry", d.odometry}, {"paused", d.paused}, {"height_m", d.height_m},
                                      {"battery_percent", d.battery_percent}, {"speed_mps", d.velocity_W.norm()},
                                      {"target_frontier", d.target_frontier}, {"pairs_completed", d.pairs_completed},
                                      {"explored_m3", d.explored_m3}};
    writer_.write(drones_.at(static_cast<std::size_t>(d.id)).telemetry, ns,
                  telemetry.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  nlohmann::json pair_lines = nlohmann::json::array(), spheres = nlohmann::json::array();
  const nlohmann::json pair_colour = {{"r", 1.0}, {"g", 0.84}, {"b", 0.0}, {"a", 1.0}};
  for (const mission::PairSnapshot& p : snapshot.pairs) {
    pair_lines.push_back(point(p.pair.first.position));
    pair_lines.push_back(point(p.pair.second.position));
    for (const Vec3& v : {p.pair.first.position, p.pair.second.position}) {
      Pose at = Pose::Identity();
      at.translation() = v;
      spheres.push_back({{"pose", poseJson(at)}, {"size", {{"x", 0.15}, {"y", 0.15}, {"z", 0.15}}}, {"color", pair_colour}});
    }
  }
  nlohmann::json lines = nlohmann::json::array();
  if (!pair_lines.empty()) {
    lines.push_back({{"type", 2}, {"pose", identity}, {"thickness", 0.03}, {"scale_invariant", false},
                     {"points", std::move(pair_lines)}, {"color", pair_colour}});
  }
  entities.push_back({{"timestamp", stamp(t)}, {"frame_id", "world"}, {"id", "pairs"}, {"lifetime", lifetime},
                      {"frame_locked", false}, {"lines", std::move(lines)}, {"spheres", std::move(spheres)}});
  const nlohmann::json update = {{"deletions", nlohmann::json::array()}, {"entities", std::move(entities)}};
  writer_.write(scene_, ns, update.dump());
}

void MissionLog::writeMap(const mission::MissionSnapshot& snapshot) {
  // The occupied voxels and the frontiers' cells together: they change with the map, are the
  // log's largest messages (a frontier cloud each second was 90 % of an industrial log), and a
  // replay shows them consistent with each other.
  const double t = snapshot.sim_time_s;
  const std::uint64_t ns = nanoseconds(t);
  writer_.write(occupied_, ns, pointCloud(t, Pose::Identity(), snapshot.occupiedVoxels(), {}).dump());
  std::vector<Vec3> cells;
  std::vector<std::uint32_t> ids;
  std::vector<std::uint8_t> dormant;
  for (const mission::FrontierSnapshot& f : snapshot.frontiers) {
    for (const Vec3& c : f.cells) {
      cells.push_back(c);
      ids.push_back(static_cast<std::uint32_t>(f.id));
      dormant.push_back(f.dormant ? 1 : 0);
    }
  }
  writer_.write(frontiers_, ns, pointCloud(t, Pose::Identity(), cells, {&ids, &dormant, "frontier", "dormant"}).dump());
}

void MissionLog::attach(const std::string& name, const std::string& media_type, double t_s, std::string_view bytes) {
  writer_.attach(name, media_type, nanoseconds(t_s), bytes);
}

void MissionLog::close(std::string_view summary_json, double t_s) {
  if (closed_) return;
  closed_ = true;
  writer_.attach("summary.json", "application/json", nanoseconds(t_s), std::string(summary_json) + "\n");
  writer_.close();
}

}  // namespace parallax::record
