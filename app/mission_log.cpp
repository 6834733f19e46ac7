#include "app/mission_log.h"

#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstring>

#include "core/recording/base64.h"

namespace parallax::app {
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

std::string depthRequestSchema() {
  return std::string(R"json({"title":"parallax.DepthRequest","description":"A viewpoint pair (or a single view) sent to the depth estimator: its views' frames and the odometry's camera poses (optical frame: x right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel)","type":"object","properties":{"request_id":{"type":"integer"},"reference":{"type":"object","properties":{"sequence":{"type":"integer"},"timestamp":)json") +
         std::string(kTimeSchema) + R"(,"T_W_C":)" + std::string(kPoseSchema) +
         R"json(}},"other":{"type":"object","properties":{"sequence":{"type":"integer"},"timestamp":)json" + std::string(kTimeSchema) +
         R"(,"T_W_C":)" + std::string(kPoseSchema) +
         R"json(}},"camera":{"type":"object","properties":{"width":{"type":"integer"},"height":{"type":"integer"},"fx":{"type":"number"},"fy":{"type":"number"},"cx":{"type":"number"},"cy":{"type":"number"}}}}})json";
}

std::string depthResultSchema() {
  return std::string(R"json({"title":"parallax.DepthResult","description":"The depth estimator's answer to a request","type":"object","properties":{"request_id":{"type":"integer"},"timestamp":)json") +
         std::string(kTimeSchema) +
         R"json(,"status":{"type":"string","enum":["ok","no_depth","single_view","no_image","invalid_views","error"]},"detail":{"type":"string"},"valid_fraction":{"type":"number"},"surface_points":{"type":"integer","description":"points in the decimated cloud on /uavN/pair/points"}}})json";
}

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

std::string droneName(int uav) { return uav < 0 ? "base" : "uav" + std::to_string(uav); }

// foxglove.Log's level INFO: the agents' and the base node's log lines carry no level yet.
constexpr int kInfoLevel = 2;

}  // namespace

void MissionLogParams::visit(ParamVisitor& v) {
  visitGroup(v, "file", file);
  v.value("pose_period_s", pose_period_s);
  v.value("still_jpeg_quality", still_jpeg_quality);
  v.value("depth_cloud_stride_px", depth_cloud_stride_px);
}

void MissionLogParams::validate() const {
  validateGroup("file", file);
  checkRange("pose_period_s", pose_period_s, 0.005, 10.0);
  checkRange("still_jpeg_quality", still_jpeg_quality, 1, 100);
  checkRange("depth_cloud_stride_px", depth_cloud_stride_px, 1, 64);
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
  for (int k = 0; k < uavs; ++k) {
    const std::string prefix = "/" + droneName(k);
    drones_.push_back({writer_.addChannel(prefix + "/pose/estimate", "json", pose),
                       writer_.addChannel(prefix + "/pose/truth", "json", pose),
                       writer_.addChannel(prefix + "/log", "json", log),
                       writer_.addChannel(prefix + "/planning", "json", planning),
                       writer_.addChannel(prefix + "/pair/still", "json", image),
                       writer_.addChannel(prefix + "/pair/request", "json", request),
                       writer_.addChannel(prefix + "/pair/depth", "json", result),
                       writer_.addChannel(prefix + "/pair/points", "json", cloud)});
  }
  base_log_ = writer_.addChannel("/base/log", "json", log);
  explored_ = writer_.addChannel("/mission/explored", "json", explored);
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
  const nlohmann::json message = {{"sim_time_s", step.sim_time_s}, {"outcome", step.outcome}, {"frontier_id", step.frontier_id},
                                  {"total_ms", t.total_ms},        {"tour_ms", t.tour_ms},   {"refine_ms", t.refine_ms},
                                  {"search_ms", t.search_ms},      {"optimise_ms", t.optimise_ms}, {"check_ms", t.check_ms},
                                  {"plans", t.plans},              {"expansions", t.expansions}};
  writer_.write(drones_.at(static_cast<std::size_t>(uav)).planning, nanoseconds(step.sim_time_s), message.dump());
}

void MissionLog::explored(double t_s, double known_volume_m3, double explored_fraction) {
  const nlohmann::json message = {{"sim_time_s", t_s}, {"known_volume_m3", known_volume_m3}, {"explored_fraction", explored_fraction}};
  writer_.write(explored_, nanoseconds(t_s), message.dump());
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
      {"camera", {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}}};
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
                                  {"surface_points", r.points_C.size()}};
  writer_.write(d.depth, nanoseconds(t), message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (r.points_C.empty()) return;
  // Three little-endian float32 per point (x, y, z), as foxglove.PointCloud describes them.
  static_assert(std::endian::native == std::endian::little, "the cloud's bytes are the host's floats");
  std::string data;
  data.reserve(r.points_C.size() * 3 * sizeof(float));
  for (const Vec3& p : r.points_C) {
    for (int i = 0; i < 3; ++i) {
      const float f = static_cast<float>(p[i]);
      char bytes[sizeof f];
      std::memcpy(bytes, &f, sizeof f);
      data.append(bytes, sizeof f);
    }
  }
  constexpr int kFloat32 = 7;  // foxglove.NumericType
  const nlohmann::json cloud = {
      {"timestamp", stamp(t)},
      {"frame_id", "world"},
      {"pose", poseJson(r.T_W_C)},
      {"point_stride", 12},
      {"fields", {{{"name", "x"}, {"offset", 0}, {"type", kFloat32}}, {{"name", "y"}, {"offset", 4}, {"type", kFloat32}}, {{"name", "z"}, {"offset", 8}, {"type", kFloat32}}}},
      {"data", recording::base64Encode(data)}};
  writer_.write(d.points, nanoseconds(t), cloud.dump());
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

}  // namespace parallax::app
