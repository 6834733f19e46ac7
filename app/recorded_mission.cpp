#include "app/recorded_mission.h"

#include <algorithm>
#include <sstream>

#include "core/record/image_io.h"
#include "app/log_messages.h"
#include "core/common/errors.h"
#include "core/geometry/camera_model.h"
#include "core/mission/fleet_log_line.h"

namespace parallax::app {
namespace {

Vec3 vectorFrom(const std::map<std::string, std::string>& metadata, const std::string& key) {
  Vec3 v = Vec3::Zero();
  if (const auto it = metadata.find(key); it != metadata.end()) {
    std::istringstream in(it->second);
    in >> v.x() >> v.y() >> v.z();
  }
  return v;
}

template <class T>
void sortByTime(std::vector<T>& series) {
  std::stable_sort(series.begin(), series.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
}

}  // namespace

template <class T>
const RecordedMission::Timed<T>* RecordedMission::latest(const std::vector<Timed<T>>& series, double t_s) {
  const auto it = std::upper_bound(series.begin(), series.end(), t_s, [](double t, const Timed<T>& e) { return t < e.t_s; });
  return it == series.begin() ? nullptr : &*std::prev(it);
}

RecordedMission::Drone& RecordedMission::drone(int uav) {
  if (uav < 0 || uav > 255) throw InputError("a drone number out of range");
  if (uav >= static_cast<int>(drones_.size())) drones_.resize(static_cast<std::size_t>(uav) + 1);
  return drones_[static_cast<std::size_t>(uav)];
}

std::shared_ptr<const RecordedMission> RecordedMission::load(const std::filesystem::path& path) {
  auto m = std::shared_ptr<RecordedMission>(new RecordedMission());
  recording::McapReader reader(path);
  struct Request {
    std::shared_ptr<mission::FlownPair> pair;
    geometry::CameraIntrinsics camera;
  };
  std::map<std::pair<int, std::uint64_t>, Request> requests;
  std::map<int, std::pair<int, std::uint64_t>> last_answered;  // uav -> the request of its latest /pair/depth
  std::string bad_message;
  m->report_ = reader.read([&](const recording::McapMessage& message) {
    if (message.channel->message_encoding != "json") return;
    try {
      const std::string& topic = message.channel->topic;
      const nlohmann::json j = nlohmann::json::parse(message.data);
      const double t = logTimeOf(message);
      std::string rest;
      const int uav = droneOfTopic(topic, &rest);
      if (uav >= 0) {
        Drone& d = m->drone(uav);
        if (rest == "pose/truth") {
          d.truth.push_back({t, poseOf(j.at("pose"))});
        } else if (rest == "pose/estimate") {
          d.estimate.push_back({t, poseOf(j.at("pose"))});
        } else if (rest == "telemetry") {
          d.telemetry.push_back({t, j});
        } else if (rest == "log") {
          m->log_.push_back({t, {uav, j.at("message").get<std::string>()}});
        } else if (rest == "pair/still") {
          m->stills_[{uav, message.sequence}] = bytesOf(j);
        } else if (rest == "pair/request") {
          const LoggedPair logged = depthRequestOf(j, uav, t);
          auto pair = std::make_shared<mission::FlownPair>();
          pair->uav = uav;
          pair->kind = logged.kind;
          pair->frontier_id = logged.frontier_id;
          pair->time_s = t;
          pair->request_id = logged.request_id;
          pair->T_W_C_reference = logged.T_W_C_reference;
          pair->T_W_C_other = logged.T_W_C_other;
          m->views_of_request_[{uav, logged.request_id}] = {uav, logged.reference_sequence, logged.other_sequence};
          requests[{uav, logged.request_id}] = {pair, logged.camera};
        } else if (rest == "pair/depth") {
          const auto key = std::make_pair(uav, j.at("request_id").get<std::uint64_t>());
          if (const auto it = requests.find(key); it != requests.end()) {
            mission::FlownPair& p = *it->second.pair;
            p.depth_ready = true;
            p.depth_ok = j.at("status").get<std::string>() == "ok";
            p.detail = j.value("detail", "");
            p.valid_fraction = j.at("valid_fraction").get<double>();
            p.preview_stride = std::max(1, j.value("cloud_stride_px", 8));
            last_answered[uav] = key;
          }
        } else if (rest == "pair/points") {
          // The depth's preview, back from its cloud: each point at the pixel it came from.
          const auto answered = last_answered.find(uav);
          if (answered == last_answered.end()) return;
          Request& r = requests.at(answered->second);
          mission::FlownPair& p = *r.pair;
          const int s = p.preview_stride;
          p.depth_preview = DepthImage(r.camera.width / s, r.camera.height / s, 1);
          const geometry::PinholeCamera camera(r.camera);
          const Pose T_C_W = poseOf(j.at("pose")).inverse();
          for (const Vec3& p_W : pointsOf(j).points) {
            const Vec3 p_C = T_C_W * p_W;
            const auto px = camera.project(p_C);
            if (!px) continue;
            const int x = static_cast<int>(std::lround(px->x())) / s, y = static_cast<int>(std::lround(px->y())) / s;
            if (x < 0 || y < 0 || x >= p.depth_preview.width() || y >= p.depth_preview.height()) continue;
            p.depth_preview.at(x, y) = static_cast<float>(p_C.z());
            ++p.surface_points;
          }
          last_answered.erase(answered);
        }
      } else if (topic == "/base/log") {
        m->log_.push_back({t, {-1, j.at("message").get<std::string>()}});
      } else if (topic == "/mission/explored") {
        m->explored_.push_back({t, {j.at("known_volume_m3").get<double>(), j.at("explored_fraction").get<double>()}});
      } else if (topic == "/map/occupied") {
        m->occupied_.push_back({t, std::string(message.data)});
      } else if (topic == "/map/frontiers") {
        m->frontiers_.push_back({t, std::string(message.data)});
      } else if (topic == "/mission/scene") {
        std::vector<mission::PairSnapshot> pairs;
        for (const auto& e : j.at("entities")) {
          const std::string id = e.at("id").get<std::string>();
          if (id == "pairs") {
            const auto& spheres = e.at("spheres");
            for (std::size_t i = 0; i + 1 < spheres.size(); i += 2) {
              mission::PairSnapshot p;
              p.pair.first.position = poseOf(spheres[i].at("pose")).translation();
              p.pair.second.position = poseOf(spheres[i + 1].at("pose")).translation();
              pairs.push_back(p);
            }
          } else if (const std::size_t slash = id.find("/planned"); slash != std::string::npos) {
            std::string unused;
            const int k = droneOfTopic("/" + id, &unused);
            if (k < 0) continue;
            std::vector<Vec3> planned;
            for (const auto& line : e.at("lines"))
              for (const auto& q : line.at("points")) planned.emplace_back(q.at("x").get<double>(), q.at("y").get<double>(), q.at("z").get<double>());
            m->drone(k).planned.push_back({t, std::move(planned)});
          }
        }
        m->pairs_.push_back({t, std::move(pairs)});
      }
    } catch (const std::exception& e) {  // one bad message is named once; the rest still replays
      if (bad_message.empty()) bad_message = message.channel->topic + ": " + e.what();
    }
  });
  for (const auto& [name, entries] : reader.metadata()) {
    if (name == "mission") m->metadata_ = entries;
  }
  if (!bad_message.empty()) m->metadata_["unreadable_message"] = bad_message;
  m->box_min_ = vectorFrom(m->metadata_, "box_min");
  m->box_max_ = vectorFrom(m->metadata_, "box_max");
  if (const auto it = m->metadata_.find("voxel_size_m"); it != m->metadata_.end()) m->voxel_size_m_ = std::stod(it->second);
  if (m->drones_.empty()) {
    throw FileError(path.string() + ": no drone's poses in the log" +
                    (m->report_.complete ? std::string() : " (" + m->report_.stopped_because + ")"));
  }
  // Messages are in file order, which is time order per topic except across chunks of
  // different drones: sort each series once.
  for (Drone& d : m->drones_) {
    sortByTime(d.truth);
    sortByTime(d.estimate);
    sortByTime(d.telemetry);
    sortByTime(d.planned);
  }
  sortByTime(m->log_);
  sortByTime(m->explored_);
  sortByTime(m->occupied_);
  sortByTime(m->frontiers_);
  sortByTime(m->pairs_);
  for (auto& [key, r] : requests) m->flown_.push_back(r.pair);
  std::stable_sort(m->flown_.begin(), m->flown_.end(), [](const auto& a, const auto& b) { return a->time_s < b->time_s; });
  m->start_s_ = m->drones_.front().truth.empty() ? 0.0 : m->drones_.front().truth.front().t_s;
  for (const Drone& d : m->drones_) {
    if (!d.truth.empty()) m->end_s_ = std::max(m->end_s_, d.truth.back().t_s);
    if (!d.estimate.empty()) m->end_s_ = std::max(m->end_s_, d.estimate.back().t_s);
  }
  return m;
}

std::shared_ptr<const mission::MissionSnapshot> RecordedMission::snapshotAt(double t_s) const {
  const double t = std::clamp(t_s, start_s_, end_s_);
  auto s = std::make_shared<mission::MissionSnapshot>();
  s->sim_time_s = t;
  s->finished = t >= end_s_;
  s->box_min = box_min_;
  s->box_max = box_max_;
  s->voxel_size_m = voxel_size_m_;
  if (const auto* e = latest(explored_, t)) {
    s->known_volume_m3 = e->value[0];
    s->explored_fraction = e->value[1];
  }
  if (const auto* o = latest(occupied_, t)) s->occupied = std::make_shared<const std::vector<Vec3>>(pointsOf(nlohmann::json::parse(o->value)).points);
  if (const auto* f = latest(frontiers_, t)) {
    const CloudPoints cells = pointsOf(nlohmann::json::parse(f->value), "frontier", "dormant");
    std::map<std::uint32_t, std::size_t> index;
    for (std::size_t i = 0; i < cells.points.size(); ++i) {
      auto [it, added] = index.try_emplace(cells.ids[i], s->frontiers.size());
      if (added) s->frontiers.push_back({static_cast<int>(cells.ids[i]), cells.flags[i] != 0, {}});
      s->frontiers[it->second].cells.push_back(cells.points[i]);
    }
  }
  if (const auto* p = latest(pairs_, t)) s->pairs = p->value;
  for (int k = 0; k < uavs(); ++k) {
    const Drone& d = drones_[static_cast<std::size_t>(k)];
    mission::DroneSnapshot ds;
    ds.id = k;
    const auto& poses = d.truth.empty() ? d.estimate : d.truth;  // the display pose, as the live mission shows it
    if (const auto* pose = latest(poses, t)) ds.T_W_B = pose->value;
    const auto end = std::upper_bound(poses.begin(), poses.end(), t, [](double v, const Timed<Pose>& e) { return v < e.t_s; });
    const std::size_t n = static_cast<std::size_t>(end - poses.begin());
    const std::size_t stride = std::max<std::size_t>(1, n / mission::kMaxTrackSamples);
    for (std::size_t i = 0; i < n; i += stride) ds.track.push_back(poses[i].value.translation());
    if (n >= 2) {
      const double dt = poses[n - 1].t_s - poses[n - 2].t_s;
      if (dt > 0.0) ds.velocity_W = (poses[n - 1].value.translation() - poses[n - 2].value.translation()) / dt;
    }
    if (const auto* tel = latest(d.telemetry, t)) {
      const nlohmann::json& j = tel->value;
      // A name this version does not know (a later log) shows as the first state, not an error
      // halfway through a replay; the task's words still say what the drone did.
      ds.phase = enumValue<mission::AgentPhase>(j.value("phase", ""), mission::kAgentPhaseNames).value_or(mission::AgentPhase::kWaitLink);
      ds.link = enumValue<LinkStatus>(j.value("link", ""), kLinkStatusNames).value_or(LinkStatus::kConnecting);
      ds.task = j.value("task", "");
      ds.odometry = j.value("odometry", "");
      ds.paused = j.value("paused", false);
      ds.height_m = j.value("height_m", 0.0);
      ds.battery_percent = j.value("battery_percent", 0.0);
      ds.target_frontier = j.value("target_frontier", -1);
      ds.pairs_completed = j.value("pairs_completed", 0);
      ds.explored_m3 = j.value("explored_m3", 0.0);
    }
    if (const auto* plan = latest(d.planned, t)) ds.planned = plan->value;
    s->drones.push_back(std::move(ds));
  }
  for (const auto& p : flown_) {
    if (p->time_s > t) break;
    s->flown_pairs.push_back(p);
  }
  const bool fleet = uavs() > 1;
  for (const auto& line : log_) {
    if (line.t_s > t) break;
    s->log.push_back(fleet ? mission::fleetLogLine(line.value.second, line.value.first) : line.value.second);
  }
  return s;
}

std::vector<std::pair<double, double>> RecordedMission::knownVolumeUntil(double t_s) const {
  std::vector<std::pair<double, double>> out;
  for (const auto& e : explored_) {
    if (e.t_s > t_s) break;
    out.emplace_back(e.t_s, e.value[0]);
  }
  return out;
}

std::pair<RgbImage, RgbImage> RecordedMission::pairViews(const mission::FlownPair& pair) const {
  const auto views = views_of_request_.find({pair.uav, pair.request_id});
  if (views == views_of_request_.end()) return {};
  auto decode = [&](std::uint64_t sequence) {
    const auto it = stills_.find({views->second.uav, sequence});
    return it == stills_.end() ? RgbImage() : record::decodeRgb(it->second);
  };
  return {decode(views->second.reference), decode(views->second.other)};
}

}  // namespace parallax::app
