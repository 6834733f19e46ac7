#include "app/log_messages.h"

#include <cstring>

#include "core/common/errors.h"
#include "core/recording/base64.h"

namespace parallax::app {

double logTimeOf(const recording::McapMessage& message) { return 1e-9 * static_cast<double>(message.log_time_ns); }

LoggedPair depthRequestOf(const nlohmann::json& m, int uav, double t_s) {
  LoggedPair p;
  p.uav = uav;
  p.request_id = m.at("request_id").get<std::uint64_t>();
  p.reference_sequence = m.at("reference").at("sequence").get<std::uint64_t>();
  p.other_sequence = m.at("other").at("sequence").get<std::uint64_t>();
  p.t_s = t_s;
  p.T_W_C_reference = poseOf(m.at("reference").at("T_W_C"));
  p.T_W_C_other = poseOf(m.at("other").at("T_W_C"));
  const auto& k = m.at("camera");
  p.camera = {k.at("width").get<int>(), k.at("height").get<int>(), k.at("fx").get<double>(),
              k.at("fy").get<double>(), k.at("cx").get<double>(), k.at("cy").get<double>()};
  if (p.camera.width <= 0 || p.camera.height <= 0 || !(p.camera.fx > 0.0) || !(p.camera.fy > 0.0)) {
    throw InputError("a camera without a size or focal length");
  }
  if (const auto kind = m.find("kind"); kind != m.end()) {
    const std::string name = kind->get<std::string>();
    const auto value = enumValue<perception::PairKind>(name, perception::kPairKindNames);
    if (!value) throw InputError("a depth request of unknown kind '" + name + "'");
    p.kind = *value;
  }
  p.frontier_id = m.value("frontier_id", -1);
  return p;
}

int droneOfTopic(const std::string& topic, std::string* rest) {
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

double secondsOf(const nlohmann::json& stamp) {
  return stamp.at("sec").get<double>() + 1e-9 * stamp.at("nsec").get<double>();
}

Pose poseOf(const nlohmann::json& pose) {
  const auto& p = pose.at("position");
  const auto& q = pose.at("orientation");
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(q.at("w").get<double>(), q.at("x").get<double>(), q.at("y").get<double>(), q.at("z").get<double>())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Vec3(p.at("x").get<double>(), p.at("y").get<double>(), p.at("z").get<double>());
  return T;
}

std::string bytesOf(const nlohmann::json& message) {
  auto bytes = recording::base64Decode(message.at("data").get<std::string>());
  if (!bytes) throw InputError("its data is not base64");
  return std::move(*bytes);
}

CloudPoints pointsOf(const nlohmann::json& cloud, const char* id_field, const char* flag_field) {
  const std::string data = bytesOf(cloud);
  const int stride = cloud.at("point_stride").get<int>();
  int x = -1, y = -1, z = -1, id = -1, flag = -1;
  constexpr int kUint8 = 1, kUint32 = 5, kFloat32 = 7;  // foxglove.NumericType
  for (const auto& f : cloud.at("fields")) {
    const std::string name = f.at("name").get<std::string>();
    const int offset = f.at("offset").get<int>(), type = f.at("type").get<int>();
    const int size = type == kFloat32 || type == kUint32 ? 4 : type == kUint8 ? 1 : 0;
    if (size == 0 || offset < 0 || offset + size > stride) throw InputError("a point cloud field of another type or outside its point");
    if (type == kFloat32 && name == "x") x = offset;
    if (type == kFloat32 && name == "y") y = offset;
    if (type == kFloat32 && name == "z") z = offset;
    if (type == kUint32 && id_field && name == id_field) id = offset;
    if (type == kUint8 && flag_field && name == flag_field) flag = offset;
  }
  if (stride <= 0 || x < 0 || y < 0 || z < 0 || data.size() % static_cast<std::size_t>(stride) != 0) {
    throw InputError("a point cloud without float32 x, y, z in whole points");
  }
  const Pose T_W_F = poseOf(cloud.at("pose"));
  CloudPoints out;
  const std::size_t n = data.size() / static_cast<std::size_t>(stride);
  out.points.reserve(n);
  auto read = [&](std::size_t i, int offset, auto value) {
    std::memcpy(&value, data.data() + i * static_cast<std::size_t>(stride) + offset, sizeof value);
    return value;
  };
  for (std::size_t i = 0; i < n; ++i) {
    out.points.push_back(T_W_F * Vec3(read(i, x, 0.0f), read(i, y, 0.0f), read(i, z, 0.0f)));
    if (id_field) out.ids.push_back(id >= 0 ? read(i, id, std::uint32_t{0}) : 0);
    if (flag_field) out.flags.push_back(flag >= 0 ? read(i, flag, std::uint8_t{0}) : 0);
  }
  return out;
}

}  // namespace parallax::app
